#include <cstdio>
#include <iostream>

#include "common/random.h"
#include "models/eval/policy_selection.h"
#include "models/tools/lab_flags.h"
#include "models/trainer/bundle_writer.h"

namespace screener {
namespace {

struct TrainArgs {
  std::string corpus, out;
  AgentArgs agent;
  std::uint64_t seed = SplitOptions{}.seed;
  std::string policy;  // --policy: forced; empty: selected
  int select_folds = 3, select_k = 5;
  bool force = false, json = false;
};

// The served policy: chosen on held-out folds of the corpus (restricted
// protocol; models/eval/policy_selection.h), or forced with --policy (the
// candidates are still scored, for the manifest).
BundleTrainOptions::PolicyChooser Chooser(const TrainArgs& a, const BundleTrainOptions& o) {
  PolicySelectionOptions so;
  so.folds = a.select_folds;
  so.k = a.select_k;
  so.answer_model = o.answer_model;
  so.agent = o.agent;
  so.agent.budget = o.pipeline.environment.max_turns;
  so.agent_respondents = o.agent_respondents;
  so.path_budget = o.pipeline.environment.max_turns;
  const std::string forced = a.policy;
  const std::uint64_t seed = DeriveSeed(o.pipeline.seed, 700);
  return [so, forced, seed](const EncodedCorpus& corpus, const QuestionCatalogue& catalogue,
                            const Encoder& encoder, std::size_t greeting,
                            PolicyPaths* paths) -> Result<PolicySelection> {
    std::vector<std::size_t> all(corpus.participants.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    SCREENER_ASSIGN_OR_RETURN(PolicySelection s, SelectPolicy(corpus, all, catalogue, encoder,
                                                              greeting, so, seed, paths));
    if (!forced.empty()) {
      s.policy = forced;
      s.chosen_by = "forced";
    }
    return s;
  };
}

int RunTrainCommand(const TrainArgs& a, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(a.corpus, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  auto po = a.agent.Build(a.seed);
  if (!po.ok()) return Fail(po.status());
  StageBars bars(a.agent.quiet);
  BundleTrainOptions o;
  o.pipeline = *po;
  auto answer_model = AnswerModelProfile(po->profile);
  if (!answer_model.ok()) return Fail(answer_model.status());
  o.answer_model = *answer_model;
  auto agent = a.agent.BuildAgent();
  if (!agent.ok()) return Fail(agent.status());
  o.agent = *agent;
  o.select_policy = Chooser(a, o);
  o.overwrite = a.force;
  o.progress = [&](const std::string& stage, int done, int total) {
    bars.Update(stage, done, total);
  };
  o.agent_progress = [&](const TrainProgress& p) { bars.UpdateAgent(p); };
  const auto t0 = std::chrono::steady_clock::now();
  auto manifest = TrainBundle(*corpus, *cat, a.corpus, a.out, o);
  bars.Clear();
  if (!manifest.ok()) return Fail(manifest.status());
  std::fprintf(stderr, "wrote bundle %s in %.1f s\n", a.out.c_str(), SecondsSince(t0));
  if (a.json || !a.agent.quiet) std::cout << manifest->ToJson();
  return kExitOk;
}

}  // namespace

LabCommand AddTrainCommand(CLI::App* app, const std::string* catalogue) {
  auto tr = std::make_shared<TrainArgs>();
  auto* trn = app->add_subcommand("train", "train the screening bundle on every participant");
  trn->add_option("--corpus", tr->corpus, "imported corpus directory with labels.csv")->required();
  trn->add_option("--out", tr->out, "bundle directory to write")->required();
  trn->add_option("--seed", tr->seed, "seed of all training");
  trn->add_flag("--force", tr->force, "replace an existing bundle directory");
  trn->add_option("--policy", tr->policy,
                  "serve this policy instead of the one selected on held-out folds")
      ->check(CLI::IsMember({"dqn", "greedy", "ranked"}));
  trn->add_option("--select-folds", tr->select_folds, "folds of the policy selection")
      ->check(CLI::Range(2, 100));
  trn->add_option("--select-k", tr->select_k,
                  "questions after which the selection compares policies")
      ->check(CLI::Range(1, 200));
  trn->add_flag("--json", tr->json, "print the manifest (JSON) even with --quiet");
  tr->agent.Add(trn);
  return {trn, [tr, catalogue] { return RunTrainCommand(*tr, *catalogue); }};
}

}  // namespace screener
