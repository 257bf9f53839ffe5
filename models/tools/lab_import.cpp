#include <cstdio>
#include <iostream>

#include "common/importer.h"
#include "common/question_mapper.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

struct ImportArgs {
  std::vector<std::string> inputs;
  std::string out, labels, speakers, pattern, catalogue, source = "unrecorded";
  bool skip_bad = false, verbatim = false, json = false, strict_speakers = false, force = false;
  double threshold = QuestionMapperOptions{}.threshold;
};

// On stderr: the CHAT speakers --speakers did not map, which were dropped.
void WarnUnmapped(const ImportReport& r) {
  if (r.unmapped_speakers.empty()) return;
  std::string codes;
  for (const auto& [code, lines] : r.unmapped_speakers)
    codes += (codes.empty() ? "" : ", ") + code + " (" + std::to_string(lines) + " lines)";
  std::fprintf(stderr,
               "screener-lab import: warning: speakers not mapped by --speakers were dropped: %s; "
               "map them with --speakers CODE=interviewer|participant|other, or pass "
               "--strict-speakers to make this an error\n",
               codes.c_str());
}

int RunImport(const ImportArgs& a) {
  auto cat = LoadCatalogue(a.catalogue);
  if (!cat.ok()) return Fail(cat.status());
  ImportOptions o;
  o.inputs = a.inputs;
  o.labels_path = a.labels;
  o.participant_pattern = a.pattern;
  o.skip_bad = a.skip_bad;
  o.strict_speakers = a.strict_speakers;
  o.force = a.force;
  o.source = a.source;
  o.chat.verbatim = a.verbatim;
  o.mapper.threshold = a.threshold;
  if (!a.speakers.empty()) {
    Status s = ParseSpeakerRoles(a.speakers, &o.speakers);
    if (!s.ok()) return Fail(s);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto report = ImportCorpus(*cat, o, a.out);
  if (!report.ok()) return Fail(report.status());
  const double secs = SecondsSince(t0);
  WarnUnmapped(*report);
  if (a.json) {
    std::cout << report->ToJson(o, *cat);
    return kExitOk;
  }
  const ImportReport& r = *report;
  std::printf("imported %d files into %s in %.2f s\n", r.files, a.out.c_str(), secs);
  std::printf("  participants %d, conversations %d, questions %lld (answered %lld)\n",
              r.participants, r.conversations, static_cast<long long>(r.turns),
              static_cast<long long>(r.answered_turns));
  std::printf(
      "  mapped %lld, below threshold -> unspecified %lld, ids given %lld, mean score %.3f\n",
      static_cast<long long>(r.mapped), static_cast<long long>(r.below_threshold),
      static_cast<long long>(r.given_question_ids), r.mean_score);
  if (!r.labels.empty()) {
    std::printf("  labels:");
    for (const auto& [l, n] : r.labels) std::printf(" %s %d", l.c_str(), n);
    std::printf("\n");
  }
  if (!r.skipped.empty()) {
    std::printf("  skipped %zu problems (--skip-bad); see import-report.json:\n", r.skipped.size());
    for (std::size_t i = 0; i < r.skipped.size() && i < 10; ++i) {
      const auto& p = r.skipped[i];
      std::printf("    %s%s: %s\n", p.file.c_str(),
                  p.line ? (":" + std::to_string(p.line)).c_str() : "", p.problem.c_str());
    }
  }
  return kExitOk;
}

}  // namespace

LabCommand AddImportCommand(CLI::App* app, const std::string* catalogue) {
  auto ia = std::make_shared<ImportArgs>();
  auto* imp =
      app->add_subcommand("import", "import JSONL / CHAT transcripts into a corpus directory");
  imp->add_option("inputs", ia->inputs, "JSONL or .cha files, or directories of them")->required();
  imp->add_option("--out", ia->out, "corpus directory to write")->required();
  imp->add_option("--labels", ia->labels, "labels.csv (participant,label with MCI or NL)");
  imp->add_option("--speakers", ia->speakers,
                  "CHAT speaker roles, e.g. MOT=interviewer,CHI=participant,COL=other "
                  "(default INV=interviewer,PAR=participant; other speakers are dropped)");
  imp->add_option("--participant-pattern", ia->pattern,
                  "regex whose first group of a CHAT file stem is the participant id");
  imp->add_option("--threshold", ia->threshold, "question-mapping similarity threshold")
      ->check(CLI::Range(0.0, 1.0));
  imp->add_option("--source", ia->source,
                  "what the transcripts are: synthetic, real or unrecorded (default); recorded in "
                  "the report and in bundles trained on the corpus")
      ->check(CLI::IsMember({"synthetic", "real", "unrecorded"}));
  imp->add_flag("--skip-bad", ia->skip_bad, "skip bad lines and report them instead of failing");
  imp->add_flag("--strict-speakers", ia->strict_speakers,
                "CHAT: a speaker --speakers does not map is an error (default: dropped, counted "
                "in the report, with a warning)");
  imp->add_flag("--force", ia->force, "replace an earlier import in --out");
  imp->add_flag("--verbatim", ia->verbatim, "CHAT: keep retraced words and original forms");
  imp->add_flag("--json", ia->json, "print the import report as JSON");
  return {imp, [ia, catalogue] {
            ia->catalogue = *catalogue;
            return RunImport(*ia);
          }};
}

}  // namespace screener
