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

struct Row {
  std::string encoder, classifier;
  double mean[4], sd[4];
};
constexpr const char* kMetricKeys[4] = {"auc", "sensitivity", "specificity", "f1"};
constexpr const char* kMetricTitles[4] = {"AUC", "Sensitivity", "Specificity", "F1"};

struct Parsed {
  nlohmann::json doc;
  std::vector<Row> rows;
  std::string provenance;
};

std::string Provenance(const nlohmann::json& doc);

Result<Parsed> Parse(const std::string& text) {
  Parsed p;
  try {
    p.doc = nlohmann::json::parse(text);
    if (p.doc.value("format", "") != "screener-baselines")
      return Status::InvalidArgument(
          "not a baselines result: \"format\" is not \"screener-baselines\"");
    for (const auto& r : p.doc.at("results")) {
      Row row;
      row.encoder = r.at("encoder").get<std::string>();
      row.classifier = r.at("classifier").get<std::string>();
      for (int k = 0; k < 4; ++k) {
        row.mean[k] = r.at("mean").at(kMetricKeys[k]).get<double>();
        row.sd[k] = r.at("sd").at(kMetricKeys[k]).get<double>();
      }
      p.rows.push_back(row);
    }
    // at() and get<>() throw on a missing field or a wrong type: caught below.
    p.provenance = Provenance(p.doc);
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("baselines result: ") + e.what());
  }
  if (p.rows.empty()) return Status::InvalidArgument("baselines result has no rows");
  return p;
}

std::string Provenance(const nlohmann::json& doc) {
  std::string s = "seed " + std::to_string(doc.value("seed", 0ULL)) + ", " +
                  std::to_string(doc["splits"].value("count", 0)) + " stratified splits (" +
                  Fmt("%.0f%% test", 100.0 * doc["splits"].value("test_fraction", 0.0), 0) + "), " +
                  std::to_string(doc["corpus"].value("participants", 0)) + " participants (" +
                  std::to_string(doc["corpus"].value("mci", 0)) + " MCI), corpus " +
                  doc["corpus"].value("transcripts_sha256", "").substr(0, 12);
  return s;
}

