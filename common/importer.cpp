#include "common/importer.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <unordered_map>

#include "common/corpus.h"

namespace screener {
namespace fs = std::filesystem;

namespace {

constexpr const char* kTranscriptsFile = "transcripts.jsonl";
constexpr const char* kLabelsFile = "labels.csv";
constexpr const char* kReportFile = "import-report.json";

// An utterance as read, before ordering and merging.
struct RawLine {
  TranscriptLine line;
  std::uint32_t file = 0;  // index into the file list
  std::size_t line_no = 0;
};

struct Conversation {
  std::string participant;
  std::vector<RawLine> lines;
};

class Collector {
 public:
  Collector(const ImportOptions& options, const QuestionCatalogue& catalogue, ImportReport* report)
      : options_(options), catalogue_(catalogue), report_(report) {}

  // Records a problem: with skip_bad it is listed and the caller skips the
  // item; otherwise it becomes the import's error.
  Status Problem(const std::string& file, std::size_t line, const std::string& problem) {
    if (!options_.skip_bad) {
      std::string where = file;
      if (line > 0) where += ":" + std::to_string(line);
      return Status::InvalidArgument(where + ": " + problem);
    }
    report_->skipped.push_back({file, line, problem});
    return Status::Ok();
  }

  Status Add(RawLine raw, const std::string& file) {
    TranscriptLine& l = raw.line;
    if (!l.question_id.empty() && !catalogue_.IndexOf(l.question_id))
      return Problem(file, raw.line_no, "unknown question_id \"" + l.question_id + "\"");
    // Lines of a conversation are usually contiguous: skip the lookup then.
    if (last_ == SIZE_MAX || order_[last_] != l.conversation) {
      auto [it, inserted] = conversation_index_.emplace(l.conversation, conversations_.size());
      if (inserted) {
        conversations_.push_back({l.participant, {}});
        order_.push_back(l.conversation);
      }
      last_ = it->second;
    }
    Conversation& conv = conversations_[last_];
    if (conv.participant != l.participant)
      return Problem(file, raw.line_no,
                     "conversation \"" + l.conversation + "\" belongs to participant \"" +
                         conv.participant + "\", not \"" + l.participant + "\"");
    // Duplicate turns are found after sorting (FindDuplicateTurns).
    conv.lines.push_back(std::move(raw));
    return Status::Ok();
  }

  std::vector<std::string> files_;
  std::vector<Conversation> conversations_;
  std::vector<std::string> order_;

 private:
  const ImportOptions& options_;
  const QuestionCatalogue& catalogue_;
  ImportReport* report_;
  std::unordered_map<std::string, std::size_t> conversation_index_;
  std::size_t last_ = SIZE_MAX;  // index of the conversation of the previous line
};

Status ExpandInputs(const std::vector<std::string>& inputs, std::vector<std::string>* files) {
  if (inputs.empty()) return Status::InvalidArgument("no input files given");
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (!fs::exists(in, ec)) return Status::NotFound(in + ": no such file or directory");
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(in, ec);
           it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) return Status::IOError(in + ": " + ec.message());
        if (!it->is_regular_file()) continue;
        const std::string ext = it->path().extension().string();
        if (ext == ".jsonl" || ext == ".cha") found.push_back(it->path().string());
      }
      if (found.empty())
        return Status::InvalidArgument(in + ": directory holds no .jsonl or .cha files");
      std::sort(found.begin(), found.end());
      files->insert(files->end(), found.begin(), found.end());
    } else {
      const std::string ext = fs::path(in).extension().string();
      if (ext != ".jsonl" && ext != ".cha")
        return Status::InvalidArgument(in + ": unsupported file type \"" + ext +
                                       "\" (expected .jsonl or .cha)");
      files->push_back(in);
    }
  }
  return Status::Ok();
}

Status ReadJsonl(const std::string& path, std::uint32_t file_index, const std::string& text,
                 Collector* c, ImportReport* report) {
  std::size_t pos = 0, line_no = 0, nonblank = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    ++nonblank;
    ++report->lines_read;
    std::size_t bad = 0;
    if (!IsValidUtf8(line, &bad)) {
      SCREENER_RETURN_IF_ERROR(
          c->Problem(path, line_no, "invalid UTF-8 at column " + std::to_string(bad + 1)));
      continue;
    }
    auto parsed = ParseTranscriptLine(line);
    if (!parsed.ok()) {
      SCREENER_RETURN_IF_ERROR(c->Problem(path, line_no, parsed.status().message()));
      continue;
    }
    SCREENER_RETURN_IF_ERROR(c->Add({std::move(parsed).value(), file_index, line_no}, path));
  }
  if (nonblank == 0) return c->Problem(path, 0, "empty file (no transcript lines)");
  return Status::Ok();
}

