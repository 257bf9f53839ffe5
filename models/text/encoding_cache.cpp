#include "models/text/encoding_cache.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unordered_map>
#include <utility>

#include "common/corpus.h"
#include "common/hash.h"

namespace screener {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the cache file format is little-endian; add byte swapping for this platform");

constexpr char kCacheMagic[8] = {'S', 'C', 'R', 'C', 'A', 'C', 'H', 'E'};
constexpr std::uint32_t kCacheFormatVersion = 1;
constexpr std::size_t kKeyBytes = 32;
constexpr std::size_t kMaxIdBytes = 4096;

using Key = std::array<unsigned char, kKeyBytes>;

struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h;
    std::memcpy(&h, k.data(), sizeof(h));  // SHA-256 bytes are already uniform
    return static_cast<std::size_t>(h);
  }
};

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return c - 'A' + 10;
}

Key TextKey(std::string_view text) {
  const std::string hex = Sha256Hex(text);
  Key k;
  for (std::size_t i = 0; i < kKeyBytes; ++i)
    k[i] = static_cast<unsigned char>(HexValue(hex[2 * i]) * 16 + HexValue(hex[2 * i + 1]));
  return k;
}

template <typename T>
void Append(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof(T));
}

std::string HeaderBytes(std::string_view id, std::uint32_t dim) {
  std::string h(kCacheMagic, sizeof(kCacheMagic));
  Append(&h, kCacheFormatVersion);
  Append(&h, dim);
  Append(&h, static_cast<std::uint32_t>(id.size()));
  h.append(id);
  Append(&h, Fnv1a64(h));
  return h;
}

std::string Errno(const std::string& what, const std::string& path) {
  return path + ": " + what + ": " + std::strerror(errno);
}

// An open file descriptor, closed on destruction.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

Status WriteAll(int fd, std::string_view data, const std::string& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::IOError(Errno("write failed", path));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return Status::Ok();
}

Status ReadAll(int fd, std::size_t size, std::string* out, const std::string& path) {
  out->resize(size);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd, out->data() + done, size - done, static_cast<off_t>(done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::IOError(Errno("read failed", path));
    }
    if (n == 0) break;  // shrank under us: treat the rest as missing
    done += static_cast<std::size_t>(n);
  }
  out->resize(done);
  return Status::Ok();
}

Status Lock(int fd, const std::string& path) {
  while (::flock(fd, LOCK_EX) != 0) {
    if (errno != EINTR) return Status::IOError(Errno("flock failed", path));
  }
  return Status::Ok();
}

Status SyncDirectory(const std::string& dir) {
  Fd d(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (d.get() < 0 || ::fsync(d.get()) != 0)
    return Status::IOError(Errno("cannot sync directory", dir));
  return Status::Ok();
}

// Cuts the file at `offset` (0 also writes a fresh header) and syncs it.
Status Repair(int fd, std::size_t offset, const std::string& header, const std::string& path) {
  if (::ftruncate(fd, static_cast<off_t>(offset)) != 0)
    return Status::IOError(Errno("cannot truncate damaged cache", path));
  if (offset == 0) {
    if (::lseek(fd, 0, SEEK_SET) < 0) return Status::IOError(Errno("seek failed", path));
    SCREENER_RETURN_IF_ERROR(WriteAll(fd, header, path));
  }
  if (::fsync(fd) != 0) return Status::IOError(Errno("fsync failed", path));
  return Status::Ok();
}

// Takes the file's lock and reads all of it into `bytes`.
Status ReadLockedFile(int fd, const std::string& path, std::string* bytes) {
  SCREENER_RETURN_IF_ERROR(Lock(fd, path));
  struct stat sb;
  if (::fstat(fd, &sb) != 0) return Status::IOError(Errno("stat failed", path));
  return ReadAll(fd, static_cast<std::size_t>(sb.st_size), bytes, path);
}

// Why a file's header is not the one encoder `id` would write: another
// format version, another encoder, another dimension, or damage.
std::string HeaderMismatchReason(const std::string& bytes, const std::string& id) {
  std::string why = "damaged or unknown header";
  const std::size_t fixed = sizeof(kCacheMagic) + 3 * sizeof(std::uint32_t);
  if (bytes.size() < fixed || std::memcmp(bytes.data(), kCacheMagic, sizeof(kCacheMagic)) != 0)
    return why;
  std::uint32_t version = 0, dim = 0, id_len = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&dim, bytes.data() + 12, 4);
  std::memcpy(&id_len, bytes.data() + 16, 4);
  const std::size_t full = fixed + id_len + sizeof(std::uint64_t);
  if (version != kCacheFormatVersion) {
    why = "format version " + std::to_string(version);
  } else if (id_len <= kMaxIdBytes && bytes.size() >= full) {
    std::uint64_t sum = 0;
    std::memcpy(&sum, bytes.data() + fixed + id_len, sizeof(sum));
    if (sum == Fnv1a64(std::string_view(bytes.data(), fixed + id_len))) {
      const std::string other(bytes.data() + fixed, id_len);
      why = other != id ? "file belongs to encoder \"" + other + "\""
                        : "dimension " + std::to_string(dim) + " in file";
    }
  }
  return why;
}

