#include "models/eval/bundle_eval.h"

#include <algorithm>
#include <chrono>

#include "common/random.h"
#include "models/eval/screening_eval.h"
#include "models/eval/screening_interview.h"
#include "models/eval/screening_summary.h"
#include "models/learn/versions.h"

namespace screener {
namespace {

// `corpus` re-expressed in `target`'s scaled space (it was scaled with its
// own scaler, fitted on its own answers).
void Rescale(const ResponseScaler& target, EncodedCorpus* corpus) {
  const ResponseScaler& own = corpus->scaler;
  for (std::size_t r = 0; r * corpus->dim < corpus->vectors.size(); ++r) {
    float* v = corpus->vectors.data() + r * corpus->dim;
    for (std::size_t j = 0; j < corpus->dim; ++j)
      v[j] = static_cast<float>(v[j] * own.sd()[j] + own.mean()[j]);
    target.Apply(v);
  }
  corpus->scaler = target;
}

SplitModels BundleModels(const Bundle& bundle) {
  SplitModels m{*bundle.answer_model,
                StopRuleFit{},
                bundle.policy,
                0.0,
                bundle.agent_horizon,
                std::nullopt,
                {}};
  m.stop.rule = bundle.stop_rule;
  int mci = 0;
  for (const BundleParticipant& p : bundle.participants) mci += p.label;
  m.base_rate = bundle.participants.empty()
                    ? 0.5
                    : static_cast<double>(mci) / static_cast<double>(bundle.participants.size());
  return m;
}

Result<std::vector<int>> CappedKs(const std::vector<int>& ks, int budget) {
  std::vector<int> out;
  for (int k : ks)
    if (k >= 1 && k <= budget) out.push_back(k);
  if (out.empty())
    return Status::InvalidArgument("evaluate --bundle: no k in 1.." + std::to_string(budget) +
                                   " (the bundle's budget)");
  return out;
}

Status CheckLabels(const EncodedCorpus& corpus) {
  int mci = 0;
  for (const EncodedParticipant& p : corpus.participants) mci += p.label;
  if (mci == 0 || mci == static_cast<int>(corpus.participants.size()))
    return Status::InvalidArgument(
        "evaluate --bundle: the corpus needs participants of both labels");
  return Status::Ok();
}

ScreeningEvaluation Provenance(const Bundle& bundle, const Corpus& corpus_in,
                               const QuestionCatalogue& catalogue, const EncodedCorpus& corpus,
                               const std::vector<int>& ks, std::uint64_t seed) {
  ScreeningEvaluation r;
  r.versions_json = VersionsJson().dump();
  r.protocol = "restricted";
  r.respondent = "the corpus's real answers, scored by bundle " + bundle.bundle_id;
  r.corpus_sha256 = corpus_in.transcripts_sha256;
  r.catalogue_sha256 = catalogue.content_hash();
  r.encoder_id = corpus.encoder_id;
  r.split_count = 1;
  r.test_fraction = 1.0;
  r.seed = seed;
  r.ks = ks;
  r.budget = *std::max_element(ks.begin(), ks.end());
  r.participants = corpus.participants.size();
  for (const EncodedParticipant& p : corpus.participants) r.mci += p.label;
  r.policies = {"dqn", "greedy", "ranked", "random", "corpus", "served"};
  return r;
}

}  // namespace

Result<ScreeningEvaluation> RunBundleEvaluation(const Bundle& bundle, const Corpus& corpus_in,
                                                const QuestionCatalogue& catalogue,
                                                const BundleEvalOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!bundle.answer_model) return Status::FailedPrecondition("bundle without an answer model");
  SCREENER_ASSIGN_OR_RETURN(std::vector<int> ks,
                            CappedKs(options.ks, bundle.environment.max_turns));
  SCREENER_ASSIGN_OR_RETURN(EncodedCorpus corpus, EncodeCorpus(corpus_in, *bundle.encoder));
  SCREENER_RETURN_IF_ERROR(CheckLabels(corpus));
  Rescale(bundle.scaler, &corpus);
  const SplitModels models = BundleModels(bundle);
  ScreeningEvaluation r = Provenance(bundle, corpus_in, catalogue, corpus, ks, options.seed);
  std::vector<std::size_t> everyone(corpus.participants.size());
  for (std::size_t i = 0; i < everyone.size(); ++i) everyone[i] = i;
  const CorpusRespondent respondent(&corpus, everyone, catalogue.size());
  const InterviewContext cx{&catalogue, bundle.encoder.get(), &corpus.scaler, &respondent,
                            &models,    bundle.greeting,      r.budget};
  SplitOutput out;
  out.base_rate = models.base_rate;
  out.labels = corpus.Labels(everyone);
  for (std::size_t p = 0; p < r.policies.size(); ++p) {
    if (r.policies[p] == "served") continue;
    SCREENER_ASSIGN_OR_RETURN(out.interviews[r.policies[p]],
                              RunPolicyInterviews(cx, r.policies[p], DeriveSeed(options.seed, p)));
  }
  out.interviews["served"] = out.interviews.at(bundle.served_policy);
  // The bundle holds one rule (chosen on the served policy's held-out
  // paths): every policy stops by it here.
  for (const auto& run : out.interviews) out.rules[run.first] = models.stop;
  ScreeningEvalOptions so;
  so.ece_bins = options.ece_bins;
  SummariseScreening({out}, catalogue, so, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace screener
