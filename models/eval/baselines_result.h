// The results document of the supervised baselines (`screener-lab baselines`;
// schema/baselines.schema.json) as a typed value: RunBaselines returns it, the
// CLI writes ToJson, and the report renderers read it (a file goes through
// FromJson first).
//
// ToJson is the one writer of the document and FromJson the one reader; the
// same value always gives the same bytes (field order fixed).
//
// Thread-safety: plain values; the functions are pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"

namespace screener {

// AUC, sensitivity, specificity and F1 (MCI positive), in that order.
inline constexpr std::size_t kBaselineMetricCount = 4;
inline constexpr const char* kBaselineMetricKeys[kBaselineMetricCount] = {"auc", "sensitivity",
                                                                          "specificity", "f1"};

struct BaselineMetrics {
  double value[kBaselineMetricCount] = {0, 0, 0, 0};  // in kBaselineMetricKeys order
};

// One split's test figures of one (encoder, classifier) cell.
struct BaselineSplitResult {
  BaselineMetrics metrics;
  // The classifier's chosen hyper-parameters: a JSON object, written as is
  // (classifier-specific; opaque here).
  std::string hyperparameters_json = "{}";
};

// One (encoder, classifier) row: mean and sd over splits and every split.
struct BaselineRow {
  std::string encoder;                   // encoder kind
  std::vector<std::string> encoder_ids;  // per split
  std::vector<std::size_t> dims;         // per split
  bool fitted_per_split = false;         // false: one fixed model for all splits
  std::string classifier;
  BaselineMetrics mean, sd;
  std::vector<BaselineSplitResult> per_split;
};

struct BaselineSplitIds {
  std::vector<std::string> train, test;  // participant ids
};

struct BaselinesResult {
  std::uint64_t seed = 0;
  // Corpus.
  std::string transcripts_sha256;
  std::size_t participants = 0;
  int mci = 0, nl = 0, unlabelled_skipped = 0;
  std::string catalogue_sha256;
  // The build's versions (models/learn/versions.h): a JSON object, written as is.
  std::string versions_json = "{}";
  double test_fraction = 0;
  std::vector<BaselineSplitIds> splits;
  std::vector<BaselineRow> rows;

  // The document, pretty-printed (2 spaces) with a final newline.
  std::string ToJson() const;
  // Parses a document. Errors: kInvalidArgument for text that is not JSON, a
  // format other than "screener-baselines", no rows, or a missing or mistyped
  // field (the message names it as a dotted path, e.g. "results[2].mean.auc").
  static Result<BaselinesResult> FromJson(const std::string& text);
};

}  // namespace screener
