// Shared pieces of screener-lab's commands (models/tools/lab_*.cpp): exit
// codes, error reporting, the catalogue and corpus loaders, and the flags more
// than one command takes. Internal to screener_lab.
//
// Thread-safety: the commands run on the main thread; nothing here is shared.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/progress.h"
#include "common/status.h"
#include "models/learn/splits.h"
#include "models/text/encoder_factory.h"
#include "models/trainer/agent_pipeline.h"
#include "models/trainer/dqn.h"
#include "models/trainer/evidence_agent.h"

namespace screener {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Prints "screener-lab: error: <message>" to stderr; returns kExitFailure.
int Fail(const Status& s);

// The catalogue at `path`, or the default one when empty.
Result<QuestionCatalogue> LoadCatalogue(const std::string& path);

double SecondsSince(std::chrono::steady_clock::time_point t0);

// The non-empty comma-separated parts of `s`.
std::vector<std::string> SplitList(const std::string& s);

// Positive integers from a comma-separated list; the error names `flag`.
Result<std::vector<int>> ParseIntList(const std::string& s, const char* flag);

// A corpus that has labels.csv (error otherwise).
Result<Corpus> LoadLabelledCorpus(const std::string& dir, const QuestionCatalogue& cat);

// --seed, --splits and --test-fraction.
void AddSplitFlags(CLI::App* cmd, SplitOptions* o);

// One progress bar per stage name, closed when the stage is done; quiet
// bars print nothing.
class StageBars {
 public:
  explicit StageBars(bool quiet) : quiet_(quiet) {}
  void Update(const std::string& stage, int done, int total);
  void UpdateAgent(const TrainProgress& p);
  void Clear() { bars_.clear(); }

 private:
  ProgressBar& Bar(const std::string& stage);
  bool quiet_;
  std::map<std::string, std::unique_ptr<ProgressBar>> bars_;
};

// Flags naming the files behind an encoder, shared by baselines and features.
struct EncoderFlags {
  std::string fasttext_bin, model, vocab, lexical_categories;
  EncoderSpec Spec(const std::string& kind) const;
  void Add(CLI::App* cmd);
};

// Flags shared by `evaluate` and `train`: a profile, then overrides.
struct AgentArgs {
  std::string profile = "default", encoder = "lexical", classifier, masking, summary, dqn_backend;
  EncoderFlags files;
  int max_turns = 0, episodes = -1, threads = 2, sim_hidden = 0, dqn_hidden = 0;
  int pretrain_updates = -1, agent_episodes = -1;
  double gamma = -1;
  bool allow_repeats = false, no_policy_mask = false, sequential = false, quiet = false;

  void Add(CLI::App* cmd);
  Result<AgentPipelineOptions> Build(std::uint64_t seed) const;
  // The agent on the serving-time state: EvidenceAgentProfile(profile) with
  // --agent-episodes.
  Result<EvidenceAgentOptions> BuildAgent() const;
};

// A registered command: its CLI11 subcommand and what runs when it is chosen.
struct LabCommand {
  CLI::App* cmd = nullptr;
  std::function<int()> run;
};

// One per command (models/tools/lab_<command>.cpp); `catalogue` is the global
// --catalogue flag's value, read when the command runs.
LabCommand AddImportCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddSynthCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddSummaryCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddMappingEvalCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddBaselinesCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddFeaturesCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddReportCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddEmbedCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddEvaluateCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddTrainCommand(CLI::App* app, const std::string* catalogue);
LabCommand AddVersionCommand(CLI::App* app, const std::string* catalogue);

}  // namespace screener
