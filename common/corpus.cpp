#include "common/corpus.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/json_text.h"

namespace screener {

std::string_view SpeakerName(Speaker s) {
  return s == Speaker::kInterviewer ? "interviewer" : "participant";
}

std::string_view LabelName(Label l) { return l == Label::kMCI ? "MCI" : "NL"; }

std::optional<Label> ParseLabel(std::string_view s) {
  if (s == "MCI") return Label::kMCI;
  if (s == "NL") return Label::kNL;
  return std::nullopt;
}

namespace {

// Field-by-field reader over nlohmann's SAX interface: no DOM is built, so a
// line costs one pass of the lexer. Collects the first problem it sees.
class TranscriptLineSax : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit TranscriptLineSax(TranscriptLine* out) : out_(out) {}

  bool null() override { return Value("null"); }
  bool boolean(bool) override { return Value("a boolean"); }
  bool number_integer(number_integer_t v) override { return Integer(v); }
  bool number_unsigned(number_unsigned_t v) override {
    return Integer(static_cast<number_integer_t>(v));
  }
  bool number_float(number_float_t, const string_t&) override { return Value("a fraction"); }
  bool binary(binary_t&) override { return Value("binary"); }
  bool string(string_t& val) override {
    if (depth_ != 1) return Fail("nested values are not allowed");
    switch (key_) {
      case Key::kParticipant:
        return Set(&seen_participant_, &out_->participant, val);
      case Key::kConversation:
        return Set(&seen_conversation_, &out_->conversation, val);
      case Key::kText:
        return Set(&seen_text_, &out_->text, val);
      case Key::kQuestionId:
        return Set(&seen_question_id_, &out_->question_id, val);
      case Key::kChosenBy:
        if (val != "agent" && val != "clinician")
          return Fail("unknown chosen_by \"" + val + "\" (expected agent or clinician)");
        return Set(&seen_chosen_by_, &out_->chosen_by, val);
      case Key::kSpeaker:
        if (seen_speaker_) return Fail("duplicate field \"speaker\"");
        seen_speaker_ = true;
        if (val == "interviewer") {
          out_->speaker = Speaker::kInterviewer;
        } else if (val == "participant") {
          out_->speaker = Speaker::kParticipant;
        } else {
          return Fail("unknown speaker \"" + val + "\" (expected interviewer or participant)");
        }
        return true;
      case Key::kTurn:
        return Fail("field \"turn\" must be an integer, got a string");
    }
    return true;
  }
  bool start_object(std::size_t) override {
    if (++depth_ != 1) return Fail("nested objects are not allowed");
    return true;
  }
  bool end_object() override {
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    return Fail(depth_ == 0 ? "line must be a JSON object" : "arrays are not allowed");
  }
  bool end_array() override { return true; }
  bool key(string_t& val) override {
    if (val == "participant")
      key_ = Key::kParticipant;
    else if (val == "conversation")
      key_ = Key::kConversation;
    else if (val == "turn")
      key_ = Key::kTurn;
    else if (val == "speaker")
      key_ = Key::kSpeaker;
    else if (val == "text")
      key_ = Key::kText;
    else if (val == "question_id")
      key_ = Key::kQuestionId;
    else if (val == "chosen_by")
      key_ = Key::kChosenBy;
    else
      return Fail("unknown field \"" + val + "\"");
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    if (error_.empty()) {
      std::string what = ex.what();
      // nlohmann messages look like "[json.exception.parse_error.101] parse error at ...".
      auto p = what.find("] ");
      error_ = "malformed JSON at byte " + std::to_string(position) + ": " +
               (p == std::string::npos ? what : what.substr(p + 2));
    }
    return false;
  }

