// DQN trainer: libtorch for learning; acting goes through MlpForward (Eigen).
#include "models/trainer/dqn.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <tuple>

#include "models/learn/fused_adam.h"
#include "models/learn/torch_threads.h"
#include "models/learn/torch_util.h"

namespace screener {
namespace {

struct QNetImpl : torch::nn::Module {
  QNetImpl(std::int64_t in, std::int64_t h, std::int64_t out, bool relu_out)
      : l1(register_module("l1", torch::nn::Linear(in, h))),
        l2(register_module("l2", torch::nn::Linear(h, h))),
        l3(register_module("l3", torch::nn::Linear(h, out))),
        relu_out(relu_out) {}

  void Initialize(at::Generator gen) { InitializeUniform({&l1, &l2, &l3}, gen); }

  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor y = l3->forward(torch::relu(l2->forward(torch::relu(l1->forward(x)))));
    return relu_out ? torch::relu(y) : y;
  }

  void Plain(const float* x, float* y) const {
    MlpForward(
        l1->weight.data_ptr<float>(), l1->bias.data_ptr<float>(), l2->weight.data_ptr<float>(),
        l2->bias.data_ptr<float>(), l3->weight.data_ptr<float>(), l3->bias.data_ptr<float>(),
        static_cast<std::size_t>(l1->weight.size(1)), static_cast<std::size_t>(l1->weight.size(0)),
        static_cast<std::size_t>(l3->weight.size(0)), relu_out, x, y);
  }

  torch::nn::Linear l1{nullptr}, l2{nullptr}, l3{nullptr};
  bool relu_out;
};
TORCH_MODULE(QNet);

// The transitions of one update as tensors (one row per sampled transition).
struct Minibatch {
  torch::Tensor state, next_state;
  torch::Tensor next_mask;  // 1 where the action is allowed in next_state
  torch::Tensor action;     // int64, one column
  torch::Tensor reward;     // scaled by options.reward_scale
  torch::Tensor terminal;   // 1 for the last transition of an episode
};

// Copies transitions `idx` of `buffer` into a Minibatch.
Minibatch GatherMinibatch(const ReplayBuffer& buffer, const std::vector<std::size_t>& idx,
                          std::size_t state_dim, std::size_t num_actions,
                          const DqnOptions& options) {
  const auto b = static_cast<std::int64_t>(options.batch_size);
  const auto sd = static_cast<std::int64_t>(state_dim);
  const auto na = static_cast<std::int64_t>(num_actions);
  Minibatch mb{torch::empty({b, sd}), torch::empty({b, sd}),
               torch::empty({b, na}), torch::empty({b, 1}, torch::kInt64),
               torch::empty({b}),     torch::empty({b})};
  float* sp = mb.state.data_ptr<float>();
  float* s2p = mb.next_state.data_ptr<float>();
  float* mp = mb.next_mask.data_ptr<float>();
  auto* ap = mb.action.data_ptr<std::int64_t>();
  float* rp = mb.reward.data_ptr<float>();
  float* tp = mb.terminal.data_ptr<float>();
  for (std::int64_t k = 0; k < b; ++k) {
    const Transition& t = buffer.at(idx[static_cast<std::size_t>(k)]);
    std::memcpy(sp + k * sd, t.state.data(), state_dim * sizeof(float));
    std::memcpy(s2p + k * sd, t.next_state.data(), state_dim * sizeof(float));
    for (std::int64_t a = 0; a < na; ++a) mp[k * na + a] = t.next_mask[a] ? 1.0f : 0.0f;
    ap[k] = static_cast<std::int64_t>(t.action);
    rp[k] = static_cast<float>(t.reward * options.reward_scale);
    tp[k] = t.terminal ? 1.0f : 0.0f;
  }
  return mb;
}

// The TD targets r + gamma * max over allowed a' of q2(s', a'), or r alone for
// terminal transitions; `q2` is the target network's output on next_state.
torch::Tensor TdTargets(const torch::Tensor& q2, const Minibatch& mb, const DqnOptions& options) {
  torch::Tensor best;
  if (options.masking == MaskingMode::kAdditive) {
    best = std::get<0>(
        q2.masked_fill(mb.next_mask == 0, -std::numeric_limits<float>::infinity()).max(1));
  } else {
    best = std::get<0>((q2 * mb.next_mask).max(1));
  }
  best = torch::where(mb.terminal > 0, torch::zeros_like(best), best);
  return mb.reward + static_cast<float>(options.gamma) * best;
}

}  // namespace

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

