#include <cstdio>
#include <iostream>

#include "models/tools/lab_flags.h"
#include "models/trainer/bundle_writer.h"

namespace screener {
namespace {

struct TrainArgs {
  std::string corpus, out;
  AgentArgs agent;
  std::uint64_t seed = SplitOptions{}.seed;
  bool force = false;
};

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
  if (!a.agent.quiet) std::cout << manifest->ToJson();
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
  tr->agent.Add(trn);
  return {trn, [tr, catalogue] { return RunTrainCommand(*tr, *catalogue); }};
}

}  // namespace screener