  Status Finish() const {
    if (!error_.empty()) return Status::InvalidArgument(error_);
    if (!seen_participant_) return Status::InvalidArgument("missing field \"participant\"");
    if (!seen_conversation_) return Status::InvalidArgument("missing field \"conversation\"");
    if (!seen_turn_) return Status::InvalidArgument("missing field \"turn\"");
    if (!seen_speaker_) return Status::InvalidArgument("missing field \"speaker\"");
    if (!seen_text_) return Status::InvalidArgument("missing field \"text\"");
    if (out_->participant.empty()) return Status::InvalidArgument("empty \"participant\"");
    if (out_->conversation.empty()) return Status::InvalidArgument("empty \"conversation\"");
    if (seen_question_id_ && out_->speaker != Speaker::kInterviewer)
      return Status::InvalidArgument("\"question_id\" is only allowed on interviewer lines");
    if (seen_chosen_by_ && out_->speaker != Speaker::kInterviewer)
      return Status::InvalidArgument("\"chosen_by\" is only allowed on interviewer lines");
    return Status::Ok();
  }

 private:
  enum class Key { kParticipant, kConversation, kTurn, kSpeaker, kText, kQuestionId, kChosenBy };

  bool Fail(std::string msg) {
    if (error_.empty()) error_ = std::move(msg);
    return false;
  }
  bool Value(const char* what) {
    if (depth_ != 1) return Fail("line must be a JSON object");
    return Fail("field has the wrong type (" + std::string(what) + ")");
  }
  bool Integer(number_integer_t v) {
    if (depth_ != 1) return Fail("line must be a JSON object");
    if (key_ != Key::kTurn) return Fail("only \"turn\" may be a number");
    if (seen_turn_) return Fail("duplicate field \"turn\"");
    seen_turn_ = true;
    if (v < 0) return Fail("\"turn\" must be >= 0");
    out_->turn = v;
    return true;
  }
  bool Set(bool* seen, std::string* dst, std::string& val) {
    if (*seen) return Fail("duplicate field");
    *seen = true;
    *dst = std::move(val);
    return true;
  }

  TranscriptLine* out_;
  int depth_ = 0;
  Key key_ = Key::kParticipant;
  bool seen_participant_ = false, seen_conversation_ = false, seen_turn_ = false;
  bool seen_speaker_ = false, seen_text_ = false, seen_question_id_ = false;
  bool seen_chosen_by_ = false;
  std::string error_;
};

// Read position of the fast line reader over one line.
struct FastCursor {
  std::string_view s;
  std::size_t i = 0;

  bool At(char c) const { return i < s.size() && s[i] == c; }
  void SkipSpace() {
    const std::size_t n = s.size();
    while (i < n && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
  }
  // A string with no escapes or control bytes, as a view into the line.
  bool ReadPlainString(std::string_view* v) {
    const std::size_t n = s.size();
    if (i >= n || s[i] != '"') return false;
    const std::size_t start = ++i;
    while (i < n) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c == '"') break;
      if (c == '\\' || c < 0x20) return false;
      ++i;
    }
    if (i >= n) return false;
    *v = s.substr(start, i - start);
    ++i;
    return true;
  }
  // A plain non-negative integer: no leading zero, fraction or exponent, at
  // most 17 digits.
  bool ReadPlainTurn(std::int64_t* turn) {
    const std::size_t n = s.size();
    if (i >= n || s[i] < '0' || s[i] > '9') return false;
    if (s[i] == '0' && i + 1 < n && s[i + 1] >= '0' && s[i + 1] <= '9') return false;
    std::int64_t v = 0;
    std::size_t digits = 0;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
      v = v * 10 + (s[i] - '0');
      ++i;
      if (++digits > 17) return false;
    }
    if (i < n && (s[i] == '.' || s[i] == 'e' || s[i] == 'E')) return false;
    *turn = v;
    return true;
  }
};

