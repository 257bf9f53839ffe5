#include "models/agent/population_simulator.h"

#include <cmath>
#include <cstdint>

#include "common/binary_io.h"

namespace screener {
namespace {

constexpr std::string_view kPopulationMagic = "SCRPOPS1";

bool AllFinite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

Result<PopulationSimulator> PopulationSimulator::Create(Parameters p) {
  const std::size_t n = p.label.size();
  if (p.dim == 0 || p.num_questions == 0)
    return Status::InvalidArgument(
        "population simulator: dimension and question count must be > 0");
  if (n == 0) return Status::InvalidArgument("population simulator: no participant");
  for (const std::vector<float>& m : p.class_mean)
    if (m.size() != p.num_questions * p.dim)
      return Status::InvalidArgument("population simulator: class means have " +
                                     std::to_string(m.size()) + " values, expected " +
                                     std::to_string(p.num_questions * p.dim));
  if (p.answers.size() != n || p.offsets.size() != n * p.dim)
    return Status::InvalidArgument("population simulator: " + std::to_string(n) + " labels but " +
                                   std::to_string(p.answers.size()) + " answer counts and " +
                                   std::to_string(p.offsets.size()) + " offset values (dimension " +
                                   std::to_string(p.dim) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    if (p.label[i] != 0 && p.label[i] != 1)
      return Status::InvalidArgument("population simulator: participant " + std::to_string(i) +
                                     " has label " + std::to_string(p.label[i]));
    if (p.answers[i] < 0)
      return Status::InvalidArgument("population simulator: participant " + std::to_string(i) +
                                     " has a negative answer count");
  }
  if (!AllFinite(p.class_mean[0]) || !AllFinite(p.class_mean[1]) || !AllFinite(p.offsets))
    return Status::InvalidArgument("population simulator: non-finite value");
  return PopulationSimulator(std::move(p));
}

void PopulationSimulator::Predict(std::size_t participant, std::size_t question, float* out) const {
  const float* mean = p_.class_mean[p_.label[participant]].data() + question * p_.dim;
  const float* offset = p_.offsets.data() + participant * p_.dim;
  for (std::size_t j = 0; j < p_.dim; ++j) out[j] = mean[j] + offset[j];
}

std::string PopulationSimulator::Serialize() const {
  binary_io::Writer w(kPopulationMagic);
  w.U64(p_.dim);
  w.U64(p_.num_questions);
  w.Array(p_.class_mean[0]);
  w.Array(p_.class_mean[1]);
  w.Array(p_.label);
  w.Array(p_.answers);
  w.Array(p_.offsets);
  return w.Take();
}

Result<PopulationSimulator> PopulationSimulator::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kPopulationMagic);
  Parameters p;
  std::uint64_t dim = 0, questions = 0;
  if (!r.ok() || !r.U64(&dim) || !r.U64(&questions) || !r.Array(&p.class_mean[0]) ||
      !r.Array(&p.class_mean[1]) || !r.Array(&p.label) || !r.Array(&p.answers) ||
      !r.Array(&p.offsets) || !r.at_end() || dim > (1u << 20) || questions > (1u << 20))
    return Status::Corruption("population simulator: truncated or not a population simulator file");
  p.dim = dim;
  p.num_questions = questions;
  auto s = Create(std::move(p));
  if (!s.ok()) return Status::Corruption(s.status().message());
  return s;
}

}  // namespace screener
