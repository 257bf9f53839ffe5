// Renders result files as a self-contained HTML page (inline CSS and SVG, no
// scripts or external resources, viewable offline) and as Markdown.
//
// Thread-safety: pure functions.
#pragma once

#include <string>

#include "common/status.h"

namespace screener {

// From a baselines results document (schema/baselines.schema.json): a table
// like the method's Table 1 (mean +/- sd over splits) and a bar chart of AUC
// by encoder and classifier. Errors: kInvalidArgument for a document that is
// not a baselines result (the message names the missing field).
Result<std::string> RenderBaselinesHtml(const std::string& results_json);
Result<std::string> RenderBaselinesMarkdown(const std::string& results_json);

// From an evaluation document (schema/evaluation.schema.json, written by
// `screener-lab evaluate`): the rows as a table per policy and k, the
// simulator evaluation, and the policy tables (the method's Table 5 analog).
// The HTML page adds AUC against the number of questions (mean with an sd
// band) and the histogram of simulator MSE. Errors as above.
Result<std::string> RenderEvaluationMarkdown(const std::string& results_json);
Result<std::string> RenderEvaluationHtml(const std::string& results_json);

}  // namespace screener