// Reads the value of field `key` into `out` (the speaker into `speaker`) and
// returns the field's bit; 0 for an unknown field or a value the fast path
// does not take.
inline unsigned ReadFastField(FastCursor& c, std::string_view key, TranscriptLine* out,
                              std::string_view* speaker) {
  if (key == "turn") return c.ReadPlainTurn(&out->turn) ? 1u << 2 : 0;
  std::string_view v;
  if (!c.ReadPlainString(&v)) return 0;
  if (key == "participant") {
    out->participant.assign(v);
    return 1u << 0;
  }
  if (key == "conversation") {
    out->conversation.assign(v);
    return 1u << 1;
  }
  if (key == "speaker") {
    *speaker = v;
    return 1u << 3;
  }
  if (key == "text") {
    out->text.assign(v);
    return 1u << 4;
  }
  if (key == "question_id") {
    out->question_id.assign(v);
    return 1u << 5;
  }
  return 0;
}

// The checks after the closing brace: every required field seen, a known
// speaker, non-empty ids, valid UTF-8, question_id only on interviewer lines.
inline bool FinishFastLine(std::string_view s, unsigned seen, std::string_view speaker,
                           TranscriptLine* out) {
  if ((seen & 0x1f) != 0x1f) return false;
  if (speaker == "interviewer") {
    out->speaker = Speaker::kInterviewer;
  } else if (speaker == "participant") {
    out->speaker = Speaker::kParticipant;
  } else {
    return false;
  }
  if (out->participant.empty() || out->conversation.empty()) return false;
  if (!IsValidUtf8(s)) return false;
  if ((seen & (1u << 5)) && out->speaker != Speaker::kInterviewer) return false;
  return true;
}

// Fast path for the common shape of a line: one flat object whose string
// values have no escapes or control bytes and whose "turn" is a plain
// non-negative integer. Returns false on anything else (including every
// error), and the caller then runs the exact nlohmann-based reader, which
// stays the authority on what is valid and on error messages. About 10x
// faster than the SAX reader on typical lines (docs/benchmarks.md).
bool FastParseTranscriptLine(std::string_view s, TranscriptLine* out) {
  FastCursor c{s};
  c.SkipSpace();
  if (!c.At('{')) return false;
  ++c.i;
  unsigned seen = 0;  // bit per field
  std::string_view speaker;
  for (bool first = true;; first = false) {
    c.SkipSpace();
    if (first && c.At('}')) return false;  // empty object: let the exact path explain
    std::string_view key;
    if (!c.ReadPlainString(&key)) return false;
    c.SkipSpace();
    if (!c.At(':')) return false;
    ++c.i;
    c.SkipSpace();
    const unsigned bit = ReadFastField(c, key, out, &speaker);
    if (bit == 0 || (seen & bit)) return false;
    seen |= bit;
    c.SkipSpace();
    if (c.At(',')) {
      ++c.i;
      continue;
    }
    if (c.At('}')) {
      ++c.i;
      break;
    }
    return false;
  }
  c.SkipSpace();
  if (c.i != s.size()) return false;
  return FinishFastLine(s, seen, speaker, out);
}

// Checks that the labels file `text` read from `path` is non-empty UTF-8.
Status CheckLabelsText(const std::string& path, std::string_view text) {
  if (text.empty()) return Status::InvalidArgument(path + ": empty labels file");
  std::size_t bad = 0;
  if (!IsValidUtf8(text, &bad))
    return Status::InvalidArgument(path + ": invalid UTF-8 at byte " + std::to_string(bad));
  return Status::Ok();
}

// Checks the first line of labels.csv (a UTF-8 byte-order mark allowed);
// `where` is "path:1: ".
Status CheckLabelsHeader(std::string_view line, const std::string& where) {
  if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
  if (line != "participant,label")
    return Status::InvalidArgument(where + "header must be \"participant,label\"");
  return Status::Ok();
}

