#include "models/tools/lab_flags.h"

#include <cstdio>
#include <iostream>

namespace screener {

int Fail(const Status& s) {
  std::cerr << "screener-lab: error: " << s.message() << "\n";
  return kExitFailure;
}

Result<QuestionCatalogue> LoadCatalogue(const std::string& path) {
  return QuestionCatalogue::Load(path.empty() ? DefaultCataloguePath() : path);
}

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t c = s.find(',', pos);
    if (c == std::string::npos) c = s.size();
    if (c > pos) out.push_back(s.substr(pos, c - pos));
    pos = c + 1;
  }
  return out;
}

Result<Corpus> LoadLabelledCorpus(const std::string& dir, const QuestionCatalogue& cat) {
  SCREENER_ASSIGN_OR_RETURN(Corpus corpus, LoadCorpus(dir, cat));
  if (!corpus.has_labels)
    return Status::InvalidArgument(dir + ": no labels.csv (import with --labels)");
  return corpus;
}

Result<std::vector<int>> ParseIntList(const std::string& s, const char* flag) {
  std::vector<int> out;
  for (const std::string& part : SplitList(s)) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(part, &used);
      if (used != part.size() || v < 1) throw std::invalid_argument(part);
      out.push_back(v);
    } catch (const std::exception&) {
      return Status::InvalidArgument(std::string(flag) + ": '" + part +
                                     "' is not a positive integer");
    }
  }
  return out;
}

void AddSplitFlags(CLI::App* cmd, SplitOptions* o) {
  cmd->add_option("--seed", o->seed, "seed of the splits and of all training");
  cmd->add_option("--splits", o->splits, "number of stratified shuffle splits")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--test-fraction", o->test_fraction, "share of participants tested per split")
      ->check(CLI::Range(0.05, 0.95));
}

ProgressBar& StageBars::Bar(const std::string& stage) {
  auto& bar = bars_[stage];
  if (!bar) bar = std::make_unique<ProgressBar>(stage, quiet_);
  return *bar;
}

void StageBars::Update(const std::string& stage, int done, int total) {
  Bar(stage).Update(done, total);
  if (done == total) bars_[stage].reset();
}

void StageBars::UpdateAgent(const TrainProgress& p) {
  ProgressBar& bar = Bar("agent");
  char extra[128];
  std::snprintf(extra, sizeof extra, "%.1f ep/s, return %.0f, accuracy %.2f, eps %.2f",
                p.episodes_per_second, p.mean_return, p.accuracy, p.epsilon);
  bar.SetSuffix(extra);
  bar.Update(p.episodes_done, p.episodes_total);
  if (p.episodes_done == p.episodes_total) bars_["agent"].reset();
}

EncoderSpec EncoderFlags::Spec(const std::string& kind) const {
  EncoderSpec s;
  s.kind = kind;
  s.fasttext_bin = fasttext_bin;
  s.torchscript_module = model;
  s.torchscript_vocab = vocab;
  s.lexical_categories = lexical_categories;
  return s;
}

void EncoderFlags::Add(CLI::App* cmd) {
  cmd->add_option("--fasttext-bin", fasttext_bin,
                  "fasttext: a trained .bin (default: train on each training split)");
  cmd->add_option("--model", model, "torchscript: module file (.pt)");
  cmd->add_option("--vocab", vocab, "torchscript: WordPiece vocab.txt");
  cmd->add_option("--lexical-categories", lexical_categories,
                  "lexical: word-category file (default schema/lexical-categories.json)");
}

void AgentArgs::Add(CLI::App* cmd) {
  cmd->add_option("--profile", profile, "quick (tests), default, or paper (the paper's sizes)");
  cmd->add_option("--encoder", encoder,
                  "response encoder (one that does not fit: lexical, "
                  "torchscript, fasttext with --fasttext-bin)");
  files.Add(cmd);
  cmd->add_option("--classifier", classifier, "lr_l1 (default), svm_l1 or svm_l2");
  cmd->add_option("--masking", masking, "additive (default) or multiplicative (the paper's)");
  cmd->add_option("--dqn-backend", dqn_backend,
                  "blas (default: plain C++ on OpenBLAS) or torch (the libtorch reference)");
  cmd->add_option("--summary-column", summary,
                  "simulator summary in the state: greeting (default) or first");
  cmd->add_option("--max-turns", max_turns, "turn budget T (default 35)")
      ->check(CLI::Range(1, 200));
  cmd->add_option("--episodes", episodes, "exploration episodes per training participant (M)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--pretrain-updates", pretrain_updates, "Q updates on corpus episodes")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--gamma", gamma, "discount")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--agent-episodes", agent_episodes,
                  "episodes of the served agent's training against virtual participants")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--simulator-hidden", sim_hidden, "simulator hidden units")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--dqn-hidden", dqn_hidden, "Q-network hidden units")->check(CLI::Range(1, 4096));
  cmd->add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 64));
  cmd->add_flag("--allow-repeats", allow_repeats, "let the agent ask a question twice (the paper)");
  cmd->add_flag("--no-policy-mask", no_policy_mask, "do not mask confirmation/clarification");
  cmd->add_flag("--sequential", sequential,
                "train participant by participant (Algorithm 1's order) instead of interleaved");
  cmd->add_flag("--quiet", quiet, "no progress");
}

Result<AgentPipelineOptions> AgentArgs::Build(std::uint64_t seed) const {
  SCREENER_ASSIGN_OR_RETURN(AgentPipelineOptions o, PipelineProfile(profile));
  o.encoder = files.Spec(encoder);
  o.seed = seed;
  o.threads = threads;
  if (!classifier.empty()) o.classifier = classifier;
  if (!masking.empty()) {
    SCREENER_ASSIGN_OR_RETURN(o.dqn.masking, ParseMasking(masking));
  }
  if (!dqn_backend.empty()) {
    SCREENER_ASSIGN_OR_RETURN(o.dqn.backend, ParseDqnBackend(dqn_backend));
  }
  if (summary == "first") {
    o.summary = SummaryColumn::kFirst;
  } else if (!summary.empty() && summary != "greeting") {
    return Status::InvalidArgument("--summary-column must be greeting or first, got '" + summary +
                                   "'");
  }
  if (max_turns > 0) o.environment.max_turns = max_turns;
  if (episodes >= 0) o.dqn.episodes_per_participant = episodes;
  if (pretrain_updates >= 0) o.dqn.pretrain_updates = pretrain_updates;
  if (gamma >= 0) o.dqn.gamma = gamma;
  if (sim_hidden > 0) o.simulator.hidden = sim_hidden;
  if (dqn_hidden > 0) o.dqn.hidden = dqn_hidden;
  o.environment.no_repeat = !allow_repeats;
  o.environment.policy_mask = !no_policy_mask;
  o.dqn.interleave = !sequential;
  return o;
}

Result<EvidenceAgentOptions> AgentArgs::BuildAgent() const {
  SCREENER_ASSIGN_OR_RETURN(EvidenceAgentOptions o, EvidenceAgentProfile(profile));
  if (agent_episodes > 0) o.episodes = agent_episodes;
  if (!dqn_backend.empty()) {
    SCREENER_ASSIGN_OR_RETURN(o.dqn.backend, ParseDqnBackend(dqn_backend));
  }
  return o;
}

}  // namespace screener
