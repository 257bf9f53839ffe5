// Fuzzes the lexical-categories loader (models/text/lexical_encoder.h
// FromJson). Property: an encoder that loads encodes a few texts into
// dim() finite floats.
#include <cmath>
#include <vector>

#include "models/text/lexical_encoder.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  auto encoder = LexicalEncoder::FromJson(fuzz::AsText(data, size), "lexical-categories.json");
  if (!encoder.ok()) return 0;
  std::vector<float> out((*encoder)->dim());
  for (std::string_view text : {"", "um I think the boy is taking cookies", "uh, well... no"}) {
    SCREENER_FUZZ_CHECK((*encoder)->Encode(text, out.data()).ok());
    for (float v : out) SCREENER_FUZZ_CHECK(std::isfinite(v));
  }
  return 0;
}