Status ReadChat(const std::string& path, std::uint32_t file_index, const std::string& text,
                const std::string& conversation, const ImportOptions& options,
                const std::regex* pattern, Collector* c, ImportReport* report) {
  auto parsed = ParseChat(text, path, options.chat);
  if (!parsed.ok()) {
    // A CHAT file that cannot be parsed is skipped whole.
    if (!options.skip_bad) return parsed.status();
    report->skipped.push_back({path, 0, parsed.status().message()});
    return Status::Ok();
  }
  const std::string stem = fs::path(path).stem().string();
  std::string participant = stem;
  if (pattern) {
    std::smatch m;
    if (!std::regex_search(stem, m, *pattern) || m.size() < 2 || m[1].str().empty())
      return c->Problem(path, 0, "file name \"" + stem + "\" does not match --participant-pattern");
    participant = m[1].str();
  }
  std::int64_t turn = 0;
  for (const ChatUtterance& u : parsed->utterances) {
    ++report->lines_read;
    auto role = options.speakers.find(u.speaker);
    if (role == options.speakers.end()) {
      if (!options.strict_speakers) {
        ++report->unmapped_speakers[u.speaker];
        continue;
      }
      SCREENER_RETURN_IF_ERROR(c->Problem(path, u.line,
                                          "unknown speaker \"" + u.speaker +
                                              "\" (map it with --speakers " + u.speaker +
                                              "=interviewer|participant|other)"));
      continue;
    }
    if (role->second == SpeakerRole::kOther) {
      ++report->other_speaker_lines;
      continue;
    }
    if (u.excluded) ++report->excluded_lines;
    TranscriptLine l;
    l.participant = participant;
    l.conversation = conversation;
    l.turn = ++turn;
    l.speaker =
        role->second == SpeakerRole::kInterviewer ? Speaker::kInterviewer : Speaker::kParticipant;
    l.text = u.text;
    SCREENER_RETURN_IF_ERROR(c->Add({std::move(l), file_index, u.line}, path));
  }
  return Status::Ok();
}

std::string ChatConversationId(const std::string& path, const std::map<std::string, int>& stems) {
  const fs::path p(path);
  std::string stem = p.stem().string();
  auto it = stems.find(stem);
  if (it == stems.end() || it->second < 2) return stem;
  const std::string folder = p.parent_path().filename().string();
  return folder.empty() ? fs::path(p).replace_extension().string() : folder + "/" + stem;
}

// Checks that `out_dir` is absent, empty, or holds only earlier import
// output, which it replaces only with `force`.
Status CheckOutputDir(const std::string& out_dir, bool force) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) {
    fs::create_directories(out_dir, ec);
    if (ec) return Status::IOError(out_dir + ": cannot create directory: " + ec.message());
    return Status::Ok();
  }
  if (!fs::is_directory(out_dir, ec)) return Status::InvalidArgument(out_dir + ": not a directory");
  static const std::set<std::string> kOurs = {kTranscriptsFile, kLabelsFile, kReportFile};
  for (const auto& entry : fs::directory_iterator(out_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!kOurs.count(name) && name.rfind('.', 0) != 0)
      return Status::FailedPrecondition(out_dir +
                                        ": not empty and not an earlier import's output (found \"" +
                                        name + "\"); choose another --out");
  }
  if (!force && fs::exists(fs::path(out_dir) / kTranscriptsFile, ec))
    return Status::FailedPrecondition(out_dir + " holds an earlier import (" +
                                      std::string(kTranscriptsFile) +
                                      "); pass --force to replace it");
  return Status::Ok();
}

