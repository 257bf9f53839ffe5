// The dialogue manager the agent is trained and evaluated in (the method's
// environment E): a participant's user simulator generates each response, the
// MCI scorer reads the moving average of responses, and the manager computes
// state, reward and the policy mask (docs/method.md, "Environment").
//
// An episode: Reset() asks the greeting (turn 0; it does not count towards
// the budget or tau) and the simulator's answer to it starts the moving
// average. Each Step(a) then asks question a (turn t = 1, 2, ...), appends
// the response, re-scores the average and updates tau. The episode ends when
// a is goodbye or t reaches max_turns.
//
// State (state_dim() = 2c + h + 3 floats, c = response dimension, h = the
// simulator's hidden width), in this order:
//   [0, c)          the response to the last question (turn 0: the greeting's)
//   [c, 2c)         the moving average of all responses so far, greeting included
//   [2c, 2c+h)      the participant's simulator summary (first-layer column)
//   2c+h            P(NL)  from the scorer on the moving average
//   2c+h+1          P(MCI)
//   2c+h+2          tau / max_turns (tau = turns t >= 1 at which max(P) >= threshold)
//
// Reward of a step: terminal: correct_reward if the scorer's label on the
// episode's average (P(MCI) >= 0.5 -> MCI) equals the participant's label,
// else wrong_reward; non-terminal: -(step_penalty + tau_penalty * tau), tau
// after this turn's update.
//
// Thread-safety: one environment per thread; the simulator and scorer it
// points at are shared read-only.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/agent/mci_scorer.h"
#include "models/agent/user_simulator.h"

namespace screener {

struct EnvironmentOptions {
  int max_turns = 35;                  // T: questions after the greeting
  double confidence_threshold = 0.65;  // tau counts turns with max(P) >= this
  double step_penalty = 10.0;
  double tau_penalty = 10.0;
  double correct_reward = 1000.0;
  double wrong_reward = -500.0;
  // The paper's policy mask: confirmation and clarification questions stay
  // masked until a question of a topical category has been asked.
  bool policy_mask = true;
  // Mask questions already asked in the episode (a deviation from the paper,
  // docs/method.md); the goodbye is never masked.
  bool no_repeat = true;
};

// Categories whose questions unlock confirmation and clarification.
bool IsTopicalCategory(Category c);
// Confirmation and clarification: masked until a topical question was asked.
bool IsGatedCategory(Category c);

struct StepResult {
  double reward = 0.0;
  bool terminal = false;
  bool correct = false;  // meaningful when terminal
};

// A participant as the environment sees it.
struct EnvParticipant {
  const UserSimulator* simulator = nullptr;
  std::vector<float> summary;  // simulator.hidden() floats
  int label = 0;               // 1 = MCI, 0 = NL
  // Optional: supplies a real response vector for question q (returns true)
  // instead of the simulator's; used by the real-responses evaluation.
  std::function<bool(std::size_t q, float* out)> real_response;
};

class DialogueEnvironment {
 public:
  // Errors (kInvalidArgument): options out of range, a scorer whose width is
  // not `dim`, a greeting index outside the catalogue.
  static Result<DialogueEnvironment> Create(const QuestionCatalogue& catalogue,
                                            const MciScorer& scorer, std::size_t dim,
                                            std::size_t hidden, std::size_t greeting,
                                            const EnvironmentOptions& options);

  std::size_t state_dim() const { return 2 * dim_ + hidden_ + 3; }
  std::size_t num_actions() const { return category_.size(); }
  const EnvironmentOptions& options() const { return options_; }
  std::size_t goodbye() const { return goodbye_; }
  std::size_t greeting() const { return greeting_; }

  // Starts an episode for `participant` (kept by pointer until the next
  // Reset or Begin) and asks the greeting, answered by the participant.
  void Reset(const EnvParticipant* participant);
  // Asks `action` (any index < num_actions(), masked or not: the caller owns
  // the policy), answered by the participant. Precondition: Reset() was
  // called and !done().
  StepResult Step(std::size_t action);

  // The same episode with answers pushed in by the caller (a live session):
  // Begin() starts it without asking anything; each Observe() records
  // `response` (dim floats, scaled) as the answer to `question`. The first
  // Observe() after Begin() is the opening turn (the greeting: no reward, no
  // tau); later ones are steps as in Step(). Reset/Step are Begin/Observe
  // with the participant's own answers. Precondition of Observe: Begin() was
  // called and !done().
  void Begin(const EnvParticipant* participant);
  StepResult Observe(std::size_t question, const float* response);

  const std::vector<float>& state() const { return state_; }
  // 1 where the action is allowed now.
  const std::vector<unsigned char>& mask() const { return mask_; }
  bool done() const { return done_; }
  int turn() const { return turn_; }  // questions asked after the greeting
  int tau() const { return tau_; }
  double p_mci() const { return p_mci_; }
  const std::vector<std::size_t>& asked() const { return asked_; }  // greeting first
  const std::vector<float>& average() const { return average_; }
  // P(MCI) after each turn, turn 0 (greeting) first.
  const std::vector<double>& p_history() const { return p_history_; }
  // The categories currently masked (policy mask; repeats not included).
  std::vector<Category> MaskedCategories() const;

 private:
  DialogueEnvironment() = default;
  const float* Draw(std::size_t q);  // the participant's answer to q
  void Record(std::size_t q, const float* response);
  StepResult Advance(std::size_t action);
  void RefreshState();
  void RefreshMask();

  const MciScorer* scorer_ = nullptr;
  EnvironmentOptions options_;
  std::size_t dim_ = 0, hidden_ = 0, greeting_ = 0, goodbye_ = 0;
  std::vector<Category> category_;

  const EnvParticipant* participant_ = nullptr;
  std::vector<float> last_, average_, sum_, state_, draw_;
  std::vector<unsigned char> mask_, asked_flag_;
  std::vector<std::size_t> asked_;
  std::vector<double> p_history_;
  std::size_t responses_ = 0;
  bool unlocked_ = false, done_ = true;
  int turn_ = 0, tau_ = 0;
  double p_mci_ = 0.5;
};

}  // namespace screener
