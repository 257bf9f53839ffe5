#include "server/web_root.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "common/corpus.h"

namespace screener::server {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{4} << 20;

bool IsAllowedName(std::string_view name) {
  if (name.empty() || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '-';
  });
}

// "name.<8+ hex>.ext": the build put the content's hash in the name.
bool IsHashedName(std::string_view name) {
  const std::size_t last = name.rfind('.');
  if (last == std::string_view::npos || last == 0) return false;
  const std::size_t before = name.rfind('.', last - 1);
  if (before == std::string_view::npos) return false;
  const std::string_view hash = name.substr(before + 1, last - before - 1);
  return hash.size() >= 8 && std::all_of(hash.begin(), hash.end(), [](char c) {
           return std::isxdigit(static_cast<unsigned char>(c)) != 0;
         });
}

Result<WebFile> ReadWebFile(const fs::path& path) {
  const std::string name = path.filename().string();
  if (!IsAllowedName(name))
    return Status::InvalidArgument(path.string() + ": file name outside [A-Za-z0-9._-]");
  WebFile f;
  f.content_type = ContentTypeOf(name);
  if (f.content_type.empty())
    return Status::InvalidArgument(path.string() + ": unknown file type (not served)");
  std::error_code ec;
  if (fs::file_size(path, ec) > kMaxFileBytes)
    return Status::InvalidArgument(path.string() + ": over 4 MiB");
  SCREENER_ASSIGN_OR_RETURN(f.body, ReadFile(path.string()));
  f.cache_control = IsHashedName(name) ? "public, max-age=31536000, immutable" : "no-cache";
  return f;
}

}  // namespace

std::string ContentTypeOf(std::string_view name) {
  static const std::pair<std::string_view, std::string_view> kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".json", "application/json"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".map", "application/json"},
      {".woff2", "font/woff2"},
  };
  for (const auto& [ext, type] : kTypes)
    if (name.size() > ext.size() && name.substr(name.size() - ext.size()) == ext)
      return std::string(type);
  return "";
}

Result<WebRoot> WebRoot::Load(const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  if (!fs::is_regular_file(root / "index.html", ec))
    return Status::NotFound(dir + ": no index.html (is the web page built? scripts/build)");
  WebRoot web;
  SCREENER_ASSIGN_OR_RETURN(web.files_["/"], ReadWebFile(root / "index.html"));
  const fs::path assets = root / "assets";
  if (!fs::is_directory(assets, ec)) return web;
  for (const fs::directory_entry& e : fs::directory_iterator(assets, ec)) {
    if (!e.is_regular_file()) continue;
    SCREENER_ASSIGN_OR_RETURN(WebFile f, ReadWebFile(e.path()));
    web.files_["/assets/" + e.path().filename().string()] = std::move(f);
  }
  if (ec) return Status::IOError(assets.string() + ": " + ec.message());
  return web;
}

const WebFile* WebRoot::Find(std::string_view path) const {
  const auto it = files_.find(path);
  return it == files_.end() ? nullptr : &it->second;
}

std::size_t WebRoot::bytes() const {
  std::size_t n = 0;
  for (const auto& [path, f] : files_) n += f.body.size();
  return n;
}

const std::vector<std::pair<std::string, std::string>>& SecurityHeaders() {
  static const std::vector<std::pair<std::string, std::string>> kHeaders = {
      {"Content-Security-Policy",
       "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
       "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'none'; "
       "frame-ancestors 'none'"},
      {"X-Content-Type-Options", "nosniff"},
      {"Referrer-Policy", "no-referrer"},
  };
  return kHeaders;
}

}  // namespace screener::server