// Compiles --participant-pattern; an empty pattern leaves `pattern` unset.
Status CompileParticipantPattern(const std::string& spec, std::optional<std::regex>* pattern) {
  if (spec.empty()) return Status::Ok();
  try {
    pattern->emplace(spec, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    return Status::InvalidArgument("--participant-pattern: invalid regex: " +
                                   std::string(e.what()));
  }
  return Status::Ok();
}

// A CHAT conversation is named by its file stem; stems that occur in
// several folders (Pitt's cookie/001-0.cha, recall/001-0.cha) are
// qualified by their folder so they stay separate conversations.
std::map<std::string, int> CountChatStems(const std::vector<std::string>& files) {
  std::map<std::string, int> stem_count;
  for (const std::string& f : files)
    if (fs::path(f).extension() == ".cha") ++stem_count[fs::path(f).stem().string()];
  return stem_count;
}

// Stage 1: reads every input file into the collector; returns the bytes read.
Result<std::size_t> ReadAllInputs(const ImportOptions& options, const std::regex* pattern,
                                  Collector* c, ImportReport* report) {
  const std::map<std::string, int> stem_count = CountChatStems(c->files_);
  std::size_t input_bytes = 0;
  for (std::uint32_t f = 0; f < c->files_.size(); ++f) {
    const std::string& path = c->files_[f];
    SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
    ++report->files;
    input_bytes += text.size();
    if (fs::path(path).extension() == ".cha") {
      SCREENER_RETURN_IF_ERROR(ReadChat(path, f, text, ChatConversationId(path, stem_count),
                                        options, pattern, c, report));
    } else {
      SCREENER_RETURN_IF_ERROR(ReadJsonl(path, f, text, c, report));
    }
  }
  return input_bytes;
}

// Stage 2: reads the labels file (if any); participants without a label are
// a problem and, when skipped, land in `dropped`.
Status ReadImportLabels(const ImportOptions& options, Collector* c, ImportReport* report,
                        std::map<std::string, Label>* labels, std::set<std::string>* dropped) {
  if (options.labels_path.empty()) return Status::Ok();
  std::vector<std::pair<std::size_t, std::string>> bad_rows;
  SCREENER_ASSIGN_OR_RETURN(
      *labels, ReadLabels(options.labels_path, options.skip_bad ? &bad_rows : nullptr));
  for (auto& [line, problem] : bad_rows)
    report->skipped.push_back({options.labels_path, line, std::move(problem)});
  std::set<std::string> seen;
  for (const Conversation& conv : c->conversations_) {
    if (!seen.insert(conv.participant).second) continue;
    if (!labels->count(conv.participant)) {
      SCREENER_RETURN_IF_ERROR(c->Problem(
          options.labels_path, 0, "missing label for participant \"" + conv.participant + "\""));
      dropped->insert(conv.participant);
    }
  }
  for (const auto& [p, _] : *labels)
    if (!seen.count(p)) report->labels_without_transcripts.push_back(p);
  return Status::Ok();
}

// Sorts a conversation by turn and drops repeated turn numbers: the later
// line (in reading order) is the duplicate.
Status SortAndDropDuplicateTurns(Collector* c, Conversation* conv) {
  std::vector<RawLine>& lines = conv->lines;
  std::stable_sort(lines.begin(), lines.end(),
                   [](const RawLine& a, const RawLine& b) { return a.line.turn < b.line.turn; });
  for (std::size_t i = 1; i < lines.size();) {
    const RawLine& prev = lines[i - 1];
    const RawLine& cur = lines[i];
    if (cur.line.turn != prev.line.turn) {
      ++i;
      continue;
    }
    SCREENER_RETURN_IF_ERROR(c->Problem(c->files_[cur.file], cur.line_no,
                                        "duplicate turn " + std::to_string(cur.line.turn) +
                                            " in conversation \"" + cur.line.conversation +
                                            "\" (first at " + c->files_[prev.file] + ":" +
                                            std::to_string(prev.line_no) + ")"));
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return Status::Ok();
}

// Merges consecutive utterances of one speaker.
std::vector<TranscriptLine> MergeSpeakerRuns(Conversation* conv, ImportReport* report) {
  std::vector<TranscriptLine> merged;
  merged.reserve(conv->lines.size());
  for (RawLine& raw : conv->lines) {
    if (!merged.empty() && merged.back().speaker == raw.line.speaker) {
      TranscriptLine& prev = merged.back();
      if (!raw.line.text.empty()) {
        if (!prev.text.empty()) prev.text.push_back(' ');
        prev.text += raw.line.text;
      }
      if (!raw.line.question_id.empty()) prev.question_id = raw.line.question_id;
      ++report->merged;
      continue;
    }
    merged.push_back(std::move(raw.line));
  }
  return merged;
}

// State of stage 3 shared across conversations.
struct TurnMapping {
  const QuestionCatalogue& catalogue;
  QuestionMapper& mapper;
  ImportReport* report;
  double score_sum = 0;
  std::int64_t scored = 0;
};

// Gives an interviewer turn its question (given or mapped) and counts it;
// `topic` is the conversation's current topic, updated here.
void MapInterviewerTurn(TranscriptLine* l, std::string* topic, TurnMapping* m) {
  const QuestionCatalogue& catalogue = m->catalogue;
  ImportReport* report = m->report;
  std::size_t q;
  if (!l->question_id.empty()) {
    ++report->given_question_ids;
    q = *catalogue.IndexOf(l->question_id);
  } else {
    QuestionMapping qm = m->mapper.MapCached(l->text, *topic);
    q = qm.question;
    m->score_sum += qm.score;
    ++m->scored;
    int bin = std::clamp(static_cast<int>(qm.score * 10), 0, 9);
    ++report->score_histogram[bin];
    if (qm.below_threshold)
      ++report->below_threshold;
    else
      ++report->mapped;
    l->question_id = catalogue.question(q).id;
  }
  ++report->per_category[std::string(CategoryName(catalogue.question(q).category))];
  std::string_view t = m->mapper.TopicOfQuestion(q);
  if (!t.empty() && catalogue.question(q).category != Category::kUnspecified) *topic = t;
}

// Renumbers a merged conversation's turns, maps its questions and appends
// its lines to `out`.
void AppendConversation(std::vector<TranscriptLine>* merged, TurnMapping* m, std::string* out) {
  ImportReport* report = m->report;
  std::string topic;
  std::int64_t turn = 0;
  for (std::size_t i = 0; i < merged->size(); ++i) {
    TranscriptLine& l = (*merged)[i];
    l.turn = ++turn;
    if (l.speaker == Speaker::kInterviewer) {
      ++report->turns;
      if (i + 1 < merged->size()) ++report->answered_turns;
      MapInterviewerTurn(&l, &topic, m);
    } else if (i == 0 || (*merged)[i - 1].speaker != Speaker::kInterviewer) {
      ++report->unprompted_responses;
    }
    *out += FormatTranscriptLine(l);
    out->push_back('\n');
  }
  report->utterances += static_cast<std::int64_t>(merged->size());
}

// Stage 3: turn construction and mapping, conversation by conversation in
// input order; fills `out` and the set of participants kept.
Status BuildTranscripts(const QuestionCatalogue& catalogue, const ImportOptions& options,
                        const std::set<std::string>& dropped, std::size_t input_bytes, Collector* c,
                        ImportReport* report, std::string* out,
                        std::set<std::string>* participants) {
  QuestionMapper mapper(catalogue, options.mapper);
  TurnMapping mapping{catalogue, mapper, report};
  // Output is about the input's size plus ids: one allocation, no regrowth.
  out->reserve(input_bytes + input_bytes / 4);
  for (Conversation& conv : c->conversations_) {
    if (dropped.count(conv.participant) || conv.lines.empty()) continue;
    SCREENER_RETURN_IF_ERROR(SortAndDropDuplicateTurns(c, &conv));
    std::vector<TranscriptLine> merged = MergeSpeakerRuns(&conv, report);
    participants->insert(conv.participant);
    ++report->conversations;
    AppendConversation(&merged, &mapping, out);
  }
  report->participants = static_cast<int>(participants->size());
  report->mean_score =
      mapping.scored ? mapping.score_sum / static_cast<double>(mapping.scored) : 0.0;
  if (report->utterances == 0) return Status::InvalidArgument("no utterances to import");
  return Status::Ok();
}

// The labels of imported participants, counted by label in the report.
std::map<std::string, Label> KeepImportedLabels(const std::map<std::string, Label>& labels,
                                                const std::set<std::string>& participants,
                                                ImportReport* report) {
  std::map<std::string, Label> kept_labels;
  for (const auto& [p, l] : labels) {
    if (!participants.count(p)) continue;
    kept_labels.emplace(p, l);
    ++report->labels[std::string(LabelName(l))];
  }
  return kept_labels;
}

// Stage 4: writes everything or nothing.
Status WriteImportOutputs(const std::string& out_dir, const ImportOptions& options,
                          const QuestionCatalogue& catalogue, const ImportReport& report,
                          const std::string& transcripts,
                          const std::map<std::string, Label>& kept_labels) {
  SCREENER_RETURN_IF_ERROR(CheckOutputDir(out_dir, options.force));
  const std::string dir = fs::path(out_dir).string();
  const std::string labels_text = FormatLabels(kept_labels);
  const std::string report_text = report.ToJson(options, catalogue);
  std::vector<std::pair<std::string, std::string_view>> files = {
      {dir + "/" + kTranscriptsFile, transcripts}, {dir + "/" + kReportFile, report_text}};
  if (!options.labels_path.empty()) files.emplace_back(dir + "/" + kLabelsFile, labels_text);
  SCREENER_RETURN_IF_ERROR(WriteFilesAtomically(files));
  if (options.labels_path.empty()) {
    std::error_code ec;
    fs::remove(dir + "/" + kLabelsFile, ec);  // stale output of an earlier import
  }
  return Status::Ok();
}

}  // namespace

Status ParseSpeakerRoles(const std::string& spec, std::map<std::string, SpeakerRole>* out) {
  out->clear();
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    std::size_t comma = spec.find(',', pos);
    if (comma == std::string::npos) comma = spec.size();
    std::string item = spec.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) {
      if (comma == spec.size()) break;
      continue;
    }
    std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      return Status::InvalidArgument("--speakers: \"" + item + "\" is not CODE=role");
    std::string code = item.substr(0, eq), role = item.substr(eq + 1);
    SpeakerRole r;
    if (role == "interviewer")
      r = SpeakerRole::kInterviewer;
    else if (role == "participant")
      r = SpeakerRole::kParticipant;
    else if (role == "other")
      r = SpeakerRole::kOther;
    else
      return Status::InvalidArgument("--speakers: unknown role \"" + role + "\" for " + code +
                                     " (expected interviewer, participant or other)");
    if (!out->emplace(code, r).second)
      return Status::InvalidArgument("--speakers: " + code + " given twice");
  }
  if (out->empty()) return Status::InvalidArgument("--speakers: no CODE=role entries");
  return Status::Ok();
}