// Adds data row `line` ("participant,label") to *labels; returns the problem
// with the row ("" when added).
std::string AddLabelRow(std::string_view line, std::map<std::string, Label>* labels) {
  std::size_t comma = line.find(',');
  if (comma == std::string_view::npos || line.find(',', comma + 1) != std::string_view::npos)
    return "expected two columns \"participant,label\"";
  std::string participant(line.substr(0, comma));
  std::string_view label = line.substr(comma + 1);
  if (participant.empty()) return "empty participant id";
  if (label.empty()) return "missing label for participant " + participant;
  auto parsed = ParseLabel(label);
  if (!parsed) return "unknown label \"" + std::string(label) + "\" (expected MCI or NL)";
  if (!labels->emplace(participant, *parsed).second) return "duplicate participant " + participant;
  return "";
}

}  // namespace

Result<TranscriptLine> ParseTranscriptLine(std::string_view line) {
  {
    TranscriptLine fast;
    if (FastParseTranscriptLine(line, &fast)) return fast;
  }
  TranscriptLine out;
  TranscriptLineSax sax(&out);
  bool ok = false;
  try {
    ok = nlohmann::json::sax_parse(line.begin(), line.end(), &sax);
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("malformed JSON: ") + e.what());
  }
  Status st = sax.Finish();
  if (!st.ok()) return st;
  if (!ok) return Status::InvalidArgument("malformed JSON");
  return out;
}

std::string FormatTranscriptLine(const TranscriptLine& line) {
  std::string out;
  out.reserve(96 + line.text.size() + line.participant.size() + line.conversation.size());
  out += "{\"participant\":";
  AppendJsonString(&out, line.participant);
  out += ",\"conversation\":";
  AppendJsonString(&out, line.conversation);
  out += ",\"turn\":";
  out += std::to_string(line.turn);
  out += ",\"speaker\":\"";
  out += SpeakerName(line.speaker);
  out += "\",\"text\":";
  AppendJsonString(&out, line.text);
  if (!line.question_id.empty()) {
    out += ",\"question_id\":";
    AppendJsonString(&out, line.question_id);
  }
  if (!line.chosen_by.empty()) {
    out += ",\"chosen_by\":";
    AppendJsonString(&out, line.chosen_by);
  }
  out += '}';
  return out;
}

Result<std::map<std::string, Label>> ParseLabels(
    std::string_view text, const std::string& source,
    std::vector<std::pair<std::size_t, std::string>>* skipped_rows) {
  std::map<std::string, Label> labels;
  SCREENER_RETURN_IF_ERROR(CheckLabelsText(source, text));
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (line_no == 1) {
      SCREENER_RETURN_IF_ERROR(CheckLabelsHeader(line, where));
      continue;
    }
    if (line.empty()) continue;
    // A bad row fails the read, or is recorded and skipped.
    const std::string problem = AddLabelRow(line, &labels);
    if (problem.empty()) continue;
    if (!skipped_rows) return Status::InvalidArgument(where + problem);
    skipped_rows->emplace_back(line_no, problem);
  }
  if (labels.empty() && (!skipped_rows || skipped_rows->empty()))
    return Status::InvalidArgument(source + ": no labels after the header");
  return labels;
}

Result<std::map<std::string, Label>> ReadLabels(
    const std::string& path, std::vector<std::pair<std::size_t, std::string>>* skipped_rows) {
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  return ParseLabels(text, path, skipped_rows);
}

std::string FormatLabels(const std::map<std::string, Label>& labels) {
  std::string out = "participant,label\n";
  for (const auto& [participant, label] : labels) {
    out += participant;
    out += ',';
    out += LabelName(label);
    out += '\n';
  }
  return out;
}

bool IsValidUtf8(std::string_view s, std::size_t* bad_offset) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    // ASCII runs, eight bytes at a time.
    while (i + 8 <= n) {
      std::uint64_t word;
      std::memcpy(&word, p + i, 8);
      if (word & 0x8080808080808080ULL) break;
      i += 8;
    }
    if (i >= n) break;
    unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len;
    std::uint32_t cp;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07;
    } else {
      if (bad_offset) *bad_offset = i;
      return false;
    }
    if (i + len > n) {
      if (bad_offset) *bad_offset = i;
      return false;
    }
    for (std::size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) {
        if (bad_offset) *bad_offset = i;
        return false;
      }
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    // Overlong forms, surrogates and values above U+10FFFF are invalid.
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) {
      if (bad_offset) *bad_offset = i;
      return false;
    }
    i += len;
  }
  return true;
}

