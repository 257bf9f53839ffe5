// Renders result documents as a self-contained HTML page (inline CSS and SVG,
// no scripts or external resources, viewable offline) and as Markdown. The
// renderers read the typed documents; a results file goes through
// BaselinesResult::FromJson or EvaluationResult::FromJson first
// (RenderResultsFile does both steps).
//
// Thread-safety: pure functions.
#pragma once

#include <string>

#include "common/status.h"
#include "models/eval/baselines_result.h"
#include "models/eval/evaluation_result.h"

namespace screener {

// A baselines result: a table like the method's Table 1 (mean +/- sd over
// splits) and a bar chart of AUC by encoder and classifier.
std::string RenderBaselinesHtml(const BaselinesResult& result);
std::string RenderBaselinesMarkdown(const BaselinesResult& result);

// An evaluation result: the rows as a table per policy and k, the simulator
// evaluation, and the policy tables (the method's Table 5 analog). The HTML
// page adds AUC against the number of questions (mean with an sd band) and
// the histogram of simulator MSE.
std::string RenderEvaluationMarkdown(const EvaluationResult& result);
std::string RenderEvaluationHtml(const EvaluationResult& result);

struct RenderedReport {
  std::string html, markdown;
};

// Reads a results document's text: an evaluation document (format
// "screener.evaluation/1") or else a baselines result, and renders both
// forms. Errors: kInvalidArgument from FromJson (the message names the field),
// or for a screening evaluation ("screener.screening-evaluation/1"), which
// `evaluate --html` renders when it is made (the message says so).
Result<RenderedReport> RenderResultsText(const std::string& results_json);

}  // namespace screener
