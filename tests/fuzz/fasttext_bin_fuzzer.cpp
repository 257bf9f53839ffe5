// Fuzzes the fastText .bin validation (models/text/fasttext_encoder.h Load):
// the input is written to a scratch file (under /dev/shm when present) and
// loaded. The validation must refuse everything libfasttext cannot read
// safely (libfasttext itself checks nothing). Property: a model that loads
// encodes a text into dim() finite floats.
//
// SCREENER_FUZZ_WRITE_SEED=<file> trains a tiny model (dim 4, 50 buckets,
// hierarchical softmax) to <file> and exits: how corpus/fasttext_bin/ was
// seeded.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "models/text/fasttext_encoder.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace screener;

std::string g_path;

void WriteSeed(const char* out) {
  FasttextTrainOptions o;
  o.dim = 4;
  o.epoch = 1;
  o.min_count = 1;
  o.minn = 2;
  o.maxn = 3;
  o.bucket = 50;
  o.loss = FasttextLoss::kHierarchicalSoftmax;
  const std::vector<std::string> texts = {"the boy takes a cookie", "the girl is washing dishes",
                                          "um the water is overflowing"};
  SCREENER_FUZZ_CHECK(FasttextEncoder::Train(texts, o, out).ok());
  std::exit(0);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  g_path = std::string(base) + "/screener-fuzz-fasttext-" + std::to_string(::getpid()) + ".bin";
  std::atexit([] { std::filesystem::remove(g_path); });
  if (const char* seed = std::getenv("SCREENER_FUZZ_WRITE_SEED")) WriteSeed(seed);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::ofstream(g_path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  auto encoder = FasttextEncoder::Load(g_path);
  if (!encoder.ok()) return 0;
  std::vector<float> out((*encoder)->dim());
  const Status encoded = (*encoder)->Encode("the boy takes a cookie", out.data());
  if (!encoded.ok()) std::fprintf(stderr, "%s\n", encoded.ToString().c_str());
  SCREENER_FUZZ_CHECK(encoded.ok());
  for (float v : out) SCREENER_FUZZ_CHECK(std::isfinite(v));
  return 0;
}
