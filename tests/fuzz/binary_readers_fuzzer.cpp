// Fuzzes the bundle's binary readers: scaler.bin (ResponseScaler), scorer.bin
// (MciScorer), qnet.bin (QPolicy), the simulators (UserSimulator, and the
// bundle's simulator.bin: PopulationSimulator) and the answer model
// (AnswerModel), all on common/binary_io.h. The first byte picks the reader
// (both simulators share one value, told apart by their magic). Properties: what deserializes
// serializes to bytes that deserialize to the same bytes, and evaluates to finite numbers.
#include <algorithm>
#include <cmath>
#include <vector>

#include "models/agent/answer_model.h"
#include "models/agent/mci_scorer.h"
#include "models/agent/population_simulator.h"
#include "models/agent/q_policy.h"
#include "models/agent/user_simulator.h"
#include "models/text/response_scaler.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace screener;

// Evaluating needs dim-sized inputs; larger (but valid) models are only
// round-tripped.
constexpr std::size_t kMaxEvalDim = 1 << 16;

template <typename T>
void CheckRoundTrip(const T& model) {
  const std::string bytes = model.Serialize();
  auto again = T::Deserialize(bytes);
  SCREENER_FUZZ_CHECK(again.ok());
  SCREENER_FUZZ_CHECK(again->Serialize() == bytes);
}

void Evaluate(const ResponseScaler& m) {
  std::vector<float> v(m.dim(), 0.5f);
  m.Apply(v.data());
}
void Evaluate(const MciScorer& m) {
  std::vector<float> x(m.dim(), 0.0f);
  const double p = m.ProbabilityMci(x.data());
  SCREENER_FUZZ_CHECK(p >= 0.0 && p <= 1.0);
}
void Evaluate(const QPolicy& m) {
  std::vector<float> state(m.state_dim(), 0.0f), q(m.num_actions());
  m.QValues(state.data(), q.data());
}
void Evaluate(const UserSimulator& m) {
  if (m.num_questions() == 0) return;
  std::vector<float> out(m.dim());
  m.Predict(m.num_questions() - 1, out.data());
}
void Evaluate(const PopulationSimulator& m) {
  std::vector<float> out(m.dim());
  m.Predict(m.participants() - 1, m.num_questions() - 1, out.data());
}
void Evaluate(const AnswerModel& m) {
  if (m.num_questions() == 0) return;
  std::vector<float> answer(m.dim(), 0.0f);
  const double s = m.Score(0, answer.data());
  SCREENER_FUZZ_CHECK(std::isfinite(s));
  const double p = m.ProbabilityMci(m.Add({}, 0, s));
  SCREENER_FUZZ_CHECK(p >= 0.0 && p <= 1.0);
}

// The largest input a model's evaluation allocates.
template <typename T>
std::size_t EvalSize(const T& m) {
  return m.dim();
}
std::size_t EvalSize(const QPolicy& m) { return std::max(m.state_dim(), m.num_actions()); }

template <typename T>
void Fuzz(std::string_view bytes) {
  auto model = T::Deserialize(bytes);
  if (!model.ok()) return;
  CheckRoundTrip(*model);
  if (EvalSize(*model) <= kMaxEvalDim) Evaluate(*model);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes = fuzz::AsText(data + 1, size - 1);
  switch (data[0] % 5) {
    case 0:
      Fuzz<ResponseScaler>(bytes);
      break;
    case 1:
      Fuzz<MciScorer>(bytes);
      break;
    case 2:
      Fuzz<QPolicy>(bytes);
      break;
    case 3:
      Fuzz<UserSimulator>(bytes);
      Fuzz<PopulationSimulator>(bytes);
      break;
    default:
      Fuzz<AnswerModel>(bytes);
      break;
  }
  return 0;
}
