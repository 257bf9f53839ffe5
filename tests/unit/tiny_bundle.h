// Shared fixtures for tests that need the shipped catalogue, a small labelled
// synthetic cohort or a tiny trained bundle (models, server and client tests).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "models/cohort/synthetic_cohort.h"
#include "models/runtime/bundle.h"
#include "models/trainer/bundle_writer.h"
#include "tests/unit/test_paths.h"

namespace screener::testing {

inline Result<QuestionCatalogue> ShippedCatalogue() {
  return QuestionCatalogue::Load(SourcePath("schema/questions.json"));
}

// Writes a synthetic cohort of `participants` (with question ids) to `dir`
// and loads it.
inline Result<Corpus> SmallCohort(const QuestionCatalogue& catalogue, const std::string& dir,
                                  int participants, double mci_fraction) {
  SynthOptions o;
  o.participants = participants;
  o.mci_fraction = mci_fraction;
  o.with_question_ids = true;
  SCREENER_RETURN_IF_ERROR(WriteSyntheticCohort(catalogue, o, dir).status());
  return LoadCorpus(dir, catalogue);
}

// The quick profile shrunk further (16 hidden units, 2 episodes per
// participant; the answer model's direction from 3 C values and 2 inner
// folds, 3 calibration folds): a bundle in a few seconds.
inline BundleTrainOptions TinyBundleOptions(std::uint64_t seed = 20190804) {
  BundleTrainOptions bo;
  bo.pipeline = *PipelineProfile("quick");
  bo.pipeline.simulator.hidden = 16;
  bo.pipeline.dqn.hidden = 16;
  bo.pipeline.dqn.episodes_per_participant = 2;
  bo.pipeline.seed = seed;
  bo.answer_model = *AnswerModelProfile("quick");
  bo.agent.dqn.hidden = 16;
  bo.agent.episodes = 40;
  bo.agent_respondents = 4;
  return bo;
}

// A tiny bundle trained on an 8-person half-MCI cohort written under `dir`
// (cohort/ and bundle/), loaded against `catalogue`.
inline Result<std::unique_ptr<Bundle>> TrainTinyBundle(const QuestionCatalogue& catalogue,
                                                       const TempDir& dir) {
  SCREENER_ASSIGN_OR_RETURN(Corpus corpus, SmallCohort(catalogue, dir.File("cohort"), 8, 0.5));
  SCREENER_RETURN_IF_ERROR(
      TrainBundle(corpus, catalogue, "cohort", dir.File("bundle"), TinyBundleOptions()).status());
  return LoadBundle(dir.File("bundle"), catalogue);
}

}  // namespace screener::testing
