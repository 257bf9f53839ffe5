#include "models/eval/respondent.h"

#include <utility>

#include "common/random.h"

namespace screener {

std::vector<std::size_t> Respondent::CorpusOrder(std::size_t) const { return {}; }

// ------------------------------------------------------------ corpus
CorpusRespondent::CorpusRespondent(const EncodedCorpus* corpus, std::vector<std::size_t> people,
                                   std::size_t num_questions,
                                   std::optional<std::uint64_t> answer_order_seed)
    : corpus_(corpus), people_(std::move(people)) {
  for (const std::size_t person : people_) {
    std::vector<std::vector<std::size_t>> rows(num_questions);
    for (const EncodedConversation& c : corpus_->participants[person].conversations)
      for (const EncodedTurn& t : c.turns)
        if (t.answered && t.question < num_questions) rows[t.question].push_back(t.row);
    if (answer_order_seed) {
      Rng rng(DeriveSeed(*answer_order_seed, person));
      for (std::vector<std::size_t>& r : rows) rng.Shuffle(&r);
    }
    rows_.push_back(std::move(rows));
  }
}

const std::string& CorpusRespondent::id(std::size_t i) const {
  return corpus_->participants[people_[i]].id;
}

int CorpusRespondent::label(std::size_t i) const { return corpus_->participants[people_[i]].label; }

bool CorpusRespondent::Askable(std::size_t i, std::size_t question, int occurrence) const {
  return question < rows_[i].size() && occurrence >= 0 &&
         static_cast<std::size_t>(occurrence) < rows_[i][question].size();
}

Result<RespondentAnswer> CorpusRespondent::Answer(std::size_t i, std::size_t question, int,
                                                  int occurrence) const {
  if (!Askable(i, question, occurrence))
    return Status::InvalidArgument("corpus respondent: " + id(i) + " has no answer " +
                                   std::to_string(occurrence + 1) + " to question " +
                                   std::to_string(question));
  const float* v = corpus_->vector(rows_[i][question][static_cast<std::size_t>(occurrence)]);
  RespondentAnswer a;
  a.vector.assign(v, v + corpus_->dim);
  return a;
}

std::vector<std::size_t> CorpusRespondent::CorpusOrder(std::size_t i) const {
  const auto& convs = corpus_->participants[people_[i]].conversations;
  std::vector<std::size_t> order;
  if (convs.empty()) return order;
  for (const EncodedTurn& t : convs.front().turns) order.push_back(t.question);
  return order;
}

// ------------------------------------------------------------ simulator
SimulatorRespondent::SimulatorRespondent(
    const EncodedCorpus* corpus, const std::vector<std::optional<UserSimulator>>* simulators,
    std::vector<std::size_t> people)
    : corpus_(corpus), simulators_(simulators), people_(std::move(people)) {}

const std::string& SimulatorRespondent::id(std::size_t i) const {
  return corpus_->participants[people_[i]].id;
}

int SimulatorRespondent::label(std::size_t i) const {
  return corpus_->participants[people_[i]].label;
}

bool SimulatorRespondent::Askable(std::size_t i, std::size_t, int) const {
  return (*simulators_)[people_[i]].has_value();
}

Result<RespondentAnswer> SimulatorRespondent::Answer(std::size_t i, std::size_t question, int,
                                                     int) const {
  const std::optional<UserSimulator>& sim = (*simulators_)[people_[i]];
  if (!sim) return Status::FailedPrecondition("simulator respondent: no simulator for " + id(i));
  RespondentAnswer a;
  a.vector.resize(corpus_->dim);
  sim->Predict(question, a.vector.data());
  return a;
}

}  // namespace screener
