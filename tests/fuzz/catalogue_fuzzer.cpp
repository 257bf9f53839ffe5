// Fuzzes the question catalogue loader (common/catalogue.h FromJson).
// Property: a loaded catalogue's lookups agree with its entries.
#include "common/catalogue.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  auto catalogue = QuestionCatalogue::FromJson(fuzz::AsText(data, size), "questions.json");
  if (!catalogue.ok()) return 0;
  for (std::size_t i = 0; i < catalogue->size(); ++i) {
    SCREENER_FUZZ_CHECK(catalogue->IndexOf(catalogue->question(i).id) == i);
  }
  SCREENER_FUZZ_CHECK(catalogue->goodbye_index() < catalogue->size());
  return 0;
}
