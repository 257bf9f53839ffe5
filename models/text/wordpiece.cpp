#include "models/text/wordpiece.h"

#include <algorithm>
#include <iterator>
#include <utility>

#include "common/corpus.h"

namespace screener {
namespace {

constexpr std::string_view kCls = "[CLS]";
constexpr std::string_view kSep = "[SEP]";
constexpr std::string_view kUnk = "[UNK]";
constexpr std::string_view kPad = "[PAD]";
constexpr std::string_view kContinuation = "##";

// ---------------------------------------------------------------------------
// Character classes. The tables below were generated with Python 3.11
// (unicodedata 14.0.0), the library BERT's tokenizer calls:
//   kPunctuation: ASCII punctuation + every code point whose category is P*.
//   kControl:     categories Cc, Cf, Co minus TAB, LF, CR (BERT's _is_control
//                 without Cn and Cs; Cs cannot occur in valid UTF-8).
//   kLatinLowerFold[c - 0xC0] for c in U+00C0..U+017F:
//                 "".join(x for x in NFD(chr(c).lower()) if category(x) != "Mn")
//                 (always exactly one code point in this block).
// ---------------------------------------------------------------------------
struct CodePointRange {
  char32_t first;
  char32_t last;
};

// clang-format off
constexpr CodePointRange kPunctuation[] = {
    {0x0021, 0x002F}, {0x003A, 0x0040}, {0x005B, 0x0060}, {0x007B, 0x007E},
    {0x00A1, 0x00A1}, {0x00A7, 0x00A7}, {0x00AB, 0x00AB}, {0x00B6, 0x00B7},
    {0x00BB, 0x00BB}, {0x00BF, 0x00BF}, {0x037E, 0x037E}, {0x0387, 0x0387},
    {0x055A, 0x055F}, {0x0589, 0x058A}, {0x05BE, 0x05BE}, {0x05C0, 0x05C0},
    {0x05C3, 0x05C3}, {0x05C6, 0x05C6}, {0x05F3, 0x05F4}, {0x0609, 0x060A},
    {0x060C, 0x060D}, {0x061B, 0x061B}, {0x061D, 0x061F}, {0x066A, 0x066D},
    {0x06D4, 0x06D4}, {0x0700, 0x070D}, {0x07F7, 0x07F9}, {0x0830, 0x083E},
    {0x085E, 0x085E}, {0x0964, 0x0965}, {0x0970, 0x0970}, {0x09FD, 0x09FD},
    {0x0A76, 0x0A76}, {0x0AF0, 0x0AF0}, {0x0C77, 0x0C77}, {0x0C84, 0x0C84},
    {0x0DF4, 0x0DF4}, {0x0E4F, 0x0E4F}, {0x0E5A, 0x0E5B}, {0x0F04, 0x0F12},
    {0x0F14, 0x0F14}, {0x0F3A, 0x0F3D}, {0x0F85, 0x0F85}, {0x0FD0, 0x0FD4},
    {0x0FD9, 0x0FDA}, {0x104A, 0x104F}, {0x10FB, 0x10FB}, {0x1360, 0x1368},
    {0x1400, 0x1400}, {0x166E, 0x166E}, {0x169B, 0x169C}, {0x16EB, 0x16ED},
    {0x1735, 0x1736}, {0x17D4, 0x17D6}, {0x17D8, 0x17DA}, {0x1800, 0x180A},
    {0x1944, 0x1945}, {0x1A1E, 0x1A1F}, {0x1AA0, 0x1AA6}, {0x1AA8, 0x1AAD},
    {0x1B5A, 0x1B60}, {0x1B7D, 0x1B7E}, {0x1BFC, 0x1BFF}, {0x1C3B, 0x1C3F},
    {0x1C7E, 0x1C7F}, {0x1CC0, 0x1CC7}, {0x1CD3, 0x1CD3}, {0x2010, 0x2027},
    {0x2030, 0x2043}, {0x2045, 0x2051}, {0x2053, 0x205E}, {0x207D, 0x207E},
    {0x208D, 0x208E}, {0x2308, 0x230B}, {0x2329, 0x232A}, {0x2768, 0x2775},
    {0x27C5, 0x27C6}, {0x27E6, 0x27EF}, {0x2983, 0x2998}, {0x29D8, 0x29DB},
    {0x29FC, 0x29FD}, {0x2CF9, 0x2CFC}, {0x2CFE, 0x2CFF}, {0x2D70, 0x2D70},
    {0x2E00, 0x2E2E}, {0x2E30, 0x2E4F}, {0x2E52, 0x2E5D}, {0x3001, 0x3003},
    {0x3008, 0x3011}, {0x3014, 0x301F}, {0x3030, 0x3030}, {0x303D, 0x303D},
    {0x30A0, 0x30A0}, {0x30FB, 0x30FB}, {0xA4FE, 0xA4FF}, {0xA60D, 0xA60F},
    {0xA673, 0xA673}, {0xA67E, 0xA67E}, {0xA6F2, 0xA6F7}, {0xA874, 0xA877},
    {0xA8CE, 0xA8CF}, {0xA8F8, 0xA8FA}, {0xA8FC, 0xA8FC}, {0xA92E, 0xA92F},
    {0xA95F, 0xA95F}, {0xA9C1, 0xA9CD}, {0xA9DE, 0xA9DF}, {0xAA5C, 0xAA5F},
    {0xAADE, 0xAADF}, {0xAAF0, 0xAAF1}, {0xABEB, 0xABEB}, {0xFD3E, 0xFD3F},
    {0xFE10, 0xFE19}, {0xFE30, 0xFE52}, {0xFE54, 0xFE61}, {0xFE63, 0xFE63},
    {0xFE68, 0xFE68}, {0xFE6A, 0xFE6B}, {0xFF01, 0xFF03}, {0xFF05, 0xFF0A},
    {0xFF0C, 0xFF0F}, {0xFF1A, 0xFF1B}, {0xFF1F, 0xFF20}, {0xFF3B, 0xFF3D},
    {0xFF3F, 0xFF3F}, {0xFF5B, 0xFF5B}, {0xFF5D, 0xFF5D}, {0xFF5F, 0xFF65},
    {0x10100, 0x10102}, {0x1039F, 0x1039F}, {0x103D0, 0x103D0}, {0x1056F, 0x1056F},
    {0x10857, 0x10857}, {0x1091F, 0x1091F}, {0x1093F, 0x1093F}, {0x10A50, 0x10A58},
    {0x10A7F, 0x10A7F}, {0x10AF0, 0x10AF6}, {0x10B39, 0x10B3F}, {0x10B99, 0x10B9C},
    {0x10EAD, 0x10EAD}, {0x10F55, 0x10F59}, {0x10F86, 0x10F89}, {0x11047, 0x1104D},
    {0x110BB, 0x110BC}, {0x110BE, 0x110C1}, {0x11140, 0x11143}, {0x11174, 0x11175},
    {0x111C5, 0x111C8}, {0x111CD, 0x111CD}, {0x111DB, 0x111DB}, {0x111DD, 0x111DF},
    {0x11238, 0x1123D}, {0x112A9, 0x112A9}, {0x1144B, 0x1144F}, {0x1145A, 0x1145B},
    {0x1145D, 0x1145D}, {0x114C6, 0x114C6}, {0x115C1, 0x115D7}, {0x11641, 0x11643},
    {0x11660, 0x1166C}, {0x116B9, 0x116B9}, {0x1173C, 0x1173E}, {0x1183B, 0x1183B},
    {0x11944, 0x11946}, {0x119E2, 0x119E2}, {0x11A3F, 0x11A46}, {0x11A9A, 0x11A9C},
    {0x11A9E, 0x11AA2}, {0x11C41, 0x11C45}, {0x11C70, 0x11C71}, {0x11EF7, 0x11EF8},
    {0x11FFF, 0x11FFF}, {0x12470, 0x12474}, {0x12FF1, 0x12FF2}, {0x16A6E, 0x16A6F},
    {0x16AF5, 0x16AF5}, {0x16B37, 0x16B3B}, {0x16B44, 0x16B44}, {0x16E97, 0x16E9A},
    {0x16FE2, 0x16FE2}, {0x1BC9F, 0x1BC9F}, {0x1DA87, 0x1DA8B}, {0x1E95E, 0x1E95F},
};
constexpr CodePointRange kControl[] = {
    {0x0000, 0x0008}, {0x000B, 0x000C}, {0x000E, 0x001F}, {0x007F, 0x009F},
    {0x00AD, 0x00AD}, {0x0600, 0x0605}, {0x061C, 0x061C}, {0x06DD, 0x06DD},
    {0x070F, 0x070F}, {0x0890, 0x0891}, {0x08E2, 0x08E2}, {0x180E, 0x180E},
    {0x200B, 0x200F}, {0x202A, 0x202E}, {0x2060, 0x2064}, {0x2066, 0x206F},
    {0xE000, 0xF8FF}, {0xFEFF, 0xFEFF}, {0xFFF9, 0xFFFB}, {0x110BD, 0x110BD},
    {0x110CD, 0x110CD}, {0x13430, 0x13438}, {0x1BCA0, 0x1BCA3}, {0x1D173, 0x1D17A},
    {0xE0001, 0xE0001}, {0xE0020, 0xE007F}, {0xF0000, 0xFFFFD}, {0x100000, 0x10FFFD},
};
constexpr char16_t kLatinLowerFold[] = {
    /* U+00C0 */ 0x0061, 0x0061, 0x0061, 0x0061, 0x0061, 0x0061, 0x00E6, 0x0063,
    /* U+00C8 */ 0x0065, 0x0065, 0x0065, 0x0065, 0x0069, 0x0069, 0x0069, 0x0069,
    /* U+00D0 */ 0x00F0, 0x006E, 0x006F, 0x006F, 0x006F, 0x006F, 0x006F, 0x00D7,
    /* U+00D8 */ 0x00F8, 0x0075, 0x0075, 0x0075, 0x0075, 0x0079, 0x00FE, 0x00DF,
    /* U+00E0 */ 0x0061, 0x0061, 0x0061, 0x0061, 0x0061, 0x0061, 0x00E6, 0x0063,
    /* U+00E8 */ 0x0065, 0x0065, 0x0065, 0x0065, 0x0069, 0x0069, 0x0069, 0x0069,
    /* U+00F0 */ 0x00F0, 0x006E, 0x006F, 0x006F, 0x006F, 0x006F, 0x006F, 0x00F7,
    /* U+00F8 */ 0x00F8, 0x0075, 0x0075, 0x0075, 0x0075, 0x0079, 0x00FE, 0x0079,
    /* U+0100 */ 0x0061, 0x0061, 0x0061, 0x0061, 0x0061, 0x0061, 0x0063, 0x0063,
    /* U+0108 */ 0x0063, 0x0063, 0x0063, 0x0063, 0x0063, 0x0063, 0x0064, 0x0064,
    /* U+0110 */ 0x0111, 0x0111, 0x0065, 0x0065, 0x0065, 0x0065, 0x0065, 0x0065,
    /* U+0118 */ 0x0065, 0x0065, 0x0065, 0x0065, 0x0067, 0x0067, 0x0067, 0x0067,
    /* U+0120 */ 0x0067, 0x0067, 0x0067, 0x0067, 0x0068, 0x0068, 0x0127, 0x0127,
    /* U+0128 */ 0x0069, 0x0069, 0x0069, 0x0069, 0x0069, 0x0069, 0x0069, 0x0069,
    /* U+0130 */ 0x0069, 0x0131, 0x0133, 0x0133, 0x006A, 0x006A, 0x006B, 0x006B,
    /* U+0138 */ 0x0138, 0x006C, 0x006C, 0x006C, 0x006C, 0x006C, 0x006C, 0x0140,
    /* U+0140 */ 0x0140, 0x0142, 0x0142, 0x006E, 0x006E, 0x006E, 0x006E, 0x006E,
    /* U+0148 */ 0x006E, 0x0149, 0x014B, 0x014B, 0x006F, 0x006F, 0x006F, 0x006F,
    /* U+0150 */ 0x006F, 0x006F, 0x0153, 0x0153, 0x0072, 0x0072, 0x0072, 0x0072,
    /* U+0158 */ 0x0072, 0x0072, 0x0073, 0x0073, 0x0073, 0x0073, 0x0073, 0x0073,
    /* U+0160 */ 0x0073, 0x0073, 0x0074, 0x0074, 0x0074, 0x0074, 0x0167, 0x0167,
    /* U+0168 */ 0x0075, 0x0075, 0x0075, 0x0075, 0x0075, 0x0075, 0x0075, 0x0075,
    /* U+0170 */ 0x0075, 0x0075, 0x0075, 0x0075, 0x0077, 0x0077, 0x0079, 0x0079,
    /* U+0178 */ 0x0079, 0x007A, 0x007A, 0x007A, 0x007A, 0x007A, 0x007A, 0x017F,
};
// clang-format on

constexpr char32_t kLatinFoldFirst = 0x00C0;
constexpr char32_t kLatinFoldLast = 0x017F;
static_assert(std::size(kLatinLowerFold) == kLatinFoldLast - kLatinFoldFirst + 1);

template <std::size_t N>
bool InRanges(const CodePointRange (&table)[N], char32_t c) {
  const CodePointRange* it =
      std::lower_bound(std::begin(table), std::end(table), c,
                       [](const CodePointRange& r, char32_t v) { return r.last < v; });
  return it != std::end(table) && it->first <= c;
}

// BERT _is_whitespace (TAB, LF, CR, Zs) plus U+2028/U+2029, which Python's
// str.split() also splits on after cleaning.
bool IsWhitespace(char32_t c) {
  switch (c) {
    case U' ':
    case U'\t':
    case U'\n':
    case U'\r':
    case 0x00A0:
    case 0x1680:
    case 0x2028:
    case 0x2029:
    case 0x202F:
    case 0x205F:
    case 0x3000:
      return true;
    default:
      return c >= 0x2000 && c <= 0x200A;
  }
}

bool IsControl(char32_t c) {
  if (c < 0x80) return (c < 0x20 && c != U'\t' && c != U'\n' && c != U'\r') || c == 0x7F;
  return InRanges(kControl, c);
}

bool IsPunctuation(char32_t c) {
  if (c < 0x80) {
    return (c >= 33 && c <= 47) || (c >= 58 && c <= 64) || (c >= 91 && c <= 96) ||
           (c >= 123 && c <= 126);
  }
  return InRanges(kPunctuation, c);
}

// BERT _is_chinese_char: the CJK Unified Ideographs blocks and extensions.
bool IsCjk(char32_t c) {
  return (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0x3400 && c <= 0x4DBF) ||
         (c >= 0x20000 && c <= 0x2A6DF) || (c >= 0x2A700 && c <= 0x2B73F) ||
         (c >= 0x2B740 && c <= 0x2B81F) || (c >= 0x2B820 && c <= 0x2CEAF) ||
         (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x2F800 && c <= 0x2FA1F);
}

// Combining Diacritical Marks (all category Mn), dropped when lower-casing.
bool IsCombiningMark(char32_t c) { return c >= 0x0300 && c <= 0x036F; }

// Lower-case + strip accents for the covered blocks (header: "Coverage").
char32_t LowerFold(char32_t c) {
  if (c >= U'A' && c <= U'Z') return c + (U'a' - U'A');
  if (c >= kLatinFoldFirst && c <= kLatinFoldLast) return kLatinLowerFold[c - kLatinFoldFirst];
  return c;
}

// ---------------------------------------------------------------------------
// UTF-8
// ---------------------------------------------------------------------------

// Decodes the code point at s[*i] and advances *i. Precondition: s is valid
// UTF-8 (checked by IsValidUtf8 first).
char32_t DecodeUtf8(std::string_view s, std::size_t* i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(*i);
  std::size_t len = 1;
  char32_t c = b0;
  if (b0 >= 0xF0) {
    len = 4, c = b0 & 0x07;
  } else if (b0 >= 0xE0) {
    len = 3, c = b0 & 0x0F;
  } else if (b0 >= 0xC0) {
    len = 2, c = b0 & 0x1F;
  }
  for (std::size_t k = 1; k < len; ++k) c = (c << 6) | (byte(*i + k) & 0x3F);
  *i += len;
  return c;
}

void AppendUtf8(char32_t c, std::string* out) {
  if (c < 0x80) {
    out->push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (c >> 6)));
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (c >> 12)));
    out->push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (c >> 18)));
    out->push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

