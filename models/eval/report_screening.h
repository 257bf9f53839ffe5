// Renders the screening evaluation (screening_result.h) as Markdown (the
// CLI's summary, docs/results.md) and as a self-contained HTML page (inline
// CSS and SVG: the tables, a reliability plot per k, and accuracy and AUC
// against the mean number of questions asked, with each policy's early-stop
// point).
//
// Thread-safety: pure functions.
#pragma once

#include <string>

#include "models/eval/screening_result.h"

namespace screener {

std::string RenderScreeningMarkdown(const ScreeningEvaluation& result);
std::string RenderScreeningHtml(const ScreeningEvaluation& result);

}  // namespace screener