// Grouped bar chart: groups = encoders, bars = classifiers, with sd whiskers.
std::string AucChart(const std::vector<Row>& rows) {
  std::vector<std::string> encoders, classifiers;
  std::map<std::pair<std::string, std::string>, const Row*> by;
  for (const Row& r : rows) {
    if (std::find(encoders.begin(), encoders.end(), r.encoder) == encoders.end())
      encoders.push_back(r.encoder);
    if (std::find(classifiers.begin(), classifiers.end(), r.classifier) == classifiers.end())
      classifiers.push_back(r.classifier);
    by[{r.encoder, r.classifier}] = &r;
  }
  const int bar = 18, gap = 28, left = 50, top = 20, height = 240;
  const int group_w = static_cast<int>(classifiers.size()) * bar + gap;
  const int width = left + static_cast<int>(encoders.size()) * group_w + 160;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
                    "\" height=\"" + std::to_string(height + 60) +
                    "\" role=\"img\" aria-label=\"AUC by encoder and classifier\">\n";
  auto y_of = [&](double v) { return top + static_cast<int>((1.0 - v) * height); };
  for (int t = 0; t <= 10; t += 2) {
    const double v = t / 10.0;
    svg += "<line x1=\"" + std::to_string(left) + "\" x2=\"" + std::to_string(width - 150) +
           "\" y1=\"" + std::to_string(y_of(v)) + "\" y2=\"" + std::to_string(y_of(v)) +
           "\" stroke=\"#ddd\"/><text x=\"" + std::to_string(left - 6) + "\" y=\"" +
           std::to_string(y_of(v) + 4) + "\" text-anchor=\"end\" font-size=\"11\">" +
           Fmt("%.1f", v, 0) + "</text>\n";
  }
  svg += "<line x1=\"" + std::to_string(left) + "\" x2=\"" + std::to_string(width - 150) +
         "\" y1=\"" + std::to_string(y_of(0.5)) + "\" y2=\"" + std::to_string(y_of(0.5)) +
         "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
  for (std::size_t e = 0; e < encoders.size(); ++e) {
    const int gx = left + gap / 2 + static_cast<int>(e) * group_w;
    for (std::size_t c = 0; c < classifiers.size(); ++c) {
      auto it = by.find({encoders[e], classifiers[c]});
      if (it == by.end()) continue;
      const double m = it->second->mean[0], sd = it->second->sd[0];
      const int x = gx + static_cast<int>(c) * bar;
      svg += "<rect x=\"" + std::to_string(x) + "\" y=\"" + std::to_string(y_of(m)) +
             "\" width=\"" + std::to_string(bar - 3) + "\" height=\"" +
             std::to_string(y_of(0.0) - y_of(m)) + "\" fill=\"" + kPalette[c % 8] + "\"><title>" +
             HtmlEscape(encoders[e] + " / " + classifiers[c]) + Fmt(": AUC %.3f +/- %.3f", m, sd) +
             "</title></rect>\n";
      const int cx = x + (bar - 3) / 2;
      svg += "<line x1=\"" + std::to_string(cx) + "\" x2=\"" + std::to_string(cx) + "\" y1=\"" +
             std::to_string(y_of(std::min(1.0, m + sd))) + "\" y2=\"" +
             std::to_string(y_of(std::max(0.0, m - sd))) + "\" stroke=\"#333\"/>\n";
    }
    svg += "<text x=\"" + std::to_string(gx + static_cast<int>(classifiers.size()) * bar / 2) +
           "\" y=\"" + std::to_string(height + top + 18) +
           "\" text-anchor=\"middle\" font-size=\"12\">" + HtmlEscape(encoders[e]) + "</text>\n";
  }
  for (std::size_t c = 0; c < classifiers.size(); ++c) {
    const int ly = top + 10 + static_cast<int>(c) * 18;
    svg += "<rect x=\"" + std::to_string(width - 140) + "\" y=\"" + std::to_string(ly - 10) +
           "\" width=\"12\" height=\"12\" fill=\"" + kPalette[c % 8] + "\"/><text x=\"" +
           std::to_string(width - 122) + "\" y=\"" + std::to_string(ly) + "\" font-size=\"12\">" +
           HtmlEscape(classifiers[c]) + "</text>\n";
  }
  svg += "<text x=\"12\" y=\"" + std::to_string(top + height / 2) +
         "\" font-size=\"12\" transform=\"rotate(-90 12 " + std::to_string(top + height / 2) +
         ")\" text-anchor=\"middle\">AUC (mean, whisker = sd)</text>\n</svg>\n";
  return svg;
}

}  // namespace

Result<std::string> RenderBaselinesHtml(const std::string& results_json) {
  SCREENER_ASSIGN_OR_RETURN(Parsed p, Parse(results_json));
  std::string html =
      report_internal::HtmlPageStart("Screener baselines",
                                     "th:nth-child(2),td:nth-child(2){text-align:left}") +
      "<h1>Supervised baselines</h1>\n<p class=\"note\">" + HtmlEscape(p.provenance) +
      ". Mean &plusmn; sd over splits; MCI is the positive class.</p>\n<table><caption>Table 1 "
      "analog</caption><thead><tr><th>Encoder</th><th>Classifier</th>";
  for (const char* t : kMetricTitles) html += std::string("<th>") + t + "</th>";
  html += "</tr></thead><tbody>\n";
  for (const Row& r : p.rows) {
    html += "<tr><td>" + HtmlEscape(r.encoder) + "</td><td>" + HtmlEscape(r.classifier) + "</td>";
    for (int k = 0; k < 4; ++k)
      html += "<td>" + Fmt("%.3f &plusmn; %.3f", r.mean[k], r.sd[k]) + "</td>";
    html += "</tr>\n";
  }
  html += "</tbody></table>\n<h2>AUC by encoder and classifier</h2>\n" + AucChart(p.rows) +
          "</body></html>\n";
  return html;
}

Result<std::string> RenderBaselinesMarkdown(const std::string& results_json) {
  SCREENER_ASSIGN_OR_RETURN(Parsed p, Parse(results_json));
  std::string md = "Supervised baselines: " + p.provenance +
                   ". Mean ± sd over splits; MCI is the positive class.\n\n"
                   "| Encoder | Classifier | AUC | Sensitivity | Specificity | F1 |\n"
                   "|---|---|---|---|---|---|\n";
  for (const Row& r : p.rows) {
    md += "| " + r.encoder + " | " + r.classifier + " |";
    for (int k = 0; k < 4; ++k) md += " " + Fmt("%.3f ± %.3f", r.mean[k], r.sd[k]) + " |";
    md += "\n";
  }
  return md;
}

}  // namespace screener