// BasicTokenizer (steps 1-4 of the header) in one pass: calls
// on_word(std::string_view) for every word, in order. The per-character
// steps commute with BERT's whole-string passes for the covered characters.
template <typename OnWord>
Status ForEachBasicWord(std::string_view text, bool lower_case, OnWord&& on_word) {
  std::string word;
  const auto flush = [&] {
    if (!word.empty()) {
      on_word(std::string_view(word));
      word.clear();
    }
  };
  std::size_t bad = 0;
  if (!IsValidUtf8(text, &bad)) {
    return Status::InvalidArgument("invalid UTF-8 at byte " + std::to_string(bad));
  }
  for (std::size_t i = 0; i < text.size();) {
    char32_t c = DecodeUtf8(text, &i);
    if (c == 0 || c == 0xFFFD || IsControl(c)) continue;
    if (IsWhitespace(c)) {
      flush();
      continue;
    }
    if (lower_case) {
      c = LowerFold(c);
      if (IsCombiningMark(c)) continue;
    }
    if (IsCjk(c) || IsPunctuation(c)) {
      flush();
      AppendUtf8(c, &word);
      flush();
      continue;
    }
    AppendUtf8(c, &word);
  }
  flush();
  return Status::Ok();
}

}  // namespace

// ---------------------------------------------------------------------------
// Construction
// ---------------------------------------------------------------------------

