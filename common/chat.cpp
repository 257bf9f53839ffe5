// TalkBank CHAT reader. See chat.h and docs/chat-import.md.
//
// Both entry points are single passes over string_views: the cleaner scans one
// main tier and writes words straight into the result string (no per-token
// allocation, no regex); the parser walks physical lines, joins continuation
// lines into one reused buffer only when a line has continuations, and hands
// main-tier content to the cleaner.
#include "common/chat.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

namespace screener {
namespace {

// ---------------------------------------------------------------------------
// Character classes
// ---------------------------------------------------------------------------

// How a byte below 0x80 is treated inside a word token.
enum AsciiClass : std::uint8_t {
  kKeep = 0,   // spoken text: letters, digits, '-', '\'', '#', ...
  kDrop = 1,   // markup inside or around a word: deleted, the word goes on
  kBreak = 2,  // word boundary: compound '+', '_', whitespace, ',', ';'
};

constexpr std::array<std::uint8_t, 128> MakeAsciiClasses() {
  std::array<std::uint8_t, 128> t{};
  for (int c = 0; c < 0x20; ++c) {
    t[c] = kDrop;  // \x01\x02 underline, \x15 bullet, ...
  }
  t[0x7F] = kDrop;
  for (char c : std::string_view(":^()~\"&<>[]{}.?!/\\*=%@$|")) {
    t[static_cast<unsigned char>(c)] = kDrop;
  }
  for (char c : std::string_view("+_ \t\n\r\v\f,;")) {
    t[static_cast<unsigned char>(c)] = kBreak;
  }
  return t;
}
constexpr std::array<std::uint8_t, 128> kAsciiClasses = MakeAsciiClasses();

// Non-ASCII code points deleted wherever they occur in a word: CA elements and
// delimiters, overlap points, stress, pitch arrows and intonation contours,
// satellite markers, quotation marks, BOM. Sorted for binary search. Built
// from the chatter symbol registry (grammar/src/generated_symbol_sets.js).
constexpr std::array<char32_t, 53> kStrippedCodepoints = {
    0x00A7,  // §
    0x00B0,  // °
    0x02C8,  // ˈ
    0x02CC,  // ˌ
    0x03AB,  // Ϋ
    0x1F29,  // Ἡ
    0x201C,  // “
    0x201D,  // ”
    0x201E,  // „
    0x2021,  // ‡
    0x2026,  // …
    0x2039,  // ‹
    0x203A,  // ›
    0x2047,  // ⁇
    0x204E,  // ⁎
    0x2051,  // ⁑
    0x2190,  // ←
    0x2191,  // ↑
    0x2192,  // →
    0x2193,  // ↓
    0x2196,  // ↖
    0x2197,  // ↗
    0x2198,  // ↘
    0x2199,  // ↙
    0x21AB,  // ↫
    0x21BB,  // ↻
    0x21D7,  // ⇗
    0x21D8,  // ⇘
    0x2206,  // ∆
    0x2207,  // ∇
    0x2219,  // ∙
    0x221E,  // ∞
    0x222C,  // ∬
    0x222E,  // ∮
    0x223E,  // ∾
    0x2248,  // ≈
    0x224B,  // ≋
    0x2260,  // ≠
    0x2261,  // ≡
    0x2308,  // ⌈
    0x2309,  // ⌉
    0x230A,  // ⌊
    0x230B,  // ⌋
    0x2581,  // ▁
    0x2594,  // ▔
    0x25C9,  // ◉
    0x263A,  // ☺
    0x264B,  // ♋
    0x2906,  // ⤆
    0x2907,  // ⤇
    0x3014,  // 〔
    0x3015,  // 〕
    0xFEFF,  // BOM / zero-width no-break space
};

static_assert(std::is_sorted(kStrippedCodepoints.begin(), kStrippedCodepoints.end()));

bool IsStrippedCodepoint(char32_t cp) {
  return std::binary_search(kStrippedCodepoints.begin(), kStrippedCodepoints.end(), cp);
}

// ⌈ ⌉ ⌊ ⌋, which may carry an index digit: ⌊2 ... ⌋2.
bool IsOverlapPoint(char32_t cp) { return cp >= 0x2308 && cp <= 0x230B; }

constexpr char32_t kInvalidCodepoint = 0xFFFFFFFF;

// Decodes the UTF-8 sequence starting at s[i] (s[i] >= 0x80). Returns its
// length; an invalid or truncated sequence yields length 1 and
// kInvalidCodepoint.
std::size_t DecodeUtf8(std::string_view s, std::size_t i, char32_t* cp) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t len = 0;
  char32_t v = 0;
  char32_t min = 0;
  if ((c & 0xE0) == 0xC0) {
    len = 2;
    v = c & 0x1F;
    min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    len = 3;
    v = c & 0x0F;
    min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    len = 4;
    v = c & 0x07;
    min = 0x10000;
  } else {
    *cp = kInvalidCodepoint;
    return 1;
  }
  if (i + len > s.size()) {
    *cp = kInvalidCodepoint;
    return 1;
  }
  for (std::size_t k = 1; k < len; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0) != 0x80) {
      *cp = kInvalidCodepoint;
      return 1;
    }
    v = (v << 6) | (b & 0x3F);
  }
  if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) {
    *cp = kInvalidCodepoint;
    return 1;
  }
  *cp = v;
  return len;
}

