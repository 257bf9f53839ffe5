// The bundle's respondent for simulated sessions: one population-level model
// of answers, with what each training participant adds kept to one vector
// (docs/method.md, "Simulated sessions"). It replaces the paper's network
// per participant in bundles (1.36 MB each); `evaluate --protocol paper`
// still trains those.
//
// In the scaled response space, participant p of class c answers question q
// with
//
//   answer(p, q) = class_mean[c][q] + offset[p]
//
// class_mean[c][q] is how the training participants of class c answered q
// (shrunk towards that class's mean over every question when q has few
// answers), offset[p] is p's mean deviation from it over their answers
// (shrunk towards 0 when they gave few). A participant costs dim() floats
// (280 bytes for the lexical encoder), so simulated sessions answer any
// catalogue question, also one the participant never answered, from the
// class and the person's own way of answering, never from an untrained
// network's prior. Fitting: models/trainer/population_simulator_fit.h.
//
// Thread-safety: immutable after construction; Predict is safe to call
// concurrently.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

class PopulationSimulator {
 public:
  struct Parameters {
    std::size_t dim = 0, num_questions = 0;
    // num_questions x dim per class (0 = NL, 1 = MCI), row-major.
    std::array<std::vector<float>, 2> class_mean;
    std::vector<int> label;      // per participant: 0 or 1
    std::vector<int> answers;    // per participant: answers the offset rests on
    std::vector<float> offsets;  // participants x dim, row-major
  };

  // Errors (kInvalidArgument): sizes that disagree, a label other than 0/1,
  // a negative answer count, a non-finite value, no participant.
  static Result<PopulationSimulator> Create(Parameters parameters);

  std::size_t dim() const { return p_.dim; }
  std::size_t num_questions() const { return p_.num_questions; }
  std::size_t participants() const { return p_.label.size(); }
  int label(std::size_t participant) const { return p_.label[participant]; }
  int answers(std::size_t participant) const { return p_.answers[participant]; }
  const Parameters& parameters() const { return p_; }

  // Writes participant's simulated answer to `question` (dim() floats) to
  // `out`. Preconditions: participant < participants(), question <
  // num_questions().
  void Predict(std::size_t participant, std::size_t question, float* out) const;

  // A self-describing binary form (magic SCRPOPS1; for bundles) and its
  // inverse (kCorruption for truncated or inconsistent bytes).
  std::string Serialize() const;
  static Result<PopulationSimulator> Deserialize(std::string_view bytes);

 private:
  explicit PopulationSimulator(Parameters p) : p_(std::move(p)) {}
  Parameters p_;
};

}  // namespace screener