std::int64_t ImportReport::UnmappedLines() const {
  std::int64_t n = 0;
  for (const auto& [code, lines] : unmapped_speakers) n += lines;
  return n;
}

std::string ImportReport::ToJson(const ImportOptions& options,
                                 const QuestionCatalogue& catalogue) const {
  nlohmann::ordered_json j;
  j["format"] = "screener-import-report";
  j["version"] = 1;
  j["catalogue_sha256"] = catalogue.content_hash();
  j["source"] = options.source;
  j["mapper"] = {{"threshold", options.mapper.threshold},
                 {"topic_threshold", options.mapper.topic_threshold}};
  j["counts"] = {{"files", files},
                 {"lines_read", lines_read},
                 {"utterances", utterances},
                 {"merged_lines", merged},
                 {"other_speaker_lines", other_speaker_lines},
                 {"unmapped_speaker_lines", UnmappedLines()},
                 {"excluded_lines", excluded_lines},
                 {"participants", participants},
                 {"conversations", conversations},
                 {"turns", turns},
                 {"answered_turns", answered_turns},
                 {"unprompted_responses", unprompted_responses}};
  j["mapping"] = {{"given_question_ids", given_question_ids}, {"mapped", mapped},
                  {"below_threshold", below_threshold},       {"mean_score", mean_score},
                  {"score_histogram", score_histogram},       {"per_category", per_category}};
  j["unmapped_speakers"] = unmapped_speakers;
  j["labels"] = labels;
  j["labels_without_transcripts"] = labels_without_transcripts;
  nlohmann::ordered_json skips = nlohmann::ordered_json::array();
  for (const auto& p : skipped)
    skips.push_back({{"file", p.file}, {"line", p.line}, {"problem", p.problem}});
  j["skipped"] = skips;
  return j.dump(2) + "\n";
}