// Offset of the first byte that does not start a valid UTF-8 sequence, or npos.
std::size_t FindInvalidUtf8(std::string_view s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    if (i + 8 <= n) {  // fast path: eight ASCII bytes at once
      std::uint64_t word = 0;
      std::memcpy(&word, s.data() + i, 8);
      if ((word & 0x8080808080808080ULL) == 0) {
        i += 8;
        continue;
      }
    }
    if (static_cast<unsigned char>(s[i]) < 0x80) {
      ++i;
      continue;
    }
    char32_t cp = 0;
    const std::size_t len = DecodeUtf8(s, i, &cp);
    if (cp == kInvalidCodepoint) {
      return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) {
    s.remove_prefix(1);
  }
  while (!s.empty() && IsSpace(s.back())) {
    s.remove_suffix(1);
  }
  return s;
}
std::string_view TrimRight(std::string_view s) {
  while (!s.empty() && IsSpace(s.back())) {
    s.remove_suffix(1);
  }
  return s;
}

bool EqualsIgnoreAsciiCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    char y = b[i];
    if (x >= 'A' && x <= 'Z') {
      x = static_cast<char>(x - 'A' + 'a');
    }
    if (y >= 'A' && y <= 'Z') {
      y = static_cast<char>(y - 'A' + 'a');
    }
    if (x != y) {
      return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// Token predicates
// ---------------------------------------------------------------------------

// (.) (..) (...) and timed pauses (1.5) (1:05.3) (2.).
bool IsPause(std::string_view t) {
  if (t.size() < 3 || t.front() != '(' || t.back() != ')') {
    return false;
  }
  bool dot = false;
  for (char c : t.substr(1, t.size() - 2)) {
    if (c == '.') {
      dot = true;
    } else if (!IsDigit(c) && c != ':') {
      return false;
    }
  }
  return dot;
}

// A bare media time such as 512280_513039 (bullet markers already lost).
bool IsMediaTime(std::string_view t) {
  if (!t.empty() && t.back() == '-') {
    t.remove_suffix(1);
  }
  const std::size_t us = t.find('_');
  if (us == 0 || us == std::string_view::npos || us + 1 == t.size()) {
    return false;
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i != us && !IsDigit(t[i])) {
      return false;
    }
  }
  return true;
}

bool IsUntranscribed(std::string_view w) {
  return w == "xxx" || w == "yyy" || w == "www" || w == "xx" || w == "yy";
}

