// What the two evaluation harnesses share (agent_eval.h, the method's
// tables; screening_eval.h, every policy on new people): the linear
// classifier they require and the provenance fields of their documents.
//
// Thread-safety: pure functions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/learn/response_space.h"
#include "models/learn/splits.h"
#include "models/learn/versions.h"
#include "models/trainer/agent_pipeline.h"

namespace screener {

// The agent's scorer must be linear (its export feeds the environment).
// kInvalidArgument naming the classifier otherwise.
inline Status RequireLinearClassifier(const std::string& classifier) {
  if (classifier == "lr_l1" || classifier == "svm_l1" || classifier == "svm_l2")
    return Status::Ok();
  return Status::InvalidArgument(
      "evaluate: the agent's classifier must be linear (lr_l1, svm_l1, svm_l2), got '" +
      classifier + "'");
}

// Sets the fields every evaluation document has under the same names: the
// build's versions, the corpus, catalogue and encoder, the pipeline options,
// the splits, the ks and the participant counts.
template <typename Document>
void FillProvenance(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                    const EncodedCorpus& corpus, const AgentPipelineOptions& po,
                    const SplitOptions& splits, std::size_t split_count, const std::vector<int>& ks,
                    Document* r) {
  r->versions_json = VersionsJson().dump();
  r->corpus_sha256 = corpus_in.transcripts_sha256;
  r->catalogue_sha256 = catalogue.content_hash();
  r->encoder_id = corpus.encoder_id;
  r->options = {PipelineOptionsJson(po), po.profile, po.classifier,
                std::string(MaskingName(po.dqn.masking))};
  r->split_count = split_count;
  r->test_fraction = splits.test_fraction;
  r->seed = splits.seed;
  r->ks = ks;
  r->participants = corpus.participants.size();
  r->mci = 0;
  for (const EncodedParticipant& p : corpus.participants) r->mci += p.label;
}

}  // namespace screener