Result<WordpieceTokenizer> WordpieceTokenizer::Load(const std::string& vocab_path,
                                                    const WordpieceOptions& options) {
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(vocab_path));
  return FromVocabText(text, vocab_path, options);
}

Result<WordpieceTokenizer> WordpieceTokenizer::FromVocabText(std::string_view vocab_text,
                                                             const std::string& source_name,
                                                             const WordpieceOptions& options) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (vocab_text.substr(0, kBom.size()) == kBom) vocab_text.remove_prefix(kBom.size());
  std::vector<std::string> tokens;
  std::vector<std::size_t> lines;
  std::size_t line = 0;
  while (!vocab_text.empty()) {
    ++line;
    const std::size_t nl = vocab_text.find('\n');
    std::string_view token = vocab_text.substr(0, nl);
    vocab_text.remove_prefix(nl == std::string_view::npos ? vocab_text.size() : nl + 1);
    if (!token.empty() && token.back() == '\r') token.remove_suffix(1);
    tokens.emplace_back(token);
    lines.push_back(line);
  }
  return Build(std::move(tokens), std::move(lines), source_name, options);
}

Result<WordpieceTokenizer> WordpieceTokenizer::FromTokens(const std::vector<std::string>& tokens,
                                                          const WordpieceOptions& options) {
  std::vector<std::size_t> lines(tokens.size());
  for (std::size_t i = 0; i < lines.size(); ++i) lines[i] = i + 1;
  return Build(tokens, std::move(lines), "<tokens>", options);
}

