// Internal helpers shared by the HTML/Markdown report renderers (report.cpp,
// report_eval_html.cpp). Not part of the public API.
#pragma once

#include <string>

namespace screener::report_internal {

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string HtmlEscape(const std::string& s);

// snprintf with a format of up to two doubles (e.g. "%.3f ± %.3f").
std::string Fmt(const char* format, double a, double b = 0.0);

// Start of a self-contained page: doctype, <head> with the title (escaped) and
// the shared inline CSS followed by extra_css, then "<body>\n".
std::string HtmlPageStart(const std::string& title, const std::string& extra_css = "");

// Categorical palette of the charts (8 colours).
inline constexpr const char* kPalette[8] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759",
                                            "#76b7b2", "#edc948", "#b07aa1", "#9c755f"};

// The build's versions object (VersionsJson, as JSON text) as
// "compiler 12.2.0, liblinear 246, ..." (by name; strings unquoted).
std::string VersionsText(const std::string& versions_json);

// The heading of an evaluation row's policy ("corpus", "rl_T", ...), or
// nullptr for a name the product does not write.
const char* PolicyTitle(const std::string& policy);

}  // namespace screener::report_internal
