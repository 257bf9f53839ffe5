#include "models/trainer/population_simulator_fit.h"

#include <utility>
#include <vector>

namespace screener {
namespace {

struct ScoredAnswer {
  std::size_t participant = 0, question = 0, row = 0;
};

Result<std::vector<ScoredAnswer>> CollectAnswers(const EncodedCorpus& corpus,
                                                 std::size_t num_questions) {
  std::vector<ScoredAnswer> out;
  for (std::size_t p = 0; p < corpus.participants.size(); ++p)
    for (const EncodedConversation& c : corpus.participants[p].conversations)
      for (const EncodedTurn& t : c.turns) {
        if (!t.answered) continue;
        if (t.question >= num_questions)
          return Status::InvalidArgument(
              "population simulator: question index " + std::to_string(t.question) + " in " + c.id +
              " is outside a catalogue of " + std::to_string(num_questions));
        out.push_back({p, t.question, t.row});
      }
  if (out.empty()) return Status::InvalidArgument("population simulator: no answered turn");
  return out;
}

// Stage 1: class_mean[c][q], shrunk towards class c's mean over all questions.
void FitClassMeans(const EncodedCorpus& corpus, const std::vector<ScoredAnswer>& answers,
                   double prior, PopulationSimulator::Parameters* p) {
  const std::size_t d = p->dim, nq = p->num_questions;
  for (int c = 0; c < 2; ++c) {
    std::vector<double> all(d, 0.0), sum(nq * d, 0.0), n(nq, 0.0);
    double total = 0.0;
    for (const ScoredAnswer& a : answers) {
      if (corpus.participants[a.participant].label != c) continue;
      const float* v = corpus.vector(a.row);
      for (std::size_t j = 0; j < d; ++j) {
        all[j] += v[j];
        sum[a.question * d + j] += v[j];
      }
      n[a.question] += 1.0;
      total += 1.0;
    }
    std::vector<float>& mean = p->class_mean[c];
    mean.assign(nq * d, 0.0f);
    for (std::size_t q = 0; q < nq; ++q)
      for (std::size_t j = 0; j < d; ++j) {
        const double overall = total > 0 ? all[j] / total : 0.0;
        mean[q * d + j] = static_cast<float>((sum[q * d + j] + prior * overall) / (n[q] + prior));
      }
  }
}

// Stage 2: each participant's mean deviation from their class's means,
// shrunk towards 0.
void FitOffsets(const EncodedCorpus& corpus, const std::vector<ScoredAnswer>& answers, double prior,
                PopulationSimulator::Parameters* p) {
  const std::size_t d = p->dim, n = corpus.participants.size();
  std::vector<double> sum(n * d, 0.0);
  p->answers.assign(n, 0);
  for (const ScoredAnswer& a : answers) {
    const float* v = corpus.vector(a.row);
    const float* m = p->class_mean[p->label[a.participant]].data() + a.question * d;
    for (std::size_t j = 0; j < d; ++j) sum[a.participant * d + j] += v[j] - m[j];
    ++p->answers[a.participant];
  }
  p->offsets.assign(n * d, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < d; ++j)
      p->offsets[i * d + j] = static_cast<float>(sum[i * d + j] / (p->answers[i] + prior));
}

PopulationSimulatorFit Measure(const EncodedCorpus& corpus,
                               const std::vector<ScoredAnswer>& answers,
                               const PopulationSimulator& model) {
  const std::size_t d = model.dim();
  std::vector<double> mean(d, 0.0);
  for (const ScoredAnswer& a : answers)
    for (std::size_t j = 0; j < d; ++j) mean[j] += corpus.vector(a.row)[j] / answers.size();
  PopulationSimulatorFit f;
  std::vector<float> out(d);
  for (const ScoredAnswer& a : answers) {
    model.Predict(a.participant, a.question, out.data());
    const float* v = corpus.vector(a.row);
    for (std::size_t j = 0; j < d; ++j) {
      f.train_mse += (v[j] - out[j]) * (v[j] - out[j]);
      f.baseline_mse += (v[j] - mean[j]) * (v[j] - mean[j]);
    }
  }
  const double cells = static_cast<double>(answers.size() * d);
  f.train_mse /= cells;
  f.baseline_mse /= cells;
  return f;
}

}  // namespace

Result<PopulationSimulator> FitPopulationSimulator(const EncodedCorpus& corpus,
                                                   std::size_t num_questions,
                                                   const PopulationSimulatorOptions& options,
                                                   PopulationSimulatorFit* fit) {
  SCREENER_ASSIGN_OR_RETURN(std::vector<ScoredAnswer> answers,
                            CollectAnswers(corpus, num_questions));
  PopulationSimulator::Parameters p;
  p.dim = corpus.dim;
  p.num_questions = num_questions;
  for (const EncodedParticipant& ep : corpus.participants) p.label.push_back(ep.label != 0 ? 1 : 0);
  FitClassMeans(corpus, answers, options.question_prior, &p);
  FitOffsets(corpus, answers, options.person_prior, &p);
  SCREENER_ASSIGN_OR_RETURN(PopulationSimulator model, PopulationSimulator::Create(std::move(p)));
  if (fit) *fit = Measure(corpus, answers, model);
  return model;
}

}  // namespace screener
