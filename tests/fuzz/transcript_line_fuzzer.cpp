// Fuzzes one transcripts.jsonl line (common/corpus.h ParseTranscriptLine).
// Property: a line that parses formats to a line that parses to the same
// line (FormatTranscriptLine is its inverse).
#include "common/corpus.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  auto parsed = ParseTranscriptLine(fuzz::AsText(data, size));
  if (!parsed.ok()) return 0;
  const std::string text = FormatTranscriptLine(*parsed);
  auto again = ParseTranscriptLine(text);
  SCREENER_FUZZ_CHECK(again.ok());
  SCREENER_FUZZ_CHECK(FormatTranscriptLine(*again) == text);
  return 0;
}