Result<WordpieceTokenizer> WordpieceTokenizer::Build(std::vector<std::string> tokens,
                                                     std::vector<std::size_t> lines,
                                                     const std::string& source_name,
                                                     const WordpieceOptions& options) {
  if (options.max_input_chars_per_word == 0) {
    return Status::InvalidArgument("max_input_chars_per_word must be positive");
  }
  WordpieceTokenizer t;
  t.options_ = options;
  t.token_to_id_.reserve(tokens.size());
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string where = source_name + ":" + std::to_string(lines[i]) + ": ";
    const std::string& token = tokens[i];
    if (token.empty()) return Status::InvalidArgument(where + "empty token (blank line)");
    if (!IsValidUtf8(token)) return Status::InvalidArgument(where + "token is not valid UTF-8");
    const auto [it, inserted] = t.token_to_id_.emplace(token, static_cast<std::int64_t>(i));
    if (!inserted) {
      return Status::InvalidArgument(where + "duplicate token \"" + token + "\" (first on line " +
                                     std::to_string(lines[static_cast<std::size_t>(it->second)]) +
                                     ")");
    }
    t.max_token_bytes_ = std::max(t.max_token_bytes_, token.size());
  }
  std::string missing;
  for (const std::string_view special : {kCls, kSep, kUnk, kPad}) {
    if (!t.token_to_id_.contains(special)) {
      missing += missing.empty() ? "" : " ";
      missing += special;
    }
  }
  if (!missing.empty()) {
    return Status::InvalidArgument(source_name + ": missing required special token(s) " + missing +
                                   " (" + std::to_string(tokens.size()) + " tokens read)");
  }
  t.cls_id_ = t.token_to_id_.find(kCls)->second;
  t.sep_id_ = t.token_to_id_.find(kSep)->second;
  t.unk_id_ = t.token_to_id_.find(kUnk)->second;
  t.pad_id_ = t.token_to_id_.find(kPad)->second;
  t.id_to_token_ = std::move(tokens);
  return t;
}