// Legacy fillers written as a bare &X (older Pitt files); a heuristic.
bool IsLegacyFiller(std::string_view w) {
  for (std::string_view f : {"uh", "um", "er", "ah", "eh", "hm", "hmm", "mm"}) {
    if (EqualsIgnoreAsciiCase(w, f)) {
      return true;
    }
  }
  return false;
}

// Cuts an @-suffix (form marker, language) or a $-POS tag: b@l -> b.
std::string_view StripSuffix(std::string_view t) {
  const std::size_t at = t.find_first_of("@$");
  return at == std::string_view::npos ? t : t.substr(0, at);
}

// A delimiter that ends a word token in the main-tier scanner.
bool EndsToken(char c) {
  return IsSpace(c) || c == '[' || c == '<' || c == '>' || c == '\x15' || c == ',' || c == ';';
}

// ---------------------------------------------------------------------------
// Cleaner
// ---------------------------------------------------------------------------

// Scans one main tier and appends its plain words to `out`.
//
// Scope tracking: `unit_` is the offset in `out_` where the most recent
// "unit" (a word token, or a <group> just closed) began, including the space
// written before it. A bracket code acts on that unit: dropping it is a
// resize, replacing it is a resize plus appending the target.
class Cleaner {
 public:
  Cleaner(const ChatCleanOptions& options, std::string& out) : opt_(options), out_(out) {}

  void Run(std::string_view s) {
    std::size_t i = 0;
    const std::size_t n = s.size();
    while (i < n) {
      const char c = s[i];
      if (IsSpace(c) || c == ',' || c == ';') {  // ',' ';' are separators
        ++i;
      } else if (c == '\x15') {  // media bullet \x15START_END\x15 (or %snd:/%pic:)
        const std::size_t j = s.find('\x15', i + 1);
        i = j == std::string_view::npos ? n : j + 1;
      } else if (c == '[') {
        const std::size_t j = s.find(']', i + 1);
        if (j == std::string_view::npos) {
          return;  // unterminated code: drop the rest
        }
        Code(s.substr(i + 1, j - i - 1));
        i = j + 1;
      } else if (c == '<') {
        OpenGroup();
        ++i;
      } else if (c == '>') {
        CloseGroup();
        ++i;
      } else {
        std::size_t j = i + 1;
        if (c == '+' && j < n && s[j] == '<') {
          ++j;  // the "+<" linker
        }
        while (j < n && !EndsToken(s[j])) {
          ++j;
        }
        Token(s.substr(i, j - i));
        i = j;
      }
    }
  }

  bool excluded() const { return excluded_; }

 private:
  static constexpr int kMaxDepth = 32;

  void OpenGroup() {
    if (depth_ < kMaxDepth) {
      groups_[depth_] = out_.size();
    }
    ++depth_;
    unit_ = out_.size();  // a code right after '<' scopes over nothing
  }

  void CloseGroup() {
    if (depth_ == 0) {
      return;  // stray '>'
    }
    --depth_;
    unit_ = depth_ < kMaxDepth ? groups_[depth_] : out_.size();
  }

  void DropUnit() {
    if (unit_ < out_.size()) {
      out_.resize(unit_);
    }
  }

  // The current unit's text, without the space before it.
  std::string_view UnitText() const {
    std::string_view u = std::string_view(out_).substr(std::min(unit_, out_.size()));
    if (!u.empty() && u.front() == ' ') {
      u.remove_prefix(1);
    }
    return u;
  }

  void Token(std::string_view tok) {
    if (IsPause(tok)) {
      return;  // pauses are transparent to scope
    }
    unit_ = out_.size();
    switch (tok.front()) {
      case '&':
        Ampersand(tok);
        return;
      case '0':  // 0word omitted word, bare 0 action without speech
        return;
      default:
        break;
    }
    if (IsMediaTime(tok)) {
      return;
    }
    EmitWord(StripSuffix(tok));
    if (IsUntranscribed(UnitText())) {
      DropUnit();
      if (opt_.keep_unknown_as_unk) {
        if (!out_.empty()) {
          out_.push_back(' ');
        }
        out_.append("<unk>");
      }
    }
  }

