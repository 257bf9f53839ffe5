#include "models/text/word_tokens.h"

namespace screener {

void TokenizeWords(std::string_view text, std::vector<std::string>* out) {
  out->clear();
  std::string cur;
  auto flush = [&] {
    while (!cur.empty() && cur.back() == '\'') cur.pop_back();
    std::size_t lead = 0;
    while (lead < cur.size() && cur[lead] == '\'') ++lead;
    if (lead < cur.size()) out->emplace_back(cur.substr(lead));
    cur.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 'A' && c <= 'Z') {
      cur.push_back(static_cast<char>(c - 'A' + 'a'));
    } else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) {  // NOLINT(bugprone-branch-clone)
      // (the same body as the c >= 0x80 branch below, which must follow the U+2019 one)
      cur.push_back(static_cast<char>(c));
    } else if (c == '\'') {
      cur.push_back('\'');
    } else if (c == 0xE2 && i + 2 < text.size() &&
               static_cast<unsigned char>(text[i + 1]) == 0x80 &&
               static_cast<unsigned char>(text[i + 2]) == 0x99) {
      cur.push_back('\'');  // U+2019
      i += 2;
    } else if (c >= 0x80) {
      cur.push_back(static_cast<char>(c));
    } else {
      flush();
    }
  }
  flush();
}

std::vector<std::string> TokenizeWords(std::string_view text) {
  std::vector<std::string> out;
  TokenizeWords(text, &out);
  return out;
}

}  // namespace screener