struct DqnTrainer::Impl {
  DqnOptions options;
  std::size_t state_dim = 0, num_actions = 0;
  QNet online{nullptr}, target{nullptr};
  std::unique_ptr<FusedAdam> adam;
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
    const bool relu_out = options.masking == MaskingMode::kMultiplicative;
    impl->online = QNet(static_cast<std::int64_t>(state_dim), options.hidden,
                        static_cast<std::int64_t>(num_actions), relu_out);
    impl->target = QNet(static_cast<std::int64_t>(state_dim), options.hidden,
                        static_cast<std::int64_t>(num_actions), relu_out);
    at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
    impl->online->Initialize(gen);
    impl->adam = std::make_unique<FusedAdam>(impl->online->parameters(), options.learning_rate);
    impl->q.resize(num_actions);
    std::unique_ptr<DqnTrainer> t(new DqnTrainer(std::move(impl)));
    t->SyncTarget();
    return t;
  } catch (const std::exception& e) {
    return Status::Internal(std::string("DQN: libtorch failed: ") + e.what());
  }
}

void DqnTrainer::OnlineQ(const float* state, float* q) const { impl_->online->Plain(state, q); }
void DqnTrainer::TargetQ(const float* state, float* q) const { impl_->target->Plain(state, q); }
std::uint64_t DqnTrainer::updates() const { return impl_->updates; }

void DqnTrainer::SyncTarget() {
  torch::NoGradGuard no_grad;
  auto src = impl_->online->parameters();
  auto dst = impl_->target->parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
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
  try {
    const Minibatch mb = GatherMinibatch(buffer, idx, m.state_dim, m.num_actions, m.options);
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      y = TdTargets(m.target->forward(mb.next_state), mb, m.options);
    }
    torch::Tensor q = m.online->forward(mb.state).gather(1, mb.action).squeeze(1);
    torch::Tensor loss = m.options.huber ? torch::smooth_l1_loss(q, y) : torch::mse_loss(q, y);
    const double value = loss.item<double>();
    if (!std::isfinite(value)) return Status::Internal("DQN: loss became non-finite");
    m.adam->ZeroGrad();
    loss.backward();
    {
      torch::NoGradGuard no_grad;
      m.adam->Step();
    }
    ++m.updates;
    return value;
  } catch (const std::exception& e) {
    return Status::Internal(std::string("DQN: libtorch failed: ") + e.what());
  }
}

QPolicy DqnTrainer::Export() const {
  QPolicy::Weights w;
  w.state_dim = impl_->state_dim;
  w.num_actions = impl_->num_actions;
  w.hidden = static_cast<std::size_t>(impl_->options.hidden);
  w.masking = impl_->options.masking;
  w.reward_scale = impl_->options.reward_scale;
  const QNet& net = impl_->online;
  w.w1 = ToVector(net->l1->weight);
  w.b1 = ToVector(net->l1->bias);
  w.w2 = ToVector(net->l2->weight);
  w.b2 = ToVector(net->l2->bias);
  w.w3 = ToVector(net->l3->weight);
  w.b3 = ToVector(net->l3->bias);
  // The weights come from a finite, well-shaped network.
  return std::move(QPolicy::FromWeights(std::move(w))).value();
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
  TorchThreadsScope threads(options.num_threads);
  const auto start = std::chrono::steady_clock::now();
  SCREENER_ASSIGN_OR_RETURN(
      std::unique_ptr<DqnTrainer> trainer,
      DqnTrainer::Create(env->state_dim(), env->num_actions(), options, DeriveSeed(seed, 1)));
  AgentTraining t{env, options, std::move(trainer), Rng(DeriveSeed(seed, 2)),
                  ReplayBuffer(static_cast<std::size_t>(options.replay_capacity))};
  t.start = start;
  SCREENER_RETURN_IF_ERROR(FillFromCorpus(train, &t));
  SCREENER_RETURN_IF_ERROR(Pretrain(&t));
  SCREENER_RETURN_IF_ERROR(Explore(train, progress, &t));
  FinishReport(&t);
  if (report) *report = t.rep;
  return t.trainer->Export();
}

}  // namespace screener
