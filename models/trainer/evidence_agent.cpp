#include "models/trainer/evidence_agent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

#include "common/random.h"
#include "models/agent/evidence_state.h"
#include "models/agent/question_policy.h"
#include "models/learn/torch_threads.h"

namespace screener {
namespace {

// One virtual participant: a score model, a class and a person effect.
struct Virtual {
  const AnswerModel::Parameters* p = nullptr;
  int label = 0;
  double effect = 0.0;

  double Answer(std::size_t q, Rng* rng) const {
    return rng->Normal(p->class_mean[label][q] + effect, std::sqrt(p->noise_var[q]));
  }
};

struct Run {
  const AnswerModel* model;
  const QuestionCatalogue* catalogue;
  std::size_t greeting;
  const EvidenceAgentOptions* options;
  std::unique_ptr<DqnTrainer> trainer;
  Rng rng;
  ReplayBuffer buffer;
  EvidenceAgentReport rep;
};

double LogScore(double p_mci, int label) {
  return std::log(std::clamp(label == 1 ? p_mci : 1.0 - p_mci, 1e-6, 1.0));
}

struct EpisodeOutcome {
  double total = 0.0;
  bool correct = false;
};

// One episode: the agent's epsilon-greedy actions, or (demonstration) the
// greedy policy's on the same state.
Result<EpisodeOutcome> Episode(const Virtual& who, double epsilon, bool demonstration, Run* r) {
  SCREENER_ASSIGN_OR_RETURN(EvidenceState state,
                            EvidenceState::Create(*r->catalogue, r->model, r->options->budget));
  state.Record(r->greeting, who.Answer(r->greeting, &r->rng));
  const double base = LogScore(state.p_mci(), who.label);
  std::vector<float> features = state.Features();
  std::vector<unsigned char> mask = state.Mask();
  double total = 0.0;
  for (int t = 1; t <= r->options->budget; ++t) {
    if (std::find(mask.begin(), mask.end(), 1) == mask.end()) break;
    Transition tr;
    tr.state = std::move(features);
    tr.action = demonstration
                    ? GreedyPolicy(r->model).Choose(state.evidence(), mask, 1).front().question
                    : r->trainer->Act(tr.state.data(), mask.data(), epsilon, &r->rng);
    state.Record(tr.action, who.Answer(tr.action, &r->rng));
    tr.reward = static_cast<float>(LogScore(state.p_mci(), who.label) - base);
    features = state.Features();
    mask = state.Mask();
    tr.terminal = t == r->options->budget || std::find(mask.begin(), mask.end(), 1) == mask.end();
    tr.next_state = features;
    tr.next_mask = mask;
    total += tr.reward;
    r->buffer.Add(std::move(tr));
    ++r->rep.steps;
    if (!demonstration &&
        r->rep.steps % static_cast<std::uint64_t>(r->options->dqn.train_every) == 0 &&
        r->buffer.size() >= static_cast<std::size_t>(r->options->dqn.batch_size)) {
      SCREENER_RETURN_IF_ERROR(r->trainer->Update(r->buffer, &r->rng).status());
      ++r->rep.updates;
    }
  }
  return EpisodeOutcome{total, (state.p_mci() >= 0.5) == (who.label == 1)};
}

// Demonstrations: the greedy policy's episodes fill the buffer, then the
// network takes pretrain_updates minibatch updates on them (target synced
// every pretrain_sync_updates), so exploration starts from greedy's values.
template <typename Draw>
Status Demonstrate(const Draw& draw, Run* r) {
  for (int e = 0; e < r->options->demonstrations; ++e)
    SCREENER_RETURN_IF_ERROR(Episode(draw(), 0.0, true, r).status());
  if (r->buffer.size() == 0) return Status::Ok();
  for (int u = 0; u < r->options->dqn.pretrain_updates; ++u) {
    SCREENER_RETURN_IF_ERROR(r->trainer->Update(r->buffer, &r->rng).status());
    ++r->rep.updates;
    if ((u + 1) % r->options->dqn.pretrain_sync_updates == 0) r->trainer->SyncTarget();
  }
  r->trainer->SyncTarget();
  return Status::Ok();
}

double Epsilon(const DqnOptions& o, int episode, int episodes) {
  const double decay = std::max(1.0, o.epsilon_decay_fraction * episodes);
  const double f = std::min(1.0, episode / decay);
  return o.epsilon_start + (o.epsilon_end - o.epsilon_start) * f;
}

Status CheckInputs(const AnswerModel& model,
                   const std::vector<AnswerModel::Parameters>& respondents,
                   const QuestionCatalogue& catalogue, std::size_t greeting,
                   const EvidenceAgentOptions& o) {
  if (respondents.empty()) return Status::InvalidArgument("agent: no respondent models");
  for (const AnswerModel::Parameters& p : respondents)
    if (p.num_questions != model.num_questions() || p.class_mean[0].size() != p.num_questions ||
        p.class_mean[1].size() != p.num_questions || p.noise_var.size() != p.num_questions)
      return Status::InvalidArgument("agent: a respondent model disagrees with the answer model");
  if (greeting >= catalogue.size())
    return Status::InvalidArgument("agent: greeting outside the catalogue");
  if (o.episodes < 1 || o.budget < 1)
    return Status::InvalidArgument("agent: episodes and budget must be at least 1");
  return ValidateDqnOptions(o.dqn);
}

}  // namespace

Result<EvidenceAgentOptions> EvidenceAgentProfile(std::string_view name) {
  EvidenceAgentOptions o;
  if (name == "default" || name == "paper") return o;
  if (name == "quick") {
    o.dqn.hidden = 32;
    o.episodes = 200;
    return o;
  }
  return Status::InvalidArgument("unknown profile '" + std::string(name) +
                                 "' (known: quick, default, paper)");
}

Result<QPolicy> TrainEvidenceAgent(const AnswerModel& model,
                                   const std::vector<AnswerModel::Parameters>& respondents,
                                   const QuestionCatalogue& catalogue, std::size_t greeting,
                                   double base_rate, const EvidenceAgentOptions& options,
                                   std::uint64_t seed, EvidenceAgentReport* report) {
  SCREENER_RETURN_IF_ERROR(CheckInputs(model, respondents, catalogue, greeting, options));
  const auto start = std::chrono::steady_clock::now();
  TorchThreadsScope threads(options.dqn.num_threads, options.dqn.backend == DqnBackend::kTorch
                                                         ? TorchThreadsScope::Libtorch::kOpen
                                                         : TorchThreadsScope::Libtorch::kIfOpen);
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<DqnTrainer> trainer,
                            DqnTrainer::Create(EvidenceState::Dim(catalogue.size()),
                                               catalogue.size(), options.dqn, DeriveSeed(seed, 1)));
  Run r{&model,
        &catalogue,
        greeting,
        &options,
        std::move(trainer),
        Rng(DeriveSeed(seed, 2)),
        ReplayBuffer(static_cast<std::size_t>(options.dqn.replay_capacity)),
        {}};
  const auto draw = [&] {
    Virtual who;
    who.p = &respondents[r.rng.Index(respondents.size())];
    who.label = r.rng.Bernoulli(base_rate) ? 1 : 0;
    who.effect = r.rng.Normal(0.0, std::sqrt(who.p->person_var));
    return who;
  };
  SCREENER_RETURN_IF_ERROR(Demonstrate(draw, &r));
  std::deque<EpisodeOutcome> recent;
  for (int e = 0; e < options.episodes; ++e) {
    SCREENER_ASSIGN_OR_RETURN(
        EpisodeOutcome outcome,
        Episode(draw(), Epsilon(options.dqn, e, options.episodes), false, &r));
    recent.push_back(outcome);
    if (recent.size() > 100) recent.pop_front();
    if ((e + 1) % options.dqn.target_sync_episodes == 0) r.trainer->SyncTarget();
  }
  r.rep.episodes = options.episodes;
  for (const EpisodeOutcome& o : recent) {
    r.rep.final_mean_return += o.total / static_cast<double>(recent.size());
    r.rep.final_accuracy += (o.correct ? 1.0 : 0.0) / static_cast<double>(recent.size());
  }
  r.rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = r.rep;
  return r.trainer->Export();
}

}  // namespace screener