  void Ampersand(std::string_view tok) {
    if (tok.size() < 2) {
      return;
    }
    switch (tok[1]) {
      case '-':  // &-uh, &-you_know: filler, kept
        EmitWord(StripSuffix(tok.substr(2)));
        return;
      case '+':  // &+fr phonological fragment
      case '~':  // &~nonword
      case '=':  // &=event
      case '*':  // &*INV:mhm, another speaker's interposed word
      case '{':  // &{l=X long-event start
      case '}':  // &}l=X long-event end
        return;
      default:  // legacy bare &X: filler if whitelisted, otherwise a fragment
        EmitWord(StripSuffix(tok.substr(1)));
        if (!IsLegacyFiller(UnitText())) {
          DropUnit();
        }
        return;
    }
  }

  // Appends the spoken text of one word token. '+' and '_' split compounds into
  // separate words; markup characters are deleted in place.
  void EmitWord(std::string_view w) {
    bool in_word = false;
    std::size_t i = 0;
    const std::size_t n = w.size();
    while (i < n) {
      const auto c = static_cast<unsigned char>(w[i]);
      if (c < 0x80) {
        const std::uint8_t cls = kAsciiClasses[c];
        if (cls == kKeep) {
          StartWord(&in_word);
          out_.push_back(static_cast<char>(c));
        } else if (cls == kBreak) {
          in_word = false;
        }
        ++i;
        continue;
      }
      char32_t cp = 0;
      const std::size_t len = DecodeUtf8(w, i, &cp);
      if (cp == 0x00A0) {  // no-break space
        in_word = false;
        i += len;
      } else if (cp != kInvalidCodepoint && IsStrippedCodepoint(cp)) {
        i += len;
        if (IsOverlapPoint(cp)) {
          while (i < n && IsDigit(w[i])) {
            ++i;
          }
        }
      } else {
        StartWord(&in_word);
        out_.append(w.data() + i, len);
        i += len;
      }
    }
  }

  void StartWord(bool* in_word) {
    if (*in_word) {
      return;
    }
    if (!out_.empty()) {
      out_.push_back(' ');
    }
    *in_word = true;
  }

  void Code(std::string_view code) {
    code = Trim(code);
    if (code.empty()) {
      return;
    }
    const char c0 = code.front();
    if (c0 == '/' || code == "e") {  // [/] [//] [///] [/-] [/?], and [e] excluded material
      if (!opt_.verbatim) {
        DropUnit();
      }
    } else if (c0 == ':') {  // [: target] and [:: target]
      const std::size_t k = code.size() > 1 && code[1] == ':' ? 2 : 1;
      if (!opt_.verbatim) {
        Replace(code.substr(k));
      }
    } else if (c0 == 'x' && (code.size() == 1 || IsSpace(code[1]) || IsDigit(code[1]))) {
      if (opt_.verbatim) {
        Repeat(code.substr(1));  // [x N]
      }
    } else if (c0 == '+') {  // postcode
      if (Trim(code.substr(1)) == "exc") {
        excluded_ = true;
      }
    }
    // Everything else ([* ...] [= ...] [=! ...] [=? ...] [% ...] [^ ...] [!]
    // [!!] [?] [<] [>] [<N] [>N] [- lang] ...) is stripped; its scope stays.
  }

  void Replace(std::string_view target) {
    DropUnit();
    const std::size_t saved = unit_;
    std::size_t i = 0;
    while (i < target.size()) {
      while (i < target.size() && IsSpace(target[i])) {
        ++i;
      }
      std::size_t j = i;
      while (j < target.size() && !IsSpace(target[j])) {
        ++j;
      }
      if (j > i) {
        Token(target.substr(i, j - i));
      }
      i = j;
    }
    unit_ = saved;  // a later code ([* ...] [//]) scopes over the replacement
  }

