// A frozen bundle scored on a labelled corpus it has never seen
// (`screener-lab evaluate --bundle B --corpus C`; docs/method.md,
// "Evaluation protocols"): what a researcher with real transcripts runs
// first. The restricted protocol: every person of the corpus is interviewed
// with their real answers by every policy the bundle can serve (dqn: its
// agent; greedy, ranked and random: its answer model; corpus: the real
// order; served: a copy of the rows of the policy the bundle serves), scored
// by the bundle's answer model, stopped by its stop rule.
// Nothing is refitted: the corpus is encoded with the bundle's encoder and
// scaled with the bundle's scaler. The document has one "split" holding
// every person, so sd over splits is 0 and there are no paired differences
// worth reading; the Brier skill is against the bundle's training base rate.
//
// Thread-safety: a pure function; the bundle is read only.
#pragma once

#include <cstdint>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/eval/screening_result.h"
#include "models/runtime/bundle.h"

namespace screener {

struct BundleEvalOptions {
  std::vector<int> ks = {1, 3, 5, 7, 10, 15, 20, 25, 30, 35};  // capped at the bundle's T
  int ece_bins = 10;
  std::uint64_t seed = 20190804;  // the random policy's
};

// Errors: kInvalidArgument for no k in 1..T or a corpus with one label;
// the encoder's errors, naming the participant.
Result<ScreeningEvaluation> RunBundleEvaluation(const Bundle& bundle, const Corpus& corpus,
                                                const QuestionCatalogue& catalogue,
                                                const BundleEvalOptions& options);

}  // namespace screener
