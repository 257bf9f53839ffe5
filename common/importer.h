// The import pipeline behind `screener-lab import`: JSONL and CHAT transcripts
// (files or directories of them) into a corpus directory.
//
// Turn construction (docs/formats.md): utterances of a conversation are ordered
// by `turn`; consecutive utterances of one speaker are merged; each
// interviewer utterance is paired with the participant's response that follows
// it and mapped to a catalogue question (QuestionMapper) unless it already
// carries a valid question_id.
//
// Errors: every problem names "file:line" and what is wrong. Without
// `skip_bad` the first problem fails the import (kInvalidArgument) and nothing
// is written; with it the offending line (or, for a missing label, the
// participant) is skipped and listed in the report. Outputs are staged and
// renamed into place only when everything succeeded.
//
// Thread-safety: Import() is a pure function of its arguments and the files.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/chat.h"
#include "common/question_mapper.h"
#include "common/status.h"

namespace screener {

// Role of a CHAT speaker code.
enum class SpeakerRole { kInterviewer, kParticipant, kOther };

struct ImportOptions {
  std::vector<std::string> inputs;  // files (.jsonl, .cha) or directories of them
  std::string labels_path;          // labels.csv; empty: no labels
  // CHAT speaker code -> role. Default: INV interviewer, PAR participant.
  // Codes mapped to kOther are dropped (counted in the report). A code that
  // is used but not mapped (real CHILDES files have extra speakers: COL,
  // RIC, ...) is dropped too and counted per code in the report's
  // unmapped_speakers, unless `strict_speakers`: then it is an "unknown
  // speaker" error naming file and line.
  std::map<std::string, SpeakerRole> speakers = {{"INV", SpeakerRole::kInterviewer},
                                                 {"PAR", SpeakerRole::kParticipant}};
  // For CHAT files: participant id = first capture group of this ECMAScript
  // regex matched against the file stem (e.g. "^(\\d+)-" for Pitt's 001-0.cha);
  // empty: the stem itself. The conversation id is always the stem.
  std::string participant_pattern;
  bool strict_speakers = false;
  bool skip_bad = false;
  // An `out_dir` that holds an earlier import is replaced only with `force`
  // (otherwise kFailedPrecondition naming --force).
  bool force = false;
  // What the transcripts are, as the importer's user says: "synthetic" (made
  // by a generator such as screener-lab synth), "real" (people's
  // conversations) or "unrecorded" (not said). Written to the report, read
  // back by LoadCorpus and carried into bundle manifests; never guessed.
  std::string source = "unrecorded";
  QuestionMapperOptions mapper;
  ChatCleanOptions chat;
};

// Parses "MOT=interviewer,CHI=participant,COL=other" into `out` (replacing its
// contents). Errors name the bad entry.
Status ParseSpeakerRoles(const std::string& spec, std::map<std::string, SpeakerRole>* out);

struct ImportProblem {
  std::string file;
  std::size_t line = 0;  // 0: the whole file or participant
  std::string problem;
};

struct ImportReport {
  int files = 0;
  std::int64_t lines_read = 0;           // JSONL lines and CHAT main tiers read
  std::int64_t utterances = 0;           // after merging consecutive same-speaker lines
  std::int64_t merged = 0;               // lines merged into a previous one
  std::int64_t other_speaker_lines = 0;  // CHAT lines of speakers mapped to "other"
  // CHAT lines of speakers --speakers did not map (dropped), per code.
  std::map<std::string, std::int64_t> unmapped_speakers;
  std::int64_t excluded_lines = 0;  // CHAT lines with [+ exc] (kept, counted)
  int participants = 0;
  int conversations = 0;
  std::int64_t turns = 0;                 // interviewer utterances (questions)
  std::int64_t answered_turns = 0;        // questions followed by a participant response
  std::int64_t unprompted_responses = 0;  // participant utterances with no question before
  std::int64_t given_question_ids = 0;    // interviewer lines that already had an id
  std::int64_t mapped = 0;                // mapped to an entry directly
  std::int64_t below_threshold = 0;       // fell back to an unspecified comment
  std::map<std::string, std::int64_t> per_category;  // category -> questions
  std::vector<std::int64_t> score_histogram;         // 10 bins over [0, 1]
  double mean_score = 0.0;
  std::map<std::string, int> labels;  // "MCI"/"NL" -> participants
  std::vector<std::string> labels_without_transcripts;
  std::vector<ImportProblem> skipped;

  // Lines of unmapped_speakers, all codes.
  std::int64_t UnmappedLines() const;
  // The import-report.json document.
  std::string ToJson(const ImportOptions& options, const QuestionCatalogue& catalogue) const;
};

// Runs the import and writes `out_dir`/transcripts.jsonl, labels.csv (when
// labels were given) and import-report.json. `out_dir` is created if needed;
// an existing directory may hold only earlier import output.
Result<ImportReport> ImportCorpus(const QuestionCatalogue& catalogue, const ImportOptions& options,
                                  const std::string& out_dir);

}  // namespace screener