namespace {

// Writes `contents` to a new synced temporary beside `path`; returns its name.
Result<std::string> StageFile(const std::string& path, std::string_view contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  int fd = mkstemp(tmpl.data());
  if (fd < 0)
    return Status::IOError(path + ": cannot create temporary file: " + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    int err = errno;
    ::close(fd);
    ::unlink(tmpl.c_str());
    return Status::IOError(path + ": " + what + ": " + std::strerror(err));
  };
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write failed");
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) return fail("chmod failed");
  if (::fsync(fd) != 0) return fail("fsync failed");
  if (::close(fd) != 0) {
    int err = errno;
    ::unlink(tmpl.c_str());
    return Status::IOError(path + ": close failed: " + std::strerror(err));
  }
  return tmpl;
}

void SyncDirectoryOf(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

Status WriteFilesAtomically(const std::vector<std::pair<std::string, std::string_view>>& files) {
  std::vector<std::string> staged;
  for (const auto& [path, contents] : files) {
    auto tmp = StageFile(path, contents);
    if (!tmp.ok()) {
      for (const auto& t : staged) ::unlink(t.c_str());
      return tmp.status();
    }
    staged.push_back(*tmp);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(staged[i].c_str(), files[i].first.c_str()) != 0) {
      int err = errno;
      for (std::size_t k = i; k < staged.size(); ++k) ::unlink(staged[k].c_str());
      return Status::IOError(files[i].first + ": rename failed: " + std::strerror(err));
    }
  }
  for (const auto& [path, _] : files) SyncDirectoryOf(path);
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, std::string_view contents) {
  return WriteFilesAtomically({{path, contents}});
}

Result<std::string> ReadFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::NotFound(path + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    return Status::InvalidArgument(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open: " + std::strerror(errno));
  std::string out;
  in.seekg(0, std::ios::end);
  auto size = in.tellg();
  if (size > 0) {
    out.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(out.data(), size);
  }
  if (!in && !in.eof()) return Status::IOError(path + ": read failed");
  return out;
}

}  // namespace screener

#include <unordered_map>

#include "common/catalogue.h"
#include "common/hash.h"