// The texts of one EncodeAll() call that the cache does not hold.
struct Misses {
  std::vector<std::size_t> first;                 // miss ordinal -> text index
  std::vector<Key> keys;                          // miss ordinal -> key
  std::vector<std::pair<std::size_t, Key>> late;  // repeats of a missing text
};

// Validates the missing texts up front so the error names the caller's index
// (EncodeBatch sees only a chunk); cached texts were valid when encoded.
Status CheckMissesUtf8(const std::vector<std::string>& texts, const Misses& misses) {
  for (std::size_t i : misses.first) {
    std::size_t bad = 0;
    if (!IsValidUtf8(texts[i], &bad))
      return Status::InvalidArgument("text " + std::to_string(i) + ": invalid UTF-8 at byte " +
                                     std::to_string(bad));
  }
  return Status::Ok();
}

}  // namespace

struct EncodingCache::State {
  const Encoder* encoder = nullptr;
  std::string path;
  std::string header;  // expected header bytes
  std::size_t dim = 0;
  std::size_t record_bytes = 0;
  std::vector<Key> keys;                                // row -> key
  std::vector<float> rows;                              // row-major, keys.size() x dim
  std::unordered_map<Key, std::size_t, KeyHash> index;  // key -> row
  std::size_t flushed_rows = 0;                         // rows [0, flushed_rows) are on disk
  std::size_t hits = 0, misses = 0;
  std::string warning;

  // Adds a row from `dim` floats at `v` (any alignment).
  void Add(const Key& k, const void* v) {
    index.emplace(k, keys.size());
    keys.push_back(k);
    const std::size_t at = rows.size();
    rows.resize(at + dim);
    std::memcpy(rows.data() + at, v, dim * sizeof(float));
  }
  const float* Row(std::size_t r) const { return rows.data() + r * dim; }

  // Copies the cached vectors of `texts` to rows of `out` (each a hit, counted
  // in *done); returns the distinct missing texts and their repeats.
  Misses CopyHits(const std::vector<std::string>& texts, float* out, std::size_t* done);

  // Encodes misses [b, e) in one EncodeBatch() call, adds them and copies them
  // to their rows of `out` (each a miss, counted in *done).
  Status EncodeMisses(const std::vector<std::string>& texts, const Misses& m, std::size_t b,
                      std::size_t e, float* out, std::size_t* done);

  // Copies the now cached vectors of the repeats of missing texts to `out`.
  void CopyRepeats(const Misses& m, float* out, std::size_t* done);
  std::string RecordBytes(std::size_t r) const {
    std::string rec(reinterpret_cast<const char*>(keys[r].data()), kKeyBytes);
    rec.append(reinterpret_cast<const char*>(Row(r)), dim * sizeof(float));
    Append(&rec, Fnv1a64(rec));
    return rec;
  }

  // Adds the intact records of file contents `bytes` (after the header);
  // returns where reading stopped, with `damage` saying why if before the end.
  std::size_t ReadRecords(const std::string& bytes, std::string_view* damage) {
    std::size_t pos = header.size();
    while (pos < bytes.size()) {
      if (bytes.size() - pos < record_bytes) {
        *damage = "truncated last record";
        break;
      }
      const char* rec = bytes.data() + pos;
      const std::size_t body = record_bytes - sizeof(std::uint64_t);
      std::uint64_t sum = 0;
      std::memcpy(&sum, rec + body, sizeof(sum));
      if (sum != Fnv1a64(std::string_view(rec, body))) {
        *damage = "record checksum mismatch";
        break;
      }
      Key k;
      std::memcpy(k.data(), rec, kKeyBytes);
      // Duplicates (two processes encoded the same text) are identical; keep the first.
      if (!index.contains(k)) Add(k, rec + kKeyBytes);
      pos += record_bytes;
    }
    return pos;
  }

