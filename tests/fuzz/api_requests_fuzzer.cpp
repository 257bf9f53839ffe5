// Fuzzes the v1 request parsers (common/api/v1.h Parse*Request). The first
// byte picks the parser and the content type; the rest is the body.
// Property: a parsed request writes (ToJson) to a body that parses to the
// same request.
#include "common/api/v1.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

template <typename Parse>
void CheckRoundTrip(Parse parse, std::string_view body, std::string_view content_type) {
  auto request = parse(body, content_type);
  if (!request.ok()) return;
  const std::string json = screener::api::ToJson(*request);
  auto again = parse(json, "application/json");
  SCREENER_FUZZ_CHECK(again.ok());
  SCREENER_FUZZ_CHECK(screener::api::ToJson(*again) == json);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener::api;
  if (size == 0) return 0;
  const std::string_view body = screener::fuzz::AsText(data + 1, size - 1);
  static constexpr std::string_view kTypes[] = {
      "application/json", "application/json; charset=utf-8", "APPLICATION/JSON", "text/plain", ""};
  const std::string_view type = kTypes[(data[0] >> 2) % std::size(kTypes)];
  switch (data[0] % 3) {
    case 0:
      CheckRoundTrip(ParseCreateSessionRequest, body, type);
      break;
    case 1:
      CheckRoundTrip(ParseTurnRequest, body, type);
      break;
    default:
      CheckRoundTrip(ParseEndSessionRequest, body, type);
      break;
  }
  return 0;
}
