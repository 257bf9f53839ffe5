// DQN trainer: options, replay buffer, the trainer around its learner
// (models/trainer/dqn_learner.h), and Algorithm 1.
#include "models/trainer/dqn.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <tuple>

#include "models/learn/blas_mlp.h"
#include "models/learn/torch_threads.h"
#include "models/trainer/dqn_learner.h"

namespace screener {

std::string_view DqnBackendName(DqnBackend b) { return b == DqnBackend::kBlas ? "blas" : "torch"; }

Result<DqnBackend> ParseDqnBackend(std::string_view name) {
  if (name == "blas") return DqnBackend::kBlas;
  if (name == "torch") return DqnBackend::kTorch;
  return Status::InvalidArgument("unknown DQN backend '" + std::string(name) +
                                 "' (known: blas, torch)");
}

Status ValidateDqnOptions(const DqnOptions& o) {
  auto bad = [](const std::string& what) { return Status::InvalidArgument("DQN option " + what); };
  if (o.hidden < 1) return bad("hidden must be >= 1");
  if (!(o.gamma >= 0 && o.gamma <= 1)) return bad("gamma must be in [0, 1]");
  if (!(o.learning_rate > 0)) return bad("learning_rate must be > 0");
  if (o.batch_size < 1) return bad("batch_size must be >= 1");
  if (o.replay_capacity < o.batch_size) return bad("replay_capacity must be >= batch_size");
  if (o.target_sync_episodes < 1) return bad("target_sync_episodes must be >= 1");
  if (!(o.epsilon_start >= 0 && o.epsilon_start <= 1 && o.epsilon_end >= 0 && o.epsilon_end <= 1))
    return bad("epsilon_start and epsilon_end must be in [0, 1]");
  if (!(o.epsilon_decay_fraction > 0 && o.epsilon_decay_fraction <= 1))
    return bad("epsilon_decay_fraction must be in (0, 1]");
  if (o.episodes_per_participant < 0) return bad("episodes_per_participant must be >= 0");
  if (o.pretrain_updates < 0) return bad("pretrain_updates must be >= 0");
  if (o.pretrain_sync_updates < 1) return bad("pretrain_sync_updates must be >= 1");
  if (o.train_every < 1) return bad("train_every must be >= 1");
  if (!(o.reward_scale > 0) || !std::isfinite(o.reward_scale))
    return bad("reward_scale must be > 0");
  if (o.num_threads < 0) return bad("num_threads must be >= 0");
  return Status::Ok();
}

// ---- ReplayBuffer ----

void ReplayBuffer::Add(Transition t) {
  ++added_;
  if (items_.size() < capacity_) {
    items_.push_back(std::move(t));
    return;
  }
  items_[next_] = std::move(t);
  next_ = (next_ + 1) % capacity_;
}

std::vector<std::size_t> ReplayBuffer::Sample(std::size_t n, Rng* rng) const {
  std::vector<std::size_t> out(n);
  for (auto& i : out) i = static_cast<std::size_t>(rng->Below(items_.size()));
  return out;
}

// ---- DqnTrainer ----

namespace {

// torch.nn.Linear's default initialisation of the three layers from `seed`.
QPolicy::Weights InitialWeights(std::size_t state_dim, std::size_t num_actions,
                                const DqnOptions& options, std::uint64_t seed) {
  QPolicy::Weights w;
  w.state_dim = state_dim;
  w.num_actions = num_actions;
  w.hidden = static_cast<std::size_t>(options.hidden);
  w.masking = options.masking;
  w.reward_scale = options.reward_scale;
  w.w1.resize(w.hidden * state_dim);
  w.b1.resize(w.hidden);
  w.w2.resize(w.hidden * w.hidden);
  w.b2.resize(w.hidden);
  w.w3.resize(num_actions * w.hidden);
  w.b3.resize(num_actions);
  Rng rng(seed);
  InitializeLinear(w.w1, w.b1, state_dim, &rng);
  InitializeLinear(w.w2, w.b2, w.hidden, &rng);
  InitializeLinear(w.w3, w.b3, w.hidden, &rng);
  return w;
}

// A batch of `rows` rows of the given shape (the buffers every update refills).
DqnBatch EmptyBatch(std::size_t rows, std::size_t state_dim, std::size_t num_actions) {
  DqnBatch b;
  b.rows = rows;
  b.state_dim = state_dim;
  b.num_actions = num_actions;
  b.state.resize(rows * state_dim);
  b.next_state.resize(rows * state_dim);
  b.next_mask.resize(rows * num_actions);
  b.action.resize(rows);
  b.reward.resize(rows);
  b.terminal.resize(rows);
  return b;
}

// Copies transitions `idx` of `buffer` into `b`.
void GatherBatch(const ReplayBuffer& buffer, const std::vector<std::size_t>& idx,
                 double reward_scale, DqnBatch* b) {
  const std::size_t sd = b->state_dim, na = b->num_actions;
  for (std::size_t k = 0; k < b->rows; ++k) {
    const Transition& t = buffer.at(idx[k]);
    std::memcpy(&b->state[k * sd], t.state.data(), sd * sizeof(float));
    std::memcpy(&b->next_state[k * sd], t.next_state.data(), sd * sizeof(float));
    for (std::size_t a = 0; a < na; ++a) b->next_mask[k * na + a] = t.next_mask[a] ? 1 : 0;
    b->action[k] = static_cast<std::int64_t>(t.action);
    b->reward[k] = static_cast<float>(t.reward * reward_scale);
    b->terminal[k] = t.terminal ? 1 : 0;
  }
}

}  // namespace

struct DqnTrainer::Impl {
  DqnOptions options;
  std::size_t state_dim = 0, num_actions = 0;
  std::unique_ptr<DqnLearner> learner;
  DqnBatch batch;
  std::uint64_t updates = 0;
  std::vector<float> q;
};

DqnTrainer::DqnTrainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DqnTrainer::~DqnTrainer() = default;

Result<std::unique_ptr<DqnTrainer>> DqnTrainer::Create(std::size_t state_dim,
                                                       std::size_t num_actions,
                                                       const DqnOptions& options,
                                                       std::uint64_t seed) {
  SCREENER_RETURN_IF_ERROR(ValidateDqnOptions(options));
  if (state_dim == 0 || num_actions == 0)
    return Status::InvalidArgument("DQN: state and action counts must be > 0");
  try {
    auto impl = std::make_unique<Impl>();
    impl->options = options;
    impl->state_dim = state_dim;
    impl->num_actions = num_actions;
    if (options.backend == DqnBackend::kBlas) {
      impl->learner = MakeBlasDqnLearner(state_dim, num_actions, options);
    } else {
      SCREENER_ASSIGN_OR_RETURN(impl->learner,
                                MakeTorchDqnLearner(state_dim, num_actions, options));
    }
    impl->learner->Load(InitialWeights(state_dim, num_actions, options, seed));
    impl->batch = EmptyBatch(static_cast<std::size_t>(options.batch_size), state_dim, num_actions);
    impl->q.resize(num_actions);
    return std::unique_ptr<DqnTrainer>(new DqnTrainer(std::move(impl)));
  } catch (const std::exception& e) {
    return Status::Internal(std::string("DQN: libtorch failed: ") + e.what());
  }
}

void DqnTrainer::OnlineQ(const float* state, float* q) const { impl_->learner->OnlineQ(state, q); }
void DqnTrainer::TargetQ(const float* state, float* q) const { impl_->learner->TargetQ(state, q); }
std::uint64_t DqnTrainer::updates() const { return impl_->updates; }
void DqnTrainer::SyncTarget() { impl_->learner->SyncTarget(); }

Status DqnTrainer::Load(const QPolicy::Weights& w) {
  const std::size_t sd = impl_->state_dim, na = impl_->num_actions,
                    h = static_cast<std::size_t>(impl_->options.hidden);
  if (w.state_dim != sd || w.num_actions != na || w.hidden != h || w.w1.size() != h * sd ||
      w.b1.size() != h || w.w2.size() != h * h || w.b2.size() != h || w.w3.size() != na * h ||
      w.b3.size() != na)
    return Status::InvalidArgument("DQN: weights of another shape than the trainer's");
  impl_->learner->Load(w);
  return Status::Ok();
}

std::size_t DqnTrainer::Act(const float* state, const unsigned char* mask, double epsilon,
                            Rng* rng) {
  const std::size_t n = impl_->num_actions;
  if (rng->Uniform() < epsilon) {
    std::size_t allowed = 0;
    for (std::size_t a = 0; a < n; ++a) allowed += mask[a] ? 1 : 0;
    if (allowed > 0) {
      std::size_t k = static_cast<std::size_t>(rng->Below(allowed));
      for (std::size_t a = 0; a < n; ++a)
        if (mask[a] && k-- == 0) return a;
    }
  }
  OnlineQ(state, impl_->q.data());
  return MaskedArgmax(impl_->q.data(), mask, n, impl_->options.masking);
}

Result<double> DqnTrainer::Update(const ReplayBuffer& buffer, Rng* rng) {
  Impl& m = *impl_;
  const std::vector<std::size_t> idx =
      buffer.Sample(static_cast<std::size_t>(m.options.batch_size), rng);
  GatherBatch(buffer, idx, m.options.reward_scale, &m.batch);
  try {
    const double loss = m.learner->Update(m.batch);
    if (!std::isfinite(loss)) return Status::Internal("DQN: loss became non-finite");
    ++m.updates;
    return loss;
  } catch (const std::exception& e) {
    return Status::Internal(std::string("DQN: libtorch failed: ") + e.what());
  }
}

QPolicy::Weights DqnTrainer::Weights() const {
  QPolicy::Weights w;
  w.state_dim = impl_->state_dim;
  w.num_actions = impl_->num_actions;
  w.hidden = static_cast<std::size_t>(impl_->options.hidden);
  w.masking = impl_->options.masking;
  w.reward_scale = impl_->options.reward_scale;
  impl_->learner->Save(&w);
  return w;
}

QPolicy DqnTrainer::Export() const {
  // The weights come from a finite, well-shaped network.
  return std::move(QPolicy::FromWeights(Weights())).value();
}

// ---- Algorithm 1 ----

namespace {

Transition MakeTransition(const std::vector<float>& state, std::size_t action, const StepResult& r,
                          const DialogueEnvironment& env) {
  Transition t;
  t.state = state;
  t.action = action;
  t.reward = static_cast<float>(r.reward);
  t.next_state = env.state();
  t.next_mask = env.mask();
  t.terminal = r.terminal;
  return t;
}

// The state of one TrainAgent run, shared by its stages.
struct AgentTraining {
  DialogueEnvironment* env;
  const DqnOptions& options;
  std::unique_ptr<DqnTrainer> trainer;
  Rng rng;
  ReplayBuffer buffer;
  AgentTrainReport rep;
  std::deque<double> recent_loss;              // the last 1000 losses
  std::deque<std::pair<double, bool>> recent;  // (return, correct) of the last 100 episodes
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  Status Update() {
    SCREENER_ASSIGN_OR_RETURN(const double loss, trainer->Update(buffer, &rng));
    recent_loss.push_back(loss);
    if (recent_loss.size() > 1000) recent_loss.pop_front();
    return Status::Ok();
  }
  void SyncTarget() {
    trainer->SyncTarget();
    ++rep.target_syncs;
  }
  // Mean return and share correct over the recent episodes.
  std::pair<double, double> RecentMeans() const {
    double sum = 0;
    int ok = 0;
    for (const auto& [r, c] : recent) {
      sum += r;
      ok += c ? 1 : 0;
    }
    return {sum / recent.size(), static_cast<double>(ok) / recent.size()};
  }
};

Status CheckTrainInputs(const std::vector<AgentParticipant>& train, const DqnOptions& options) {
  SCREENER_RETURN_IF_ERROR(ValidateDqnOptions(options));
  if (train.empty()) return Status::InvalidArgument("agent training: no training participants");
  for (const auto& p : train)
    if (!p.env.simulator)
      return Status::InvalidArgument("agent training: participant without simulator");
  return Status::Ok();
}

// Stage 1: every corpus episode (ended with goodbye) into the replay buffer.
Status FillFromCorpus(const std::vector<AgentParticipant>& train, AgentTraining* t) {
  DialogueEnvironment* env = t->env;
  for (const AgentParticipant& p : train) {
    for (const std::vector<std::size_t>& seq : p.corpus_questions) {
      env->Reset(&p.env);
      for (std::size_t q : seq) {
        if (env->done()) break;
        if (q >= env->num_actions())
          return Status::InvalidArgument("agent training: corpus question index out of range");
        std::vector<float> s = env->state();
        const StepResult r = env->Step(q);
        t->buffer.Add(MakeTransition(s, q, r, *env));
      }
      if (!env->done()) {
        std::vector<float> s = env->state();
        const StepResult r = env->Step(env->goodbye());
        t->buffer.Add(MakeTransition(s, env->goodbye(), r, *env));
      }
    }
  }
  t->rep.pretrain_transitions = t->buffer.size();
  return Status::Ok();
}

// Stage 2: Q updates on the corpus transitions.
Status Pretrain(AgentTraining* t) {
  if (t->buffer.size() == 0) return Status::Ok();
  for (int u = 0; u < t->options.pretrain_updates; ++u) {
    SCREENER_RETURN_IF_ERROR(t->Update());
    if ((u + 1) % t->options.pretrain_sync_updates == 0) t->SyncTarget();
  }
  t->rep.pretrain_updates = t->options.pretrain_updates;
  t->SyncTarget();
  return Status::Ok();
}

// The participant of every exploration episode: shuffled rounds (interleave)
// or M episodes per participant in turn.
std::vector<std::size_t> EpisodeOrder(std::size_t n, AgentTraining* t) {
  const int m = t->options.episodes_per_participant;
  std::vector<std::size_t> order;
  if (t->options.interleave) {
    std::vector<std::size_t> round(n);
    for (int r = 0; r < m; ++r) {
      for (std::size_t i = 0; i < n; ++i) round[i] = i;
      t->rng.Shuffle(&round);
      order.insert(order.end(), round.begin(), round.end());
    }
  } else {
    for (std::size_t i = 0; i < n; ++i)
      for (int r = 0; r < m; ++r) order.push_back(i);
  }
  return order;
}

// One epsilon-greedy episode, learning as it goes.
Status RunEpisode(const EnvParticipant& participant, double eps, AgentTraining* t) {
  DialogueEnvironment* env = t->env;
  const DqnOptions& o = t->options;
  env->Reset(&participant);
  double ret = 0.0;
  bool correct = false;
  while (!env->done()) {
    std::vector<float> s = env->state();
    const std::size_t a = t->trainer->Act(s.data(), env->mask().data(), eps, &t->rng);
    const StepResult r = env->Step(a);
    ret += r.reward;
    correct = r.terminal && r.correct;
    t->buffer.Add(MakeTransition(s, a, r, *env));
    ++t->rep.steps;
    if (t->rep.steps % static_cast<std::uint64_t>(o.train_every) == 0 &&
        t->buffer.size() >= static_cast<std::size_t>(o.batch_size))
      SCREENER_RETURN_IF_ERROR(t->Update());
  }
  t->recent.emplace_back(ret, correct);
  if (t->recent.size() > 100) t->recent.pop_front();
  return Status::Ok();
}

// Stage 3: exploration, with progress every 10 episodes.
Status Explore(const std::vector<AgentParticipant>& train,
               const std::function<void(const TrainProgress&)>& progress, AgentTraining* t) {
  const DqnOptions& o = t->options;
  const std::vector<std::size_t> order = EpisodeOrder(train.size(), t);
  const int total = static_cast<int>(order.size());
  const double decay_episodes = std::max(1.0, o.epsilon_decay_fraction * total);
  TrainProgress prog;
  prog.episodes_total = total;
  for (int e = 0; e < total; ++e) {
    const double frac = std::min(1.0, e / decay_episodes);
    const double eps = o.epsilon_start + (o.epsilon_end - o.epsilon_start) * frac;
    SCREENER_RETURN_IF_ERROR(RunEpisode(train[order[static_cast<std::size_t>(e)]].env, eps, t));
    if ((e + 1) % o.target_sync_episodes == 0) t->SyncTarget();
    if (progress && ((e + 1) % 10 == 0 || e + 1 == total)) {
      prog.episodes_done = e + 1;
      prog.episodes_per_second = (e + 1) / std::max(1e-9, t->Elapsed());
      std::tie(prog.mean_return, prog.accuracy) = t->RecentMeans();
      prog.epsilon = eps;
      progress(prog);
    }
  }
  t->rep.episodes = total;
  return Status::Ok();
}

// Stage 4: the report's closing figures.
void FinishReport(AgentTraining* t) {
  AgentTrainReport& rep = t->rep;
  rep.updates = t->trainer->updates();
  rep.seconds = t->Elapsed();
  if (!t->recent.empty()) std::tie(rep.final_mean_return, rep.final_accuracy) = t->RecentMeans();
  if (!t->recent_loss.empty()) {
    double sum = 0;
    for (double l : t->recent_loss) sum += l;
    rep.mean_loss_last = sum / t->recent_loss.size();
  }
}

}  // namespace

Result<QPolicy> TrainAgent(DialogueEnvironment* env, const std::vector<AgentParticipant>& train,
                           const DqnOptions& options, std::uint64_t seed,
                           const std::function<void(const TrainProgress&)>& progress,
                           AgentTrainReport* report) {
  SCREENER_RETURN_IF_ERROR(CheckTrainInputs(train, options));
  TorchThreadsScope threads(options.num_threads, options.backend == DqnBackend::kTorch
                                                     ? TorchThreadsScope::Libtorch::kOpen
                                                     : TorchThreadsScope::Libtorch::kIfOpen);
  const auto start = std::chrono::steady_clock::now();
  SCREENER_ASSIGN_OR_RETURN(
      std::unique_ptr<DqnTrainer> trainer,
      DqnTrainer::Create(env->state_dim(), env->num_actions(), options, DeriveSeed(seed, 1)));
  AgentTraining t{env,
                  options,
                  std::move(trainer),
                  Rng(DeriveSeed(seed, 2)),
                  ReplayBuffer(static_cast<std::size_t>(options.replay_capacity)),
                  AgentTrainReport{},
                  {},
                  {}};
  t.start = start;
  SCREENER_RETURN_IF_ERROR(FillFromCorpus(train, &t));
  SCREENER_RETURN_IF_ERROR(Pretrain(&t));
  SCREENER_RETURN_IF_ERROR(Explore(train, progress, &t));
  FinishReport(&t);
  if (report) *report = t.rep;
  return t.trainer->Export();
}

}  // namespace screener
