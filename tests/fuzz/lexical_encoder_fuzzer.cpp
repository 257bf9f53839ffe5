// Fuzzes the lexical encoder (models/text/lexical_encoder.h) with the shipped
// categories file on arbitrary bytes. Properties: valid UTF-8 encodes to
// dim() finite floats; invalid UTF-8 is an error and leaves zeros.
#include <cmath>
#include <vector>

#include "common/corpus.h"
#include "models/text/lexical_encoder.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  static const auto* encoder =
      LexicalEncoder::Load(SCREENER_SOURCE_DIR "/schema/lexical-categories.json")->release();
  const std::string_view text = fuzz::AsText(data, size);
  std::vector<float> out(encoder->dim(), 1.0f);
  const bool ok = encoder->Encode(text, out.data()).ok();
  SCREENER_FUZZ_CHECK(ok == IsValidUtf8(text));
  for (float v : out) SCREENER_FUZZ_CHECK(ok ? std::isfinite(v) : v == 0.0f);
  return 0;
}
