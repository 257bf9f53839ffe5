// Fuzzes the bundle manifest reader (models/runtime/bundle_manifest.h
// FromJson). Property: a manifest that parses writes (ToJson) to text that
// parses and writes to the same text.
#include "models/runtime/bundle_manifest.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  auto manifest = BundleManifest::FromJson(std::string(fuzz::AsText(data, size)));
  if (!manifest.ok()) return 0;
  const std::string text = manifest->ToJson();
  auto again = BundleManifest::FromJson(text);
  SCREENER_FUZZ_CHECK(again.ok());
  SCREENER_FUZZ_CHECK(again->ToJson() == text);
  return 0;
}
