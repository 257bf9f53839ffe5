#include "models/tools/lab_live.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <unordered_map>

#include "common/corpus.h"
#include "common/random.h"
#include "models/cohort/synthetic_cohort.h"
#include "models/cohort/synthetic_panel.h"

namespace screener {
namespace {

struct Person {
  const SyntheticPanel* panel;
  std::string id;
  int label;
};

// A split's held-out cohort participants followed by its fresh ones.
class GeneratorRespondent : public Respondent {
 public:
  GeneratorRespondent(const QuestionCatalogue* catalogue,
                      std::shared_ptr<const SyntheticPanel> cohort,
                      std::optional<SyntheticPanel> fresh)
      : catalogue_(catalogue), cohort_(std::move(cohort)), fresh_(std::move(fresh)) {}

  Status AddPerson(const SyntheticPanel* panel, const std::string& id) {
    SCREENER_ASSIGN_OR_RETURN(Label label, panel->LabelOf(id));
    people_.push_back({panel, id, label == Label::kMCI ? 1 : 0});
    return Status::Ok();
  }
  Status AddAll(const std::vector<std::string>& test_ids) {
    for (const std::string& id : test_ids) SCREENER_RETURN_IF_ERROR(AddPerson(cohort_.get(), id));
    if (!fresh_) return Status::Ok();
    for (const std::string& id : fresh_->ids()) SCREENER_RETURN_IF_ERROR(AddPerson(&*fresh_, id));
    return Status::Ok();
  }

  std::size_t size() const override { return people_.size(); }
  const std::string& id(std::size_t i) const override { return people_[i].id; }
  int label(std::size_t i) const override { return people_[i].label; }
  bool Askable(std::size_t, std::size_t question, int) const override {
    return question < catalogue_->size();
  }
  Result<RespondentAnswer> Answer(std::size_t i, std::size_t question, int turn,
                                  int) const override {
    SCREENER_ASSIGN_OR_RETURN(
        SyntheticReply reply,
        people_[i].panel->Answer(people_[i].id, catalogue_->question(question).id, turn));
    RespondentAnswer a;
    a.text = std::move(reply.answer);
    return a;
  }

 private:
  const QuestionCatalogue* catalogue_;
  std::shared_ptr<const SyntheticPanel> cohort_;
  std::optional<SyntheticPanel> fresh_;
  std::vector<Person> people_;
};

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t t = i; t <= j; ++t) rank[order[t]] = (i + j) / 2.0 + 1;
    i = j + 1;
  }
  return rank;
}

}  // namespace

std::string GeneratorTruthPath(const std::string& corpus_dir, const std::string& truth) {
  if (!truth.empty()) return truth;
  const std::filesystem::path p = std::filesystem::path(corpus_dir) / "truth.json";
  return std::filesystem::exists(p) ? p.string() : "";
}

double SpearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return 0.0;
  const std::vector<double> ra = Ranks(a), rb = Ranks(b);
  const double n = static_cast<double>(a.size()), mean = (n + 1) / 2;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

Result<LiveRespondent> MakeLiveRespondent(const std::string& path,
                                          const QuestionCatalogue& catalogue,
                                          const LiveRespondentOptions& options) {
  if (path.empty())
    return Status::NotFound(
        "the live protocol needs the generator's truth.json (--truth, or truth.json in the "
        "corpus directory); for real transcripts use --protocol restricted");
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  auto synth = SynthOptionsFromTruth(text);
  if (!synth.ok()) return synth.status().WithContext(path);
  if (options.fresh_per_split < 0 || options.fresh_seed == synth->seed)
    return Status::InvalidArgument(
        "live respondent: fresh people need a count >= 0 and a seed other than the corpus's");
  SCREENER_ASSIGN_OR_RETURN(SyntheticPanel cohort, SyntheticPanel::FromCohort(catalogue, *synth));
  auto shared = std::make_shared<const SyntheticPanel>(std::move(cohort));
  LiveRespondent live;
  live.yield_profile = std::string(YieldProfileName(synth->yield_profile));
  live.question_weights = shared->QuestionWeights();
  live.description = "generator (" + live.yield_profile + " profile): held-out participants + " +
                     std::to_string(options.fresh_per_split) + " fresh per split";
  const SynthOptions so = *synth;
  const QuestionCatalogue* cat = &catalogue;
  live.factory = [shared, so, cat, options](
                     std::size_t split,
                     const std::vector<std::string>& ids) -> Result<std::unique_ptr<Respondent>> {
    std::optional<SyntheticPanel> fresh;
    if (options.fresh_per_split > 0) {
      SCREENER_ASSIGN_OR_RETURN(
          fresh, SyntheticPanel::Fresh(*cat, so, DeriveSeed(options.fresh_seed, split),
                                       options.fresh_per_split));
    }
    auto r = std::make_unique<GeneratorRespondent>(cat, shared, std::move(fresh));
    SCREENER_RETURN_IF_ERROR(r->AddAll(ids));
    return std::unique_ptr<Respondent>(std::move(r));
  };
  return live;
}

}  // namespace screener