namespace screener {

namespace {

// Where each participant and conversation of the corpus being loaded sits,
// and the previous line's conversation and turn.
struct CorpusIndex {
  std::unordered_map<std::string, std::size_t> participants;
  std::unordered_map<std::string, std::pair<std::size_t, std::size_t>> conversations;
  std::int64_t last_turn = -1;
  std::string last_conversation;
};

// Finds or adds the line's participant and conversation, checking that a
// conversation has one participant, contiguous lines and increasing turns.
Status PlaceCorpusLine(const TranscriptLine& l, const std::string& where, CorpusIndex* index,
                       Corpus* corpus, CorpusConversation** conv) {
  auto [pit, pnew] = index->participants.emplace(l.participant, corpus->participants.size());
  if (pnew) corpus->participants.push_back({l.participant, std::nullopt, {}});
  auto [cit, cnew] = index->conversations.emplace(
      l.conversation,
      std::make_pair(pit->second, corpus->participants[pit->second].conversations.size()));
  if (cnew) {
    corpus->participants[pit->second].conversations.push_back({l.conversation, {}});
  } else if (cit->second.first != pit->second) {
    return Status::InvalidArgument(where + "conversation \"" + l.conversation +
                                   "\" appears under two participants");
  } else if (l.conversation != index->last_conversation) {
    return Status::InvalidArgument(where + "lines of conversation \"" + l.conversation +
                                   "\" are not contiguous (re-run screener-lab import)");
  }
  if (l.conversation == index->last_conversation && l.turn <= index->last_turn)
    return Status::InvalidArgument(where + "turn " + std::to_string(l.turn) +
                                   " is not after the previous turn");
  index->last_conversation = l.conversation;
  index->last_turn = l.turn;
  *conv = &corpus->participants[cit->second.first].conversations[cit->second.second];
  return Status::Ok();
}

// An interviewer line opens a turn; a participant line answers the open
// turn. A participant line with no open question (unprompted) carries no turn.
Status AddCorpusLine(TranscriptLine& l, const std::string& where,
                     const QuestionCatalogue& catalogue, CorpusConversation* conv) {
  if (l.speaker == Speaker::kInterviewer) {
    if (l.question_id.empty())
      return Status::InvalidArgument(where +
                                     "interviewer line without question_id (import the "
                                     "transcripts with screener-lab import first)");
    auto q = catalogue.IndexOf(l.question_id);
    if (!q)
      return Status::InvalidArgument(where + "question_id \"" + l.question_id +
                                     "\" is not in the catalogue");
    conv->turns.push_back({*q, std::move(l.text), {}, false});
  } else if (!conv->turns.empty() && !conv->turns.back().answered) {
    conv->turns.back().response = std::move(l.text);
    conv->turns.back().answered = true;
  }
  return Status::Ok();
}

// Attaches the labels of `dir`/labels.csv, when that file exists.
Status AttachCorpusLabels(const std::string& dir, Corpus* corpus) {
  const std::string labels_path = dir + "/labels.csv";
  std::error_code ec;
  if (!std::filesystem::exists(labels_path, ec)) return Status::Ok();
  SCREENER_ASSIGN_OR_RETURN(auto labels, ReadLabels(labels_path));
  corpus->has_labels = true;
  for (auto& p : corpus->participants) {
    auto it = labels.find(p.id);
    if (it != labels.end()) p.label = it->second;
  }
  return Status::Ok();
}

}  // namespace

namespace {

// The import report's "source" (absent report or field: "unrecorded").
Status ReadCorpusSource(const std::string& dir, Corpus* corpus) {
  const std::string path = dir + "/import-report.json";
  if (!std::filesystem::exists(path)) return Status::Ok();
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return Status::InvalidArgument(path + ": not a JSON object");
  const auto it = j.find("source");
  if (it == j.end()) return Status::Ok();
  const std::string s = it->is_string() ? it->get<std::string>() : "";
  if (s != "synthetic" && s != "real" && s != "unrecorded")
    return Status::InvalidArgument(path + ": \"source\" must be synthetic, real or unrecorded");
  corpus->source = s;
  return Status::Ok();
}

}  // namespace

Result<Corpus> LoadCorpus(const std::string& dir, const QuestionCatalogue& catalogue) {
  const std::string path = dir + "/transcripts.jsonl";
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  Corpus corpus;
  corpus.transcripts_sha256 = Sha256Hex(text);
  CorpusIndex index;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view raw(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    auto parsed = ParseTranscriptLine(raw);
    if (!parsed.ok()) return parsed.status().WithContext(path + ":" + std::to_string(line_no));
    CorpusConversation* conv = nullptr;
    SCREENER_RETURN_IF_ERROR(PlaceCorpusLine(*parsed, where, &index, &corpus, &conv));
    SCREENER_RETURN_IF_ERROR(AddCorpusLine(*parsed, where, catalogue, conv));
  }
  if (corpus.participants.empty()) return Status::InvalidArgument(path + ": no transcript lines");
  SCREENER_RETURN_IF_ERROR(AttachCorpusLabels(dir, &corpus));
  SCREENER_RETURN_IF_ERROR(ReadCorpusSource(dir, &corpus));
  return corpus;
}

}  // namespace screener