  void Repeat(std::string_view count) {
    count = Trim(count);
    int times = 0;
    for (char c : count) {
      if (!IsDigit(c)) {
        return;
      }
      times = times * 10 + (c - '0');
      if (times > kMaxRepeat) {
        times = kMaxRepeat;
      }
    }
    const std::string_view unit = UnitText();
    if (times < 2 || unit.empty()) {
      return;
    }
    const std::string copy(unit);
    for (int k = 1; k < times; ++k) {
      out_.push_back(' ');
      out_.append(copy);
    }
  }

  static constexpr int kMaxRepeat = 100;

  const ChatCleanOptions& opt_;
  std::string& out_;
  std::size_t unit_ = 0;
  std::size_t groups_[kMaxDepth] = {};
  int depth_ = 0;
  bool excluded_ = false;
};

// ---------------------------------------------------------------------------
// Parser helpers
// ---------------------------------------------------------------------------

bool IsSpeakerCodeChar(char c) {
  return (c >= 'A' && c <= 'Z') || IsDigit(c) || c == '_' || c == '\'' || c == '-';
}

bool IsValidSpeakerCode(std::string_view code) {
  if (code.empty() || code.size() > 7) {
    return false;
  }
  return std::all_of(code.begin(), code.end(), IsSpeakerCodeChar);
}

// Physical lines; LF, CRLF and a lone CR all end a line.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) {
      return false;
    }
    const char* begin = text_.data() + pos_;
    const std::size_t rest = text_.size() - pos_;
    const void* lf = std::memchr(begin, '\n', rest);
    std::size_t len = lf ? static_cast<const char*>(lf) - begin : rest;
    const void* cr = std::memchr(begin, '\r', len);
    std::size_t skip = lf ? 1 : 0;
    if (cr) {
      const std::size_t cr_at = static_cast<const char*>(cr) - begin;
      skip = cr_at + 1 == len && lf ? 2 : 1;  // CRLF, or a lone CR
      len = cr_at;
    }
    *line = std::string_view(begin, len);
    pos_ += len + skip;
    ++line_no_;
    return true;
  }

  // The next physical line starts with a TAB (a continuation line).
  bool NextIsContinuation() const { return pos_ < text_.size() && text_[pos_] == '\t'; }
  std::size_t line_no() const { return line_no_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
};

// 1-based line of byte `offset`, counting line ends as LineReader does.
std::size_t LineOfOffset(std::string_view text, std::size_t offset) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    const bool lone_cr = text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n');
    if (text[i] == '\n' || lone_cr) {
      ++line;
    }
  }
  return line;
}

class ChatParser {
 public:
  ChatParser(std::string_view source, const ChatCleanOptions& options)
      : source_(source), options_(options) {}

  Result<ChatTranscript> Parse(std::string_view contents) {
    std::string_view text = contents;
    if (text.substr(0, 3) == "\xEF\xBB\xBF") {
      text.remove_prefix(3);
    }
    if (Trim(text).empty()) {
      return Error(1, "empty file");
    }
    const std::size_t bad = FindInvalidUtf8(text);
    if (bad != std::string_view::npos) {
      static constexpr char kHex[] = "0123456789abcdef";
      const auto b = static_cast<unsigned char>(text[bad]);
      std::string what = "invalid UTF-8 (byte 0x";
      what += kHex[b >> 4];
      what += kHex[b & 0xF];
      what += ')';
      return Error(LineOfOffset(text, bad), what);
    }

    LineReader reader(text);
    std::string_view physical;
    while (reader.Next(&physical)) {
      const std::size_t line_no = reader.line_no();
      if (physical.empty() || Trim(physical).empty()) {
        continue;  // blank
      }
      if (physical.front() == '\t') {
        return Error(line_no, "continuation line (starting with TAB) with no line to continue");
      }
      std::string_view line = TrimRight(physical);
      if (reader.NextIsContinuation()) {
        joined_.assign(line);
        std::string_view more;
        while (reader.NextIsContinuation() && reader.Next(&more)) {
          more = Trim(more);
          if (more.empty()) {
            continue;
          }
          joined_.push_back(' ');
          joined_.append(more);
        }
        line = joined_;
      }
      bool stop = false;
      SCREENER_RETURN_IF_ERROR(Line(line, line_no, &stop));
      if (stop) {
        break;
      }
    }
    if (!began_) {
      return Error(reader.line_no(), "no @Begin header in file");
    }
    return std::move(transcript_);
  }

