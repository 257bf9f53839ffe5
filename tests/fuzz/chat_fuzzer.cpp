// Fuzzes the CHAT reader (common/chat.h): ParseChat on the whole input, and
// CleanChatUtterance on it as one main tier, in both modes. Properties: a
// cleaned text is words separated by single spaces (no leading, trailing or
// double space); ParseChat returns no empty utterance.
#include "common/chat.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

void CheckWords(std::string_view text) {
  if (text.empty()) return;
  SCREENER_FUZZ_CHECK(text.front() != ' ' && text.back() != ' ');
  SCREENER_FUZZ_CHECK(text.find("  ") == std::string_view::npos);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace screener;
  const std::string_view input = fuzz::AsText(data, size);
  for (bool verbatim : {false, true}) {
    ChatCleanOptions options;
    options.verbatim = verbatim;
    options.keep_unknown_as_unk = verbatim;
    CheckWords(CleanChatUtterance(input, options).text);
    auto parsed = ParseChat(input, "fuzz.cha", options);
    if (!parsed.ok()) continue;
    for (const ChatUtterance& u : parsed->utterances) {
      SCREENER_FUZZ_CHECK(!u.text.empty());
      CheckWords(u.text);
    }
  }
  return 0;
}