  // Loads the records of `bytes`, the contents of open file `fd`; a damaged
  // tail is cut off the file and reported in `warning`.
  Status LoadRecords(const std::string& bytes, int fd) {
    std::string_view damage;
    const std::size_t pos = ReadRecords(bytes, &damage);
    flushed_rows = keys.size();
    if (damage.empty()) return Status::Ok();
    warning = path + ": " + std::string(damage) + " at byte " + std::to_string(pos) + "; kept " +
              std::to_string(keys.size()) + " vectors, dropped " +
              std::to_string(bytes.size() - pos) + " bytes";
    spdlog::warn("encoding cache: {}", warning);
    return Repair(fd, pos, header, path);
  }
};

EncodingCache::EncodingCache(std::unique_ptr<State> state) : state_(std::move(state)) {}
EncodingCache::EncodingCache(EncodingCache&&) noexcept = default;
EncodingCache& EncodingCache::operator=(EncodingCache&& other) noexcept {
  if (this != &other) {
    if (state_) (void)Flush();
    state_ = std::move(other.state_);
  }
  return *this;
}
EncodingCache::~EncodingCache() {
  if (!state_) return;
  Status s = Flush();
  if (!s.ok()) spdlog::warn("encoding cache: vectors not saved: {}", s.message());
}

std::size_t EncodingCache::hits() const { return state_->hits; }
std::size_t EncodingCache::misses() const { return state_->misses; }
std::size_t EncodingCache::size() const { return state_->keys.size(); }
std::size_t EncodingCache::dim() const { return state_->dim; }
const std::string& EncodingCache::path() const { return state_->path; }
const std::string& EncodingCache::warning() const { return state_->warning; }

std::string EncodingCache::FileName(std::string_view encoder_id) {
  constexpr std::size_t kMaxStem = 96;
  std::string stem;
  for (char c : encoder_id.substr(0, kMaxStem)) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    stem += keep ? c : '_';
  }
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx",
                static_cast<unsigned long long>(Fnv1a64(encoder_id)));
  return stem + "-" + hash + ".bin";
}

Result<EncodingCache> EncodingCache::Open(const std::string& dir, const Encoder& encoder) {
  auto st = std::make_unique<State>();
  st->encoder = &encoder;
  st->dim = encoder.dim();
  st->record_bytes = kKeyBytes + st->dim * sizeof(float) + sizeof(std::uint64_t);
  const std::string& id = encoder.id();
  if (id.size() > kMaxIdBytes)
    return Status::InvalidArgument("encoding cache: encoder id longer than " +
                                   std::to_string(kMaxIdBytes) + " bytes");
  st->header = HeaderBytes(id, static_cast<std::uint32_t>(st->dim));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IOError(dir + ": cannot create cache directory: " + ec.message());
  st->path = (std::filesystem::path(dir) / FileName(id)).string();
  const std::string& path = st->path;

  Fd fd(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (fd.get() < 0) return Status::IOError(Errno("cannot open cache", path));
  std::string bytes;
  SCREENER_RETURN_IF_ERROR(ReadLockedFile(fd.get(), path, &bytes));
  if (bytes.empty()) {  // new file
    SCREENER_RETURN_IF_ERROR(Repair(fd.get(), 0, st->header, path));
    SCREENER_RETURN_IF_ERROR(SyncDirectory(dir));
    return EncodingCache(std::move(st));
  }
  // Header: must be exactly what this encoder would write.
  if (bytes.compare(0, st->header.size(), st->header) != 0) {
    st->warning = path + ": " + HeaderMismatchReason(bytes, id) + "; rebuilt empty for encoder \"" +
                  id + "\"";
    spdlog::warn("encoding cache: {}", st->warning);
    SCREENER_RETURN_IF_ERROR(Repair(fd.get(), 0, st->header, path));
    return EncodingCache(std::move(st));
  }
  SCREENER_RETURN_IF_ERROR(st->LoadRecords(bytes, fd.get()));
  return EncodingCache(std::move(st));
}

Misses EncodingCache::State::CopyHits(const std::vector<std::string>& texts, float* out,
                                      std::size_t* done) {
  Misses m;
  std::unordered_map<Key, std::size_t, KeyHash> missing;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const Key k = TextKey(texts[i]);
    if (auto it = index.find(k); it != index.end()) {
      std::copy_n(Row(it->second), dim, out + i * dim);
      ++hits;
      ++*done;
    } else if (missing.contains(k)) {
      m.late.emplace_back(i, k);
    } else {
      missing.emplace(k, m.first.size());
      m.first.push_back(i);
      m.keys.push_back(k);
    }
  }
  return m;
}

