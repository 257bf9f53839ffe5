#include <cstdio>
#include <iostream>

#include "models/eval/agent_eval.h"
#include "models/eval/report.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

struct EvaluateArgs {
  std::string corpus, out, ks, rl_budgets;
  AgentArgs agent;
  SplitOptions splits;
};

int RunEvaluateCommand(const EvaluateArgs& a, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(a.corpus, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  EvaluationOptions o;
  auto po = a.agent.Build(a.splits.seed);
  if (!po.ok()) return Fail(po.status());
  o.pipeline = *po;
  o.splits = a.splits;
  if (o.pipeline.profile == "quick") {
    o.ks = {1, 3, 5, 10};
    o.rl_budgets = {5, 10};
  }
  if (a.agent.max_turns > 0) {
    std::vector<int> ks;
    for (int k : o.ks)
      if (k < a.agent.max_turns) ks.push_back(k);
    ks.push_back(a.agent.max_turns);
    o.ks = ks;
  }
  if (!a.ks.empty()) {
    auto ks = ParseIntList(a.ks, "--ks");
    if (!ks.ok()) return Fail(ks.status());
    o.ks = *ks;
  }
  if (!a.rl_budgets.empty()) {
    auto b = ParseIntList(a.rl_budgets, "--rl-budgets");
    if (!b.ok()) return Fail(b.status());
    o.rl_budgets = *b;
  }
  StageBars bars(a.agent.quiet);
  o.progress = [&](const std::string& stage, int done, int total) {
    bars.Update(stage, done, total);
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto doc = RunEvaluation(*corpus, *cat, o);
  bars.Clear();
  if (!doc.ok()) return Fail(doc.status());
  Status st = WriteFileAtomically(a.out, doc->ToJson());
  if (!st.ok()) return Fail(st);
  std::fprintf(stderr, "wrote %s in %.1f s\n", a.out.c_str(), SecondsSince(t0));
  if (!a.agent.quiet) std::cout << RenderEvaluationMarkdown(*doc);
  return kExitOk;
}

}  // namespace

LabCommand AddEvaluateCommand(CLI::App* app, const std::string* catalogue) {
  auto ev = std::make_shared<EvaluateArgs>();
  auto* eva =
      app->add_subcommand("evaluate", "the agent's evaluation (the method's Tables 1, 4, 5)");
  eva->add_option("--corpus", ev->corpus, "imported corpus directory with labels.csv")->required();
  eva->add_option("--out", ev->out, "results JSON to write")->required();
  eva->add_option("--ks", ev->ks, "comma-separated numbers of questions k");
  eva->add_option("--rl-budgets", ev->rl_budgets,
                  "budgets T to train rl_T agents for (default: every k)");
  ev->agent.Add(eva);
  AddSplitFlags(eva, &ev->splits);
  return {eva, [ev, catalogue] { return RunEvaluateCommand(*ev, *catalogue); }};
}

}  // namespace screener
