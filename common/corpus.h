// The corpus data model and its on-disk format (a corpus directory).
//
// A corpus directory holds:
//   transcripts.jsonl  one utterance per line (see TranscriptLine)
//   labels.csv         header `participant,label`, label `MCI` or `NL`
// and, when written by `screener-lab import`, import-report.json.
// The formats are documented in docs/formats.md and described by
// schema/transcript-line.schema.json.
//
// Thread-safety: plain values.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/status.h"

namespace screener {

enum class Speaker { kInterviewer, kParticipant };
std::string_view SpeakerName(Speaker s);  // "interviewer" | "participant"

enum class Label { kNL, kMCI };
std::string_view LabelName(Label l);  // "NL" | "MCI"
std::optional<Label> ParseLabel(std::string_view s);

// One line of transcripts.jsonl:
// {"participant":"P001","conversation":"P001-C1","turn":3,"speaker":"interviewer",
//  "text":"...","question_id":"..."}
// `turn` orders utterances within a conversation (unique per conversation);
// `question_id` is optional and only allowed on interviewer lines.
struct TranscriptLine {
  std::string participant;
  std::string conversation;
  std::int64_t turn = 0;
  Speaker speaker = Speaker::kInterviewer;
  std::string text;
  std::string question_id;  // empty when absent
  // Interviewer lines of a screening export: who chose the question
  // ("agent" | "clinician"); empty when absent (an imported transcript).
  std::string chosen_by;
};

// Parses one JSONL line. Errors (kInvalidArgument) describe the problem
// without a location; callers prefix "file:line". Unknown fields are errors.
Result<TranscriptLine> ParseTranscriptLine(std::string_view line);
// Serialises one line (no trailing newline) with keys in the order above;
// `question_id` and `chosen_by` omitted when empty.
std::string FormatTranscriptLine(const TranscriptLine& line);

// Reads labels.csv. Errors name `path:line` (bad header, unknown label,
// duplicate participant, empty file). When `skipped_rows` is given, a bad row
// is recorded there as (line, problem) and skipped instead of failing the
// read (a bad header or an empty file still fails).
Result<std::map<std::string, Label>> ReadLabels(
    const std::string& path,
    std::vector<std::pair<std::size_t, std::string>>* skipped_rows = nullptr);
// As ReadLabels, on the file's contents; `source` (a path) names them in
// errors ("source:line: problem").
Result<std::map<std::string, Label>> ParseLabels(
    std::string_view text, const std::string& source,
    std::vector<std::pair<std::size_t, std::string>>* skipped_rows = nullptr);
// CSV text of labels (header + one row per participant, sorted by id).
std::string FormatLabels(const std::map<std::string, Label>& labels);

// True when `s` is valid UTF-8; otherwise sets *bad_offset to the first bad byte.
bool IsValidUtf8(std::string_view s, std::size_t* bad_offset = nullptr);

// Writes `contents` to `path` atomically: a temporary file in the same
// directory, fsync, then rename over `path`. On error nothing is left at `path`
// that was not there before (an existing file is untouched).
Status WriteFileAtomically(const std::string& path, std::string_view contents);
// Writes several files so that either all of them are replaced or none is:
// every file is staged as a synced temporary first, then all are renamed.
// (A crash between two renames can leave some renamed; nothing is ever torn.)
Status WriteFilesAtomically(const std::vector<std::pair<std::string, std::string_view>>& files);
// Reads a whole file.
Result<std::string> ReadFile(const std::string& path);

}  // namespace screener

namespace screener {

class QuestionCatalogue;

// An imported corpus in memory: participants -> conversations -> turns.
struct CorpusTurn {
  std::size_t question = 0;   // catalogue index
  std::string question_text;  // interviewer's words
  std::string response;       // participant's words; empty when unanswered
  bool answered = false;
};

struct CorpusConversation {
  std::string id;
  std::vector<CorpusTurn> turns;  // in order; turns[0] is usually the greeting
};

struct CorpusParticipant {
  std::string id;
  std::optional<Label> label;  // nullopt when labels.csv lacks the participant
  std::vector<CorpusConversation> conversations;
};

struct Corpus {
  std::vector<CorpusParticipant> participants;  // in order of first appearance
  std::string transcripts_sha256;               // of transcripts.jsonl bytes
  bool has_labels = false;                      // labels.csv was present
  // "synthetic" | "real" | "unrecorded": the `source` of the corpus's
  // import-report.json (ImportOptions::source); "unrecorded" without one.
  std::string source = "unrecorded";
};

// Loads `dir`/transcripts.jsonl (every interviewer line must carry a
// question_id known to `catalogue`, as `screener-lab import` writes) and
// `dir`/labels.csv when present, and the source from
// `dir`/import-report.json when present. Errors name file:line; a report that
// is not a JSON object or whose source is not one of the three is an error.
Result<Corpus> LoadCorpus(const std::string& dir, const QuestionCatalogue& catalogue);

}  // namespace screener
