// Fuzzes labels.csv (common/corpus.h ParseLabels), failing on a bad row and
// skipping bad rows. Property: parsed labels format (FormatLabels) to text
// that parses to the same labels.
#include "common/corpus.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  const std::string_view text = fuzz::AsText(data, size);
  std::vector<std::pair<std::size_t, std::string>> skipped;
  auto lenient = ParseLabels(text, "labels.csv", &skipped);
  auto strict = ParseLabels(text, "labels.csv");
  if (strict.ok()) {
    SCREENER_FUZZ_CHECK(lenient.ok() && skipped.empty() && *lenient == *strict);
  }
  if (!lenient.ok() || lenient->empty()) return 0;
  auto again = ParseLabels(FormatLabels(*lenient), "formatted");
  SCREENER_FUZZ_CHECK(again.ok() && *again == *lenient);
  return 0;
}