// ---------------------------------------------------------------------------
// Tokenisation
// ---------------------------------------------------------------------------

std::optional<std::int64_t> WordpieceTokenizer::TokenToId(std::string_view token) const {
  const auto it = token_to_id_.find(token);
  if (it == token_to_id_.end()) return std::nullopt;
  return it->second;
}

void WordpieceTokenizer::AppendWordIds(std::string_view word, std::vector<std::int64_t>* ids,
                                       std::string* scratch) const {
  // Byte offset of every code point boundary (bounds[k] = start of code point k).
  std::vector<std::size_t> bounds;
  bounds.reserve(word.size() + 1);
  for (std::size_t i = 0; i < word.size(); ++i) {
    if ((static_cast<unsigned char>(word[i]) & 0xC0) != 0x80) bounds.push_back(i);
  }
  const std::size_t num_chars = bounds.size();
  bounds.push_back(word.size());
  if (num_chars > options_.max_input_chars_per_word) {
    ids->push_back(unk_id_);
    return;
  }
  const std::size_t first = ids->size();
  std::size_t start = 0;
  while (start < num_chars) {
    std::size_t end = num_chars;
    bool found = false;
    for (; end > start; --end) {
      const std::string_view sub = word.substr(bounds[start], bounds[end] - bounds[start]);
      const std::size_t prefix = start > 0 ? kContinuation.size() : 0;
      if (sub.size() + prefix > max_token_bytes_) continue;
      decltype(token_to_id_)::const_iterator it;
      if (start == 0) {
        it = token_to_id_.find(sub);
      } else {
        scratch->assign(kContinuation);
        scratch->append(sub);
        it = token_to_id_.find(std::string_view(*scratch));
      }
      if (it != token_to_id_.end()) {
        ids->push_back(it->second);
        found = true;
        break;
      }
    }
    if (!found) {
      ids->resize(first);
      ids->push_back(unk_id_);
      return;
    }
    start = end;
  }
}

