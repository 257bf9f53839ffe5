// On-disk cache of encoded response vectors, so re-running an experiment does
// not re-encode every response (fastText and TorchScript encoders are slow on
// large corpora).
//
// Keying: one file per encoder id, and within it one record per text keyed by
// the SHA-256 of the text's bytes (collisions are not a practical concern).
// A changed encoder has a different id (encoder.h), so it opens another file
// and never reads vectors of the old one; the file's header holds the full id
// and the dimension, and a file whose header names another id is never read.
//
// File: <dir>/<FileName(encoder.id())>, little-endian:
//   header  "SCRCACHE" | u32 format version (1) | u32 dim | u32 id length |
//           id bytes | u64 FNV-1a-64 of the header bytes before it
//   records key (32 bytes, SHA-256 of the text) | dim x f32 |
//           u64 FNV-1a-64 of key and floats
// Records are only appended. Open() reads them all into a hash map and checks
// every checksum; a damaged header, a record whose checksum fails, or a
// truncated last record is detected and repaired in place with a warning
// (logged and returned by warning()): the file is cut back to the last good
// record (or to a fresh header), so the cache loses entries but never returns
// garbage. Flush() appends new records with one write() and fsync()s.
// Processes sharing a cache serialise on flock() while opening and flushing;
// each process sees only what was on disk when it opened.
//
// Thread-safety: none; use one EncodingCache from one thread at a time. The
// encoder must outlive the cache.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "models/text/encoder.h"

namespace screener {

// Progress of a long run: `done` of `total` items finished. Called on the
// caller's thread.
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

class EncodingCache {
 public:
  // Opens (creating `dir` and the file when missing) the cache of `encoder`
  // in `dir`. Repairs a damaged file as described above (not an error).
  // Errors: kIOError when the directory or file cannot be created, read,
  // locked or repaired; kInvalidArgument for an encoder id over 4096 bytes.
  static Result<EncodingCache> Open(const std::string& dir, const Encoder& encoder);

  EncodingCache(EncodingCache&&) noexcept;
  EncodingCache& operator=(EncodingCache&&) noexcept;
  // Flushes unwritten vectors (best effort; a failure is logged). Call
  // Flush() to see errors.
  ~EncodingCache();

  // Writes the vectors of `texts` to *out as a row-major texts.size() x dim()
  // matrix: cached ones are copied, the rest are encoded with
  // encoder.EncodeBatch() (in chunks of kEncodeChunk, each distinct text once)
  // and added to the cache in memory (Flush() writes them). `progress`, when
  // set, is called after the lookups and after every chunk.
  // Counting: a text served from the cache, or a repeat within this call of a
  // text just encoded, is a hit; every distinct text encoded is a miss.
  // Errors: kInvalidArgument for an uncached text that is not valid UTF-8
  // (names its index; checked before anything is encoded); the encoder's
  // errors (prefixed with the range of text indices in the failing chunk;
  // vectors of earlier chunks stay cached); kInternal when the encoder
  // returns a wrong-sized batch.
  Status EncodeAll(const std::vector<std::string>& texts, std::vector<float>* out,
                   const ProgressFn& progress = nullptr);

  // Appends the vectors added since the last Flush() and fsync()s.
  // Errors: kIOError (the vectors stay pending and a later Flush() retries).
  Status Flush();

  std::size_t hits() const;
  std::size_t misses() const;
  // Vectors held (loaded plus added).
  std::size_t size() const;
  std::size_t dim() const;
  // The cache file.
  const std::string& path() const;
  // Empty when the file was sound at Open(); otherwise what was repaired.
  const std::string& warning() const;

  // Texts passed to one EncodeBatch() call.
  static constexpr std::size_t kEncodeChunk = 256;

  // "<id with characters outside [A-Za-z0-9._-] replaced by '_', at most 96
  // characters>-<16 hex digits of FNV-1a-64 of the id>.bin", e.g.
  // "counts_v1_3f2a0c9d1e7b-9c1f0a2b3c4d5e6f.bin".
  static std::string FileName(std::string_view encoder_id);

 private:
  struct State;
  explicit EncodingCache(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace screener
