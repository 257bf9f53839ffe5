#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "models/eval/agent_eval.h"
#include "models/eval/bundle_eval.h"
#include "models/eval/report.h"
#include "models/eval/report_screening.h"
#include "models/eval/screening_eval.h"
#include "models/text/any_encoder.h"
#include "models/tools/lab_flags.h"
#include "models/tools/lab_live.h"
#include "models/trainer/answer_model_fit.h"

namespace screener {
namespace {

struct EvaluateArgs {
  std::string corpus, out, html, ks, rl_budgets, protocol, truth, bundle;
  bool tables = false, no_dqn = false, no_select = false, json = false;
  LiveRespondentOptions live;
  AgentArgs agent;
  SplitOptions splits;
};

// The k values: the profile's, capped by --max-turns, or --ks.
Result<std::vector<int>> Ks(const EvaluateArgs& a, const AgentPipelineOptions& po) {
  std::vector<int> ks = {1, 3, 5, 7, 10, 15, 20, 25, 30, 35};
  if (po.profile == "quick") ks = {1, 3, 5, 10};
  if (a.agent.max_turns > 0) {
    std::vector<int> capped;
    for (int k : ks)
      if (k < a.agent.max_turns) capped.push_back(k);
    capped.push_back(a.agent.max_turns);
    ks = capped;
  }
  if (!a.ks.empty()) return ParseIntList(a.ks, "--ks");
  return ks;
}

// The method's Tables 1, 4 and 5 (--tables): the paper's protocol only.
int RunTables(const EvaluateArgs& a, const Corpus& corpus, const QuestionCatalogue& cat,
              const AgentPipelineOptions& po, const std::vector<int>& ks) {
  EvaluationOptions o;
  o.pipeline = po;
  o.splits = a.splits;
  o.ks = ks;
  if (po.profile == "quick") o.rl_budgets = {5, 10};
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
  auto doc = RunEvaluation(corpus, cat, o);
  bars.Clear();
  if (!doc.ok()) return Fail(doc.status());
  Status st = WriteFileAtomically(a.out, doc->ToJson());
  if (!st.ok()) return Fail(st);
  std::fprintf(stderr, "wrote %s in %.1f s\n", a.out.c_str(), SecondsSince(t0));
  if (a.json) {
    std::cout << doc->ToJson();
  } else if (!a.agent.quiet) {
    std::cout << RenderEvaluationMarkdown(*doc);
  }
  return kExitOk;
}

// The ceiling of the yield check: a policy that asks exactly the five
// highest-weight questions in turns 1-5, equally often.
double OracleSpearman(const LiveRespondent& live, const QuestionCatalogue& cat) {
  std::vector<double> weights;
  for (std::size_t q = 0; q < cat.size(); ++q)
    if (cat.question(q).category != Category::kGreetings && q != cat.goodbye_index())
      weights.push_back(live.question_weights[q]);
  std::vector<double> sorted = weights;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const double fifth = sorted[std::min<std::size_t>(4, sorted.size() - 1)];
  std::vector<double> counts(weights.size());
  for (std::size_t i = 0; i < weights.size(); ++i) counts[i] = weights[i] >= fifth ? 1.0 : 0.0;
  return SpearmanCorrelation(counts, weights);
}

// Spearman of each policy's use of a question in turns 1-5 against its
// generator weight (greeting and goodbye left out: every policy opens with
// the one and never asks the other).
YieldCheck CheckYield(const ScreeningEvaluation& doc, const LiveRespondent& live,
                      const QuestionCatalogue& cat) {
  YieldCheck y;
  y.yield_profile = live.yield_profile;
  for (const QuestionUse& use : doc.question_use) {
    std::vector<double> counts, weights;
    for (std::size_t i = 0; i < use.questions.size(); ++i) {
      auto q = cat.IndexOf(use.questions[i]);
      if (!q || cat.question(*q).category == Category::kGreetings || *q == cat.goodbye_index())
        continue;
      counts.push_back(use.counts[i]);
      weights.push_back(live.question_weights[*q]);
    }
    y.spearman.emplace_back(use.policy, SpearmanCorrelation(counts, weights));
  }
  y.spearman.emplace_back("oracle_top5", OracleSpearman(live, cat));
  return y;
}

// --protocol: one name, a comma-separated list, or "all"; empty: live when
// the corpus has generator truth, else restricted.
Result<std::vector<EvalProtocol>> Protocols(const std::string& flag, bool has_truth) {
  std::string names = flag.empty() ? (has_truth ? "live" : "restricted") : flag;
  if (names == "all") names = "live,restricted,paper";
  std::vector<EvalProtocol> out;
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    const std::string name = names.substr(start, end - start);
    const std::optional<EvalProtocol> p = ParseProtocol(name);
    if (!p)
      return Status::InvalidArgument(
          "--protocol: expected live, restricted, paper, a comma-separated list or all; got '" +
          name + "'");
    out.push_back(*p);
    start = end + 1;
  }
  return out;
}

Result<ScreeningEvalOptions> ScreeningOptions(const EvaluateArgs& a, const QuestionCatalogue& cat,
                                              const AgentPipelineOptions& po,
                                              const std::vector<int>& ks,
                                              std::optional<LiveRespondent>* live) {
  ScreeningEvalOptions o;
  o.pipeline = po;
  o.splits = a.splits;
  o.ks = ks;
  o.dqn = !a.no_dqn;
  SCREENER_ASSIGN_OR_RETURN(o.answer_model, AnswerModelProfile(po.profile));
  SCREENER_ASSIGN_OR_RETURN(o.agent, a.agent.BuildAgent());
  o.select = !a.no_select;
  const std::string truth = GeneratorTruthPath(a.corpus, a.truth);
  SCREENER_ASSIGN_OR_RETURN(o.protocols, Protocols(a.protocol, !truth.empty()));
  if (std::find(o.protocols.begin(), o.protocols.end(), EvalProtocol::kLive) != o.protocols.end()) {
    SCREENER_ASSIGN_OR_RETURN(*live, MakeLiveRespondent(truth, cat, a.live));
    o.live_respondent = (*live)->factory;
    o.live_name = (*live)->description;
    o.oracle_weights = (*live)->question_weights;  // the ceiling row, "oracle"
  }
  return o;
}

// `path` with ".<protocol>" before its extension when several protocols ran.
std::string PathFor(const std::string& path, const std::string& protocol, bool several) {
  if (!several || path.empty()) return path;
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + "." + protocol;
  return path.substr(0, dot) + "." + protocol + path.substr(dot);
}

Status WriteDocuments(const EvaluateArgs& a, std::vector<ScreeningEvaluation>* docs,
                      const std::optional<LiveRespondent>& live, const QuestionCatalogue& cat) {
  const bool several = docs->size() > 1;
  nlohmann::ordered_json by_protocol = nlohmann::ordered_json::object();
  for (ScreeningEvaluation& doc : *docs) {
    if (live && doc.protocol == "live") doc.yield = CheckYield(doc, *live, cat);
    const std::string out = PathFor(a.out, doc.protocol, several);
    SCREENER_RETURN_IF_ERROR(WriteFileAtomically(out, doc.ToJson()));
    if (!a.html.empty())
      SCREENER_RETURN_IF_ERROR(
          WriteFileAtomically(PathFor(a.html, doc.protocol, several), RenderScreeningHtml(doc)));
    std::fprintf(stderr, "wrote %s\n", out.c_str());
    if (a.json) {
      by_protocol[doc.protocol] = nlohmann::ordered_json::parse(doc.ToJson());
    } else if (!a.agent.quiet) {
      std::cout << RenderScreeningMarkdown(doc);
    }
  }
  // --json: the document, or one per protocol keyed by its name.
  if (a.json) std::cout << (several ? by_protocol : by_protocol.begin().value()).dump(2) << "\n";
  return Status::Ok();
}

int RunScreening(const EvaluateArgs& a, const Corpus& corpus, const QuestionCatalogue& cat,
                 const AgentPipelineOptions& po, const std::vector<int>& ks) {
  std::optional<LiveRespondent> live;
  auto o = ScreeningOptions(a, cat, po, ks, &live);
  if (!o.ok()) return Fail(o.status());
  StageBars bars(a.agent.quiet);
  o->progress = [&](const std::string& stage, int done, int total) {
    bars.Update(stage, done, total);
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto docs = RunScreeningEvaluation(corpus, cat, *o);
  bars.Clear();
  if (!docs.ok()) return Fail(docs.status());
  Status st = WriteDocuments(a, &*docs, live, cat);
  if (!st.ok()) return Fail(st);
  std::fprintf(stderr, "evaluated in %.1f s\n", SecondsSince(t0));
  return kExitOk;
}

// --bundle: the frozen bundle on the corpus, restricted protocol.
int RunBundle(const EvaluateArgs& a, const Corpus& corpus, const QuestionCatalogue& cat) {
  if (!a.protocol.empty() && a.protocol != "restricted")
    return Fail(Status::InvalidArgument(
        "--bundle scores with the corpus's real answers: only --protocol restricted"));
  auto bundle = LoadBundle(a.bundle, cat, MakeAnyEncoder);
  if (!bundle.ok()) return Fail(bundle.status());
  BundleEvalOptions o;
  o.seed = a.splits.seed;
  if (!a.ks.empty()) {
    auto ks = ParseIntList(a.ks, "--ks");
    if (!ks.ok()) return Fail(ks.status());
    o.ks = *ks;
  }
  auto doc = RunBundleEvaluation(**bundle, corpus, cat, o);
  if (!doc.ok()) return Fail(doc.status());
  std::vector<ScreeningEvaluation> docs = {std::move(*doc)};
  Status st = WriteDocuments(a, &docs, std::nullopt, cat);
  return st.ok() ? kExitOk : Fail(st);
}

int RunEvaluateCommand(const EvaluateArgs& a, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(a.corpus, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  if (!a.bundle.empty()) return RunBundle(a, *corpus, *cat);
  auto po = a.agent.Build(a.splits.seed);
  if (!po.ok()) return Fail(po.status());
  auto ks = Ks(a, *po);
  if (!ks.ok()) return Fail(ks.status());
  if (a.tables) return RunTables(a, *corpus, *cat, *po, *ks);
  return RunScreening(a, *corpus, *cat, *po, *ks);
}

}  // namespace

LabCommand AddEvaluateCommand(CLI::App* app, const std::string* catalogue) {
  auto ev = std::make_shared<EvaluateArgs>();
  auto* eva = app->add_subcommand(
      "evaluate",
      "every question policy on new people: AUC, calibration and stops after k questions");
  eva->add_option("--corpus", ev->corpus, "imported corpus directory with labels.csv")->required();
  eva->add_option("--out", ev->out, "results JSON to write")->required();
  eva->add_option("--protocol", ev->protocol,
                  "live (the generator answers; default with truth.json), restricted (real "
                  "answers; default otherwise), paper (each person's own simulator), a "
                  "comma-separated list or all; several write FILE.<protocol>.json");
  eva->add_option("--bundle", ev->bundle,
                  "score this frozen bundle on the corpus (restricted protocol; nothing refitted)");
  eva->add_option("--truth", ev->truth,
                  "live: the generator's truth.json (default: truth.json in the corpus directory)");
  eva->add_option("--html", ev->html, "also write the HTML report (reliability, curves)");
  eva->add_option("--ks", ev->ks, "comma-separated numbers of questions k");
  eva->add_option("--fresh", ev->live.fresh_per_split,
                  "live: fresh generator participants per split (default 300)");
  eva->add_option("--fresh-seed", ev->live.fresh_seed,
                  "live: seed of the fresh participants (default 777; not the corpus's)");
  eva->add_flag("--no-dqn", ev->no_dqn, "leave the agent out (no DQN training)");
  eva->add_flag("--no-select", ev->no_select,
                "no `served` row (skip choosing the served policy inside each split)");
  eva->add_flag("--tables", ev->tables,
                "the method's Tables 1, 4, 5 instead (paper protocol, rl_T/pi/pi_real rows)");
  eva->add_option("--rl-budgets", ev->rl_budgets,
                  "--tables: budgets T to train rl_T agents for (default: every k)");
  eva->add_flag("--json", ev->json,
                "print the results document instead of the tables (several protocols: an "
                "object keyed by protocol)");
  ev->agent.Add(eva);
  AddSplitFlags(eva, &ev->splits);
  return {eva, [ev, catalogue] { return RunEvaluateCommand(*ev, *catalogue); }};
}

}  // namespace screener
