// The clinician's web page as screener-server serves it: the files of the
// built page (client/web, built into build/web by scripts/build), read into
// memory once at start-up and answered read-only.
//
// Layout of the directory: index.html (served at "/") and assets/<name>
// (served at "/assets/<name>"); nothing else is served, and names are
// limited to [A-Za-z0-9._-] (no path can leave the directory). An asset
// whose name carries a content hash ("app.3f2a9c1d.js": a dot, 8 or more hex
// digits, a dot) is cached by browsers for a year ("immutable"); index.html
// and unhashed files are revalidated on every load ("no-cache").
//
// Every page response carries the same security headers (SecurityHeaders):
// a Content-Security-Policy that allows scripts, styles, images and
// connections from the server itself only (no inline script or style),
// X-Content-Type-Options: nosniff, Referrer-Policy: no-referrer.
//
// Errors of Load: kNotFound (no directory or no index.html), kInvalidArgument
// (a file of an unknown type, a name outside the allowed characters, a file
// over 4 MiB), kIOError (a file cannot be read).
// Thread-safety: immutable after Load; Find may be called concurrently.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/status.h"

namespace screener::server {

struct WebFile {
  std::string content_type;   // e.g. "text/javascript; charset=utf-8"
  std::string cache_control;  // "public, max-age=31536000, immutable" or "no-cache"
  std::string body;
};

class WebRoot {
 public:
  static Result<WebRoot> Load(const std::string& dir);

  // The file served at `path` ("/" or "/assets/<name>"), or nullptr.
  const WebFile* Find(std::string_view path) const;
  std::size_t files() const { return files_.size(); }
  std::size_t bytes() const;

 private:
  std::map<std::string, WebFile, std::less<>> files_;  // by URL path
};

// The security headers of every page response (see the header comment).
const std::vector<std::pair<std::string, std::string>>& SecurityHeaders();

// The content type of a file name by its extension; "" when unknown.
std::string ContentTypeOf(std::string_view name);

}  // namespace screener::server