 private:
  Status Error(std::size_t line, std::string_view problem) const {
    std::string msg;
    msg.reserve(source_.size() + problem.size() + 24);
    msg.append(source_);
    msg.push_back(':');
    msg.append(std::to_string(line));
    msg.append(": ");
    msg.append(problem);
    return Status::InvalidArgument(std::move(msg));
  }

  Status Line(std::string_view line, std::size_t line_no, bool* stop) {
    switch (line.front()) {
      case '@':
        return Header(line, line_no, stop);
      case '*':
        return MainTier(line, line_no);
      case '%':
        if (!began_) {
          return Error(line_no, "no @Begin before first tier");
        }
        return Status::Ok();  // dependent tiers are skipped
      default:
        return Error(line_no, "unexpected line (not a header, tier, continuation or blank line)");
    }
  }

  Status Header(std::string_view line, std::size_t line_no, bool* stop) {
    std::string_view body = line.substr(1);
    const std::size_t colon = body.find(':');
    const std::string_view name = Trim(body.substr(0, colon));
    const std::string_view value =
        colon == std::string_view::npos ? std::string_view() : Trim(body.substr(colon + 1));
    if (name.empty()) {
      return Error(line_no, "malformed header (no name after '@')");
    }
    if (name == "Begin") {
      began_ = true;
    } else if (name == "End") {
      transcript_.has_end = true;
      *stop = true;  // anything after @End is ignored
    } else if (name == "Participants") {
      return Participants(value, line_no);
    } else if (name == "ID") {
      return Id(value, line_no);
    }
    // @UTF8, @PID, @Font, @Window, @Languages, @Comment, @G, @Bg, @Eg,
    // @Tape Location, @New Episode, @Time Start and unknown headers: ignored.
    return Status::Ok();
  }

  Status Participants(std::string_view value, std::size_t line_no) {
    std::size_t start = 0;
    while (start <= value.size()) {
      std::size_t comma = value.find(',', start);
      if (comma == std::string_view::npos) {
        comma = value.size();
      }
      const std::string_view entry = Trim(value.substr(start, comma - start));
      start = comma + 1;
      if (entry.empty()) {
        continue;
      }
      // Words of "CODE [Name] Role".
      std::string_view words[3];
      std::size_t count = 0;
      std::size_t name_begin = 0;
      std::size_t name_end = 0;
      std::size_t i = 0;
      while (i < entry.size()) {
        while (i < entry.size() && IsSpace(entry[i])) {
          ++i;
        }
        std::size_t j = i;
        while (j < entry.size() && !IsSpace(entry[j])) {
          ++j;
        }
        if (j == i) {
          break;
        }
        const std::string_view word = entry.substr(i, j - i);
        if (count == 0) {
          words[0] = word;
          name_begin = j;
        } else {
          words[2] = word;  // the last word is the role
          name_end = i;
        }
        ++count;
        i = j;
      }
      if (count < 2) {
        std::string what = "malformed @Participants entry \"";
        what.append(entry);
        what.append("\" (expected CODE [Name] Role)");
        return Error(line_no, what);
      }
      if (!IsValidSpeakerCode(words[0])) {
        std::string what = "malformed @Participants entry: bad speaker code \"";
        what.append(words[0]);
        what.append("\" (1-7 characters A-Z 0-9 _ ' -)");
        return Error(line_no, what);
      }
      ChatParticipant p;
      p.code = std::string(words[0]);
      if (count > 2) {
        p.name = std::string(Trim(entry.substr(name_begin, name_end - name_begin)));
      }
      p.role = std::string(words[2]);
      transcript_.participants.push_back(std::move(p));
    }
    return Status::Ok();
  }