Status EncodingCache::State::EncodeMisses(const std::vector<std::string>& texts, const Misses& m,
                                          std::size_t b, std::size_t e, float* out,
                                          std::size_t* done) {
  std::vector<std::string_view> views;
  for (std::size_t i = b; i < e; ++i) views.emplace_back(texts[m.first[i]]);
  std::vector<float> batch;
  Status s = encoder->EncodeBatch(views, &batch);
  if (!s.ok())
    return s.WithContext("encoding texts " + std::to_string(m.first[b]) + ".." +
                         std::to_string(m.first[e - 1]));
  if (batch.size() != views.size() * dim)
    return Status::Internal("encoding cache: encoder " + encoder->id() + " returned " +
                            std::to_string(batch.size()) + " floats for " +
                            std::to_string(views.size()) + " texts of dimension " +
                            std::to_string(dim));
  for (std::size_t i = b; i < e; ++i) {
    const float* v = batch.data() + (i - b) * dim;
    Add(m.keys[i], v);
    std::copy_n(v, dim, out + m.first[i] * dim);
    ++misses;
    ++*done;
  }
  return Status::Ok();
}

void EncodingCache::State::CopyRepeats(const Misses& m, float* out, std::size_t* done) {
  for (const auto& [i, k] : m.late) {
    std::copy_n(Row(index.at(k)), dim, out + i * dim);
    ++hits;
    ++*done;
  }
}

Status EncodingCache::EncodeAll(const std::vector<std::string>& texts, std::vector<float>* out,
                                const ProgressFn& progress) {
  State& st = *state_;
  const std::size_t n = texts.size();
  out->assign(n * st.dim, 0.0f);
  std::size_t done = 0;
  const Misses missing = st.CopyHits(texts, out->data(), &done);
  if (progress) progress(done, n);
  SCREENER_RETURN_IF_ERROR(CheckMissesUtf8(texts, missing));
  for (std::size_t b = 0; b < missing.first.size(); b += kEncodeChunk) {
    const std::size_t e = std::min(missing.first.size(), b + kEncodeChunk);
    SCREENER_RETURN_IF_ERROR(st.EncodeMisses(texts, missing, b, e, out->data(), &done));
    if (progress && e < missing.first.size()) progress(done, n);
  }
  st.CopyRepeats(missing, out->data(), &done);
  if (progress && !missing.first.empty()) progress(done, n);
  return Status::Ok();
}

Status EncodingCache::Flush() {
  State& st = *state_;
  if (st.flushed_rows == st.keys.size()) return Status::Ok();
  std::string data;
  data.reserve((st.keys.size() - st.flushed_rows) * st.record_bytes);
  for (std::size_t r = st.flushed_rows; r < st.keys.size(); ++r) data += st.RecordBytes(r);

  Fd fd(::open(st.path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (fd.get() < 0) return Status::IOError(Errno("cannot open cache", st.path));
  SCREENER_RETURN_IF_ERROR(Lock(fd.get(), st.path));
  struct stat sb;
  if (::fstat(fd.get(), &sb) != 0) return Status::IOError(Errno("stat failed", st.path));
  const auto size = static_cast<std::size_t>(sb.st_size);
  if (size < st.header.size()) {
    // Deleted or emptied since Open(): start it again.
    SCREENER_RETURN_IF_ERROR(Repair(fd.get(), 0, st.header, st.path));
    SCREENER_RETURN_IF_ERROR(SyncDirectory(std::filesystem::path(st.path).parent_path().string()));
  } else if ((size - st.header.size()) % st.record_bytes != 0) {
    // A partial record (a writer died mid-append): cut it so ours stay aligned.
    const std::size_t aligned = size - (size - st.header.size()) % st.record_bytes;
    SCREENER_RETURN_IF_ERROR(Repair(fd.get(), aligned, st.header, st.path));
  }
  if (::lseek(fd.get(), 0, SEEK_END) < 0) return Status::IOError(Errno("seek failed", st.path));
  SCREENER_RETURN_IF_ERROR(WriteAll(fd.get(), data, st.path));
  if (::fsync(fd.get()) != 0) return Status::IOError(Errno("fsync failed", st.path));
  st.flushed_rows = st.keys.size();
  return Status::Ok();
}

}  // namespace screener
