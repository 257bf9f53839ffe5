// Fuzzes the encoding cache's file reader (models/text/encoding_cache.h): the
// input is the cache file of a fixed 3-dimensional encoder, opened from a
// scratch directory (under /dev/shm when present). Properties: Open repairs
// whatever it finds (no error); after a lookup and a Flush, reopening finds a
// clean file (no warning) holding the same number of vectors.
//
// SCREENER_FUZZ_WRITE_SEED=<file> writes a valid cache file (two records) to
// <file> and exits: how corpus/encoding_cache/ was seeded.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "models/text/encoding_cache.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace screener;

class FixedEncoder : public Encoder {
 public:
  const std::string& id() const override { return id_; }
  std::size_t dim() const override { return 3; }
  Status Encode(std::string_view text, float* out) const override {
    for (std::size_t i = 0; i < 3; ++i) out[i] = static_cast<float>(text.size() + i);
    return Status::Ok();
  }

 private:
  std::string id_ = "fuzz/v1";
};

const FixedEncoder kEncoder;
std::string g_dir;

std::string CachePath() { return g_dir + "/" + EncodingCache::FileName(kEncoder.id()); }

void WriteSeed(const char* out) {
  std::filesystem::remove(CachePath());
  auto cache = EncodingCache::Open(g_dir, kEncoder);
  std::vector<float> v;
  SCREENER_FUZZ_CHECK(cache.ok() && cache->EncodeAll({"a", "bc"}, &v).ok() && cache->Flush().ok());
  std::ifstream in(CachePath(), std::ios::binary);
  std::ofstream(out, std::ios::binary) << in.rdbuf();
  std::exit(0);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  g_dir = std::string(base) + "/screener-fuzz-cache-" + std::to_string(::getpid());
  std::filesystem::create_directories(g_dir);
  std::atexit([] { std::filesystem::remove_all(g_dir); });
  if (const char* seed = std::getenv("SCREENER_FUZZ_WRITE_SEED")) WriteSeed(seed);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::ofstream(CachePath(), std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  auto cache = EncodingCache::Open(g_dir, kEncoder);
  SCREENER_FUZZ_CHECK(cache.ok());
  std::vector<float> v;
  SCREENER_FUZZ_CHECK(cache->EncodeAll({"a", "bc", "new"}, &v).ok());
  SCREENER_FUZZ_CHECK(v.size() == 9 && cache->Flush().ok());
  const std::size_t held = cache->size();
  auto again = EncodingCache::Open(g_dir, kEncoder);
  SCREENER_FUZZ_CHECK(again.ok() && again->warning().empty() && again->size() == held);
  return 0;
}
