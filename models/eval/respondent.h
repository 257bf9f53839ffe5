// Who answers a question during an evaluation (issue 11, part 1;
// docs/method.md, "Evaluation protocols").
//
// A Respondent stands for one split's test people. A policy may ask person
// i question q when Askable(i, q, occurrence) holds (occurrence = how many
// times q was already asked in this interview); Answer() gives the text or
// the scaled response vector of that answer. Protocols:
//
//   paper       SimulatorRespondent: each person's own user simulator (the
//               method's protocol; it flatters every policy, because a
//               simulator trained on a person's conversations answers close
//               to that person's mean answer);
//   restricted  CorpusRespondent: the person's real answers; only questions
//               they really answered are askable, and the n-th time a
//               question is asked it takes their n-th real answer to it;
//   live        a generator answers any question afresh (models/tools, over
//               the synthetic cohort generator; nothing that learns links it).
//
// Labels are read only by the evaluation's scoring, never by a policy.
//
// Thread-safety: respondents are immutable after construction; every method
// is const and safe to call concurrently. Ownership: the corpus respondents
// borrow the EncodedCorpus (and simulators), which must outlive them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "models/agent/user_simulator.h"
#include "models/learn/response_space.h"

namespace screener {

// An answer: text to encode, or (text empty, vector non-empty) a vector in
// the corpus's scaled response space.
struct RespondentAnswer {
  std::string text;
  std::vector<float> vector;
};

class Respondent {
 public:
  virtual ~Respondent() = default;
  virtual std::size_t size() const = 0;
  virtual const std::string& id(std::size_t i) const = 0;
  virtual int label(std::size_t i) const = 0;  // 1 = MCI, 0 = NL
  // Whether person i can answer question q asked for the (occurrence+1)-th time.
  virtual bool Askable(std::size_t i, std::size_t question, int occurrence) const = 0;
  // The answer at `turn` (0 = the opening). Precondition: Askable(...).
  // Errors: whatever the source reports (e.g. the generator's kNotFound).
  virtual Result<RespondentAnswer> Answer(std::size_t i, std::size_t question, int turn,
                                          int occurrence) const = 0;
  // The interviewer's real order of questions for person i (their first
  // conversation, its opening first); empty when there is none (the corpus
  // policy then asks nothing after the opening).
  virtual std::vector<std::size_t> CorpusOrder(std::size_t i) const;
};

// Builds a split's respondent from the split's index and its test people
// (participant ids of the corpus).
using RespondentFactory = std::function<Result<std::unique_ptr<Respondent>>(
    std::size_t split_index, const std::vector<std::string>& test_ids)>;

// The real answers of `people` (indices into `corpus`). With
// `answer_order_seed`, each person's answers to each question are taken in an
// order shuffled by that seed instead of the interview's order: another draw
// of the same person's answers, for training-side paths
// (policy_selection.h); a person's answers to one question are
// exchangeable there.
class CorpusRespondent : public Respondent {
 public:
  CorpusRespondent(const EncodedCorpus* corpus, std::vector<std::size_t> people,
                   std::size_t num_questions,
                   std::optional<std::uint64_t> answer_order_seed = std::nullopt);
  std::size_t size() const override { return people_.size(); }
  const std::string& id(std::size_t i) const override;
  int label(std::size_t i) const override;
  bool Askable(std::size_t i, std::size_t question, int occurrence) const override;
  Result<RespondentAnswer> Answer(std::size_t i, std::size_t question, int turn,
                                  int occurrence) const override;
  std::vector<std::size_t> CorpusOrder(std::size_t i) const override;

 private:
  const EncodedCorpus* corpus_;
  std::vector<std::size_t> people_;
  // Per person, per question: the rows of their real answers, in order.
  std::vector<std::vector<std::vector<std::size_t>>> rows_;
};

// Each person's own simulator (`simulators[p]` for corpus index p; every
// test person must have one). Every question is askable.
class SimulatorRespondent : public Respondent {
 public:
  SimulatorRespondent(const EncodedCorpus* corpus,
                      const std::vector<std::optional<UserSimulator>>* simulators,
                      std::vector<std::size_t> people);
  std::size_t size() const override { return people_.size(); }
  const std::string& id(std::size_t i) const override;
  int label(std::size_t i) const override;
  bool Askable(std::size_t i, std::size_t question, int occurrence) const override;
  Result<RespondentAnswer> Answer(std::size_t i, std::size_t question, int turn,
                                  int occurrence) const override;

 private:
  const EncodedCorpus* corpus_;
  const std::vector<std::optional<UserSimulator>>* simulators_;
  std::vector<std::size_t> people_;
};

}  // namespace screener