Status WordpieceTokenizer::BasicTokenize(std::string_view text,
                                         std::vector<std::string>* words) const {
  words->clear();
  return ForEachBasicWord(text, options_.do_lower_case,
                          [&](std::string_view word) { words->emplace_back(word); });
}

Status WordpieceTokenizer::TokenizeToIds(std::string_view text,
                                         std::vector<std::int64_t>* ids) const {
  ids->clear();
  std::string scratch;
  return ForEachBasicWord(text, options_.do_lower_case,
                          [&](std::string_view word) { AppendWordIds(word, ids, &scratch); });
}

Status WordpieceTokenizer::Tokenize(std::string_view text, std::vector<std::string>* pieces) const {
  pieces->clear();
  std::vector<std::int64_t> ids;
  SCREENER_RETURN_IF_ERROR(TokenizeToIds(text, &ids));
  pieces->reserve(ids.size());
  for (const std::int64_t id : ids) pieces->push_back(IdToToken(id));
  return Status::Ok();
}

Status WordpieceTokenizer::Encode(std::string_view text, std::size_t max_len,
                                  WordpieceEncoding* out) const {
  if (max_len < 2) {
    return Status::InvalidArgument("max_len must be at least 2 (room for [CLS] and [SEP]), got " +
                                   std::to_string(max_len));
  }
  std::vector<std::int64_t>& ids = out->input_ids;
  ids.clear();
  ids.push_back(cls_id_);
  std::string scratch;
  SCREENER_RETURN_IF_ERROR(
      ForEachBasicWord(text, options_.do_lower_case, [&](std::string_view word) {
        // Words past the limit cannot change the kept ids; still counted.
        AppendWordIds(word, &ids, &scratch);
      }));
  out->num_pieces = ids.size() - 1;
  out->truncated = out->num_pieces > max_len - 2;
  if (out->truncated) ids.resize(max_len - 1);
  ids.push_back(sep_id_);
  out->attention_mask.assign(ids.size(), 1);
  return Status::Ok();
}

