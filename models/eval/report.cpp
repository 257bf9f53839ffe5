#include "models/eval/report.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "models/eval/report_util.h"

namespace screener {
namespace {

using report_internal::Fmt;
using report_internal::HtmlEscape;
using report_internal::kPalette;

constexpr const char* kMetricTitles[4] = {"AUC", "Sensitivity", "Specificity", "F1"};

std::string Provenance(const BaselinesResult& r) {
  return "seed " + std::to_string(r.seed) + ", " + std::to_string(r.splits.size()) +
         " stratified splits (" + Fmt("%.0f%% test", 100.0 * r.test_fraction, 0) + "), " +
         std::to_string(r.participants) + " participants (" + std::to_string(r.mci) +
         " MCI), corpus " + r.transcripts_sha256.substr(0, 12);
}

// Layout of the grouped AUC bar chart: groups = encoders, bars = classifiers.
struct AucBars {
  static constexpr int kBar = 18, kGap = 28, kLeft = 50, kTop = 20, kHeight = 240;
  std::vector<std::string> encoders, classifiers;  // in first-seen order
  std::map<std::pair<std::string, std::string>, const BaselineRow*> by;
  int group_w = 0, width = 0;

  int Y(double v) const { return kTop + static_cast<int>((1.0 - v) * kHeight); }
};

AucBars LayOutAucBars(const std::vector<BaselineRow>& rows) {
  AucBars c;
  for (const BaselineRow& r : rows) {
    if (std::find(c.encoders.begin(), c.encoders.end(), r.encoder) == c.encoders.end())
      c.encoders.push_back(r.encoder);
    if (std::find(c.classifiers.begin(), c.classifiers.end(), r.classifier) == c.classifiers.end())
      c.classifiers.push_back(r.classifier);
    c.by[{r.encoder, r.classifier}] = &r;
  }
  c.group_w = static_cast<int>(c.classifiers.size()) * AucBars::kBar + AucBars::kGap;
  c.width = AucBars::kLeft + static_cast<int>(c.encoders.size()) * c.group_w + 160;
  return c;
}

// Horizontal grid lines every 0.2 with their labels, and the chance line at 0.5.
std::string AucGrid(const AucBars& c) {
  const int left = AucBars::kLeft;
  std::string svg;
  for (int t = 0; t <= 10; t += 2) {
    const double v = t / 10.0;
    svg += "<line x1=\"" + std::to_string(left) + "\" x2=\"" + std::to_string(c.width - 150) +
           "\" y1=\"" + std::to_string(c.Y(v)) + "\" y2=\"" + std::to_string(c.Y(v)) +
           "\" stroke=\"#ddd\"/><text x=\"" + std::to_string(left - 6) + "\" y=\"" +
           std::to_string(c.Y(v) + 4) + "\" text-anchor=\"end\" font-size=\"11\">" +
           Fmt("%.1f", v, 0) + "</text>\n";
  }
  svg += "<line x1=\"" + std::to_string(left) + "\" x2=\"" + std::to_string(c.width - 150) +
         "\" y1=\"" + std::to_string(c.Y(0.5)) + "\" y2=\"" + std::to_string(c.Y(0.5)) +
         "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
  return svg;
}

// The bars (with sd whiskers) of encoder `e` and its name below them.
std::string AucGroup(const AucBars& c, std::size_t e) {
  const int bar = AucBars::kBar;
  const int gx = AucBars::kLeft + AucBars::kGap / 2 + static_cast<int>(e) * c.group_w;
  std::string svg;
  for (std::size_t k = 0; k < c.classifiers.size(); ++k) {
    auto it = c.by.find({c.encoders[e], c.classifiers[k]});
    if (it == c.by.end()) continue;
    const double m = it->second->mean.value[0], sd = it->second->sd.value[0];
    const int x = gx + static_cast<int>(k) * bar;
    svg += "<rect x=\"" + std::to_string(x) + "\" y=\"" + std::to_string(c.Y(m)) + "\" width=\"" +
           std::to_string(bar - 3) + "\" height=\"" + std::to_string(c.Y(0.0) - c.Y(m)) +
           "\" fill=\"" + kPalette[k % 8] + "\"><title>" +
           HtmlEscape(c.encoders[e] + " / " + c.classifiers[k]) +
           Fmt(": AUC %.3f +/- %.3f", m, sd) + "</title></rect>\n";
    const int cx = x + (bar - 3) / 2;
    svg += "<line x1=\"" + std::to_string(cx) + "\" x2=\"" + std::to_string(cx) + "\" y1=\"" +
           std::to_string(c.Y(std::min(1.0, m + sd))) + "\" y2=\"" +
           std::to_string(c.Y(std::max(0.0, m - sd))) + "\" stroke=\"#333\"/>\n";
  }
  svg += "<text x=\"" + std::to_string(gx + static_cast<int>(c.classifiers.size()) * bar / 2) +
         "\" y=\"" + std::to_string(AucBars::kHeight + AucBars::kTop + 18) +
         "\" text-anchor=\"middle\" font-size=\"12\">" + HtmlEscape(c.encoders[e]) + "</text>\n";
  return svg;
}

// One coloured swatch and name per classifier, right of the bars.
std::string AucLegend(const AucBars& c) {
  std::string svg;
  for (std::size_t k = 0; k < c.classifiers.size(); ++k) {
    const int ly = AucBars::kTop + 10 + static_cast<int>(k) * 18;
    svg += "<rect x=\"" + std::to_string(c.width - 140) + "\" y=\"" + std::to_string(ly - 10) +
           "\" width=\"12\" height=\"12\" fill=\"" + kPalette[k % 8] + "\"/><text x=\"" +
           std::to_string(c.width - 122) + "\" y=\"" + std::to_string(ly) + "\" font-size=\"12\">" +
           HtmlEscape(c.classifiers[k]) + "</text>\n";
  }
  return svg;
}

// Grouped bar chart: groups = encoders, bars = classifiers, with sd whiskers.
std::string AucChart(const std::vector<BaselineRow>& rows) {
  const AucBars c = LayOutAucBars(rows);
  const int top = AucBars::kTop, height = AucBars::kHeight;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(c.width) +
                    "\" height=\"" + std::to_string(height + 60) +
                    "\" role=\"img\" aria-label=\"AUC by encoder and classifier\">\n";
  svg += AucGrid(c);
  for (std::size_t e = 0; e < c.encoders.size(); ++e) svg += AucGroup(c, e);
  svg += AucLegend(c);
  svg += "<text x=\"12\" y=\"" + std::to_string(top + height / 2) +
         "\" font-size=\"12\" transform=\"rotate(-90 12 " + std::to_string(top + height / 2) +
         ")\" text-anchor=\"middle\">AUC (mean, whisker = sd)</text>\n</svg>\n";
  return svg;
}

}  // namespace

std::string RenderBaselinesHtml(const BaselinesResult& result) {
  std::string html =
      report_internal::HtmlPageStart("Screener baselines",
                                     "th:nth-child(2),td:nth-child(2){text-align:left}") +
      "<h1>Supervised baselines</h1>\n<p class=\"note\">" + HtmlEscape(Provenance(result)) +
      ". Mean &plusmn; sd over splits; MCI is the positive class.</p>\n<table><caption>Table 1 "
      "analog</caption><thead><tr><th>Encoder</th><th>Classifier</th>";
  for (const char* t : kMetricTitles) html += std::string("<th>") + t + "</th>";
  html += "</tr></thead><tbody>\n";
  for (const BaselineRow& r : result.rows) {
    html += "<tr><td>" + HtmlEscape(r.encoder) + "</td><td>" + HtmlEscape(r.classifier) + "</td>";
    for (int k = 0; k < 4; ++k)
      html += "<td>" + Fmt("%.3f &plusmn; %.3f", r.mean.value[k], r.sd.value[k]) + "</td>";
    html += "</tr>\n";
  }
  html += "</tbody></table>\n<h2>AUC by encoder and classifier</h2>\n" + AucChart(result.rows) +
          "</body></html>\n";
  return html;
}

std::string RenderBaselinesMarkdown(const BaselinesResult& result) {
  std::string md = "Supervised baselines: " + Provenance(result) +
                   ". Mean ± sd over splits; MCI is the positive class.\n\n"
                   "| Encoder | Classifier | AUC | Sensitivity | Specificity | F1 |\n"
                   "|---|---|---|---|---|---|\n";
  for (const BaselineRow& r : result.rows) {
    md += "| " + r.encoder + " | " + r.classifier + " |";
    for (int k = 0; k < 4; ++k)
      md += " " + Fmt("%.3f ± %.3f", r.mean.value[k], r.sd.value[k]) + " |";
    md += "\n";
  }
  return md;
}

}  // namespace screener

namespace screener {

Result<RenderedReport> RenderResultsText(const std::string& results_json) {
  const nlohmann::json probe = nlohmann::json::parse(results_json, nullptr, false);
  const bool evaluation =
      probe.is_object() && probe.contains("format") && probe["format"] == "screener.evaluation/1";
  if (probe.is_object() && probe.value("format", "") == "screener.screening-evaluation/1")
    return Status::InvalidArgument(
        "a screening evaluation is rendered when it is made: run screener-lab evaluate with "
        "--html FILE (its Markdown is printed on stdout)");
  if (evaluation) {
    SCREENER_ASSIGN_OR_RETURN(EvaluationResult r, EvaluationResult::FromJson(results_json));
    return RenderedReport{RenderEvaluationHtml(r), RenderEvaluationMarkdown(r)};
  }
  SCREENER_ASSIGN_OR_RETURN(BaselinesResult r, BaselinesResult::FromJson(results_json));
  return RenderedReport{RenderBaselinesHtml(r), RenderBaselinesMarkdown(r)};
}

}  // namespace screener
