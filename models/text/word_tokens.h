// Word tokenisation shared by the word-based encoders (counts, lexical).
//
// Lower-cases ASCII letters, splits on anything that is not a letter, digit,
// apostrophe (inside a word) or a byte >= 0x80 (so UTF-8 words stay whole),
// folds U+2019 to '\''. "Well, I-I don't KNOW." -> {"well", "i", "i",
// "don't", "know"}.
//
// Thread-safety: pure functions.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace screener {

// Appends the tokens of `text` to *out (cleared first).
void TokenizeWords(std::string_view text, std::vector<std::string>* out);

// Convenience overload.
std::vector<std::string> TokenizeWords(std::string_view text);

}  // namespace screener