void WordpieceTokenizer::PackBatch(const std::vector<const WordpieceEncoding*>& rows,
                                   std::size_t max_len, WordpiecePadding padding,
                                   WordpieceBatch* out) const {
  std::size_t cols = padding == WordpiecePadding::kMaxLength && !rows.empty() ? max_len : 0;
  for (const WordpieceEncoding* row : rows) cols = std::max(cols, row->input_ids.size());
  out->rows = rows.size();
  out->cols = cols;
  out->input_ids.assign(out->rows * cols, pad_id_);
  out->attention_mask.assign(out->rows * cols, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const WordpieceEncoding& row = *rows[r];
    std::copy(row.input_ids.begin(), row.input_ids.end(), out->input_ids.begin() + r * cols);
    std::copy(row.attention_mask.begin(), row.attention_mask.end(),
              out->attention_mask.begin() + r * cols);
  }
}

Status WordpieceTokenizer::EncodeBatch(const std::vector<std::string_view>& texts,
                                       std::size_t max_len, WordpiecePadding padding,
                                       WordpieceBatch* out) const {
  std::vector<WordpieceEncoding> encodings(texts.size());
  std::vector<const WordpieceEncoding*> rows(texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    Status s = Encode(texts[i], max_len, &encodings[i]);
    if (!s.ok()) return s.WithContext("text " + std::to_string(i));
    rows[i] = &encodings[i];
  }
  PackBatch(rows, max_len, padding, out);
  return Status::Ok();
}

}  // namespace screener