Result<ImportReport> ImportCorpus(const QuestionCatalogue& catalogue, const ImportOptions& options,
                                  const std::string& out_dir) {
  ImportReport report;
  report.score_histogram.assign(10, 0);
  Collector c(options, catalogue, &report);
  SCREENER_RETURN_IF_ERROR(ExpandInputs(options.inputs, &c.files_));
  std::optional<std::regex> pattern;
  SCREENER_RETURN_IF_ERROR(CompileParticipantPattern(options.participant_pattern, &pattern));
  SCREENER_ASSIGN_OR_RETURN(std::size_t input_bytes,
                            ReadAllInputs(options, pattern ? &*pattern : nullptr, &c, &report));
  std::map<std::string, Label> labels;
  std::set<std::string> dropped_participants;
  SCREENER_RETURN_IF_ERROR(ReadImportLabels(options, &c, &report, &labels, &dropped_participants));
  std::string out;
  std::set<std::string> participants;
  SCREENER_RETURN_IF_ERROR(BuildTranscripts(catalogue, options, dropped_participants, input_bytes,
                                            &c, &report, &out, &participants));
  const std::map<std::string, Label> kept_labels =
      KeepImportedLabels(labels, participants, &report);
  SCREENER_RETURN_IF_ERROR(
      WriteImportOutputs(out_dir, options, catalogue, report, out, kept_labels));
  return report;
}

}  // namespace screener