  Status Id(std::string_view value, std::size_t line_no) {
    std::string_view fields[10];
    std::size_t count = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t bar = value.find('|', start);
      const std::string_view field =
          value.substr(start, bar == std::string_view::npos ? std::string_view::npos : bar - start);
      if (bar == std::string_view::npos) {
        // The piece after the last '|': empty when the trailing pipe is there.
        if (!Trim(field).empty()) {
          if (count < 10) {
            fields[count] = Trim(field);
          }
          ++count;
        }
        break;
      }
      if (count < 10) {
        fields[count] = Trim(field);
      }
      ++count;
      start = bar + 1;
    }
    if (count < 10) {
      std::string what = "malformed @ID: expected 10 '|'-separated fields ";
      what.append("(lang|corpus|code|age|sex|group|SES|role|education|custom|), found ");
      what.append(std::to_string(count));
      return Error(line_no, what);
    }
    if (fields[2].empty()) {
      return Error(line_no, "malformed @ID: empty speaker code (field 3)");
    }
    ChatParticipantId id;
    id.language = std::string(fields[0]);
    id.corpus = std::string(fields[1]);
    id.code = std::string(fields[2]);
    id.age = std::string(fields[3]);
    id.sex = std::string(fields[4]);
    id.group = std::string(fields[5]);
    id.ses = std::string(fields[6]);
    id.role = std::string(fields[7]);
    id.education = std::string(fields[8]);
    id.custom = std::string(fields[9]);
    transcript_.ids.push_back(std::move(id));
    return Status::Ok();
  }

  Status MainTier(std::string_view line, std::size_t line_no) {
    if (!began_) {
      return Error(line_no, "no @Begin before first tier");
    }
    std::size_t i = 1;
    while (i < line.size() && IsSpeakerCodeChar(line[i])) {
      ++i;
    }
    const std::string_view code = line.substr(1, i - 1);
    if (i >= line.size() || line[i] != ':') {
      if (i >= line.size() || IsSpace(line[i])) {
        return Error(line_no, "malformed main tier: expected \"*CODE:\" (no ':' after the code)");
      }
      return Error(line_no, "malformed main tier: bad speaker code (1-7 characters A-Z 0-9 _ ' -)");
    }
    if (!IsValidSpeakerCode(code)) {
      return Error(line_no, "malformed main tier: bad speaker code (1-7 characters A-Z 0-9 _ ' -)");
    }
    const auto& parts = transcript_.participants;
    if (std::none_of(parts.begin(), parts.end(),
                     [&](const ChatParticipant& p) { return p.code == code; })) {
      std::string what = "speaker \"";
      what.append(code);
      what.append("\" is not declared in @Participants");
      return Error(line_no, what);
    }
    ChatCleanResult cleaned = CleanChatUtterance(line.substr(i + 1), options_);
    if (cleaned.text.empty()) {
      return Status::Ok();
    }
    ChatUtterance u;
    u.speaker = std::string(code);
    u.text = std::move(cleaned.text);
    u.line = line_no;
    u.excluded = cleaned.excluded;
    transcript_.utterances.push_back(std::move(u));
    return Status::Ok();
  }

  std::string_view source_;
  const ChatCleanOptions& options_;
  ChatTranscript transcript_;
  std::string joined_;  // reused buffer for a line joined with its continuations
  bool began_ = false;
};

}  // namespace

ChatCleanResult CleanChatUtterance(std::string_view content, const ChatCleanOptions& options) {
  ChatCleanResult result;
  result.text.reserve(content.size());
  Cleaner cleaner(options, result.text);
  cleaner.Run(content);
  result.excluded = cleaner.excluded();
  return result;
}

Result<ChatTranscript> ParseChat(std::string_view contents, std::string_view source,
                                 const ChatCleanOptions& options) {
  return ChatParser(source, options).Parse(contents);
}

}  // namespace screener
