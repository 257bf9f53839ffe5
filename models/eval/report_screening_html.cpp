#include <algorithm>
#include <functional>

#include "models/eval/report_screening.h"
#include "models/eval/report_util.h"

namespace screener {
namespace {

using report_internal::Fmt;
using report_internal::HtmlEscape;
using report_internal::kPalette;

// A square plot area: x and y in [x0, x1] x [y0, y1] mapped to pixels.
struct Plot {
  double x0, x1, y0, y1;
  double left = 50, top = 20, width = 320, height = 240;
  double X(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double Y(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

std::string Axes(const Plot& p, const std::string& xlabel, const std::string& ylabel) {
  std::string s =
      Fmt("<rect x=\"%.1f\" y=\"%.1f\" ", p.left, p.top) +
      Fmt("width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#999\"/>", p.width, p.height);
  for (int i = 0; i <= 4; ++i) {
    const double fx = p.x0 + (p.x1 - p.x0) * i / 4, fy = p.y0 + (p.y1 - p.y0) * i / 4;
    s += Fmt("<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"middle\">", p.X(fx),
             p.top + p.height + 14) +
         Fmt("%.2g</text>", fx);
    s += Fmt("<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"end\">", p.left - 4,
             p.Y(fy) + 3) +
         Fmt("%.2f</text>", fy);
  }
  s += Fmt("<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\">",
           p.X((p.x0 + p.x1) / 2), p.top + p.height + 30) +
       HtmlEscape(xlabel) + "</text>";
  s += Fmt("<text x=\"12\" y=\"%.1f\" font-size=\"11\" ", p.Y((p.y0 + p.y1) / 2)) +
       Fmt("transform=\"rotate(-90 12 %.1f)\" text-anchor=\"middle\">", p.Y((p.y0 + p.y1) / 2)) +
       HtmlEscape(ylabel) + "</text>";
  return s;
}

std::string Polyline(const Plot& p, const std::vector<std::pair<double, double>>& pts,
                     const char* colour) {
  std::string s =
      "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" + std::string(colour) + "\" points=\"";
  for (const auto& [x, y] : pts) s += Fmt("%.1f,%.1f ", p.X(x), p.Y(y));
  return s + "\"/>";
}

std::string Legend(const Plot& p, const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += Fmt("<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" ", p.left + p.width + 10,
             p.top + 14 + 14.0 * i) +
         "fill=\"" + kPalette[i % 8] + "\">" + HtmlEscape(names[i]) + "</text>";
  return s;
}

std::string Svg(const std::string& body) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"470\" height=\"300\">" + body +
         "</svg>\n";
}

// Observed MCI rate against mean P(MCI) per bin, one line per policy.
std::string ReliabilityPlot(const ScreeningEvaluation& e, int k) {
  const Plot p{0, 1, 0, 1};
  std::string body =
      Axes(p, "mean P(MCI) in bin", "observed MCI rate") +
      Fmt("<line x1=\"%.1f\" y1=\"%.1f\" ", p.X(0), p.Y(0)) +
      Fmt("x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ccc\" stroke-dasharray=\"4\"/>", p.X(1), p.Y(1));
  for (std::size_t i = 0; i < e.policies.size(); ++i)
    for (const Reliability& r : e.reliability) {
      if (r.policy != e.policies[i] || r.k != k) continue;
      std::vector<std::pair<double, double>> pts;
      for (const ReliabilityBin& b : r.bins)
        if (b.count >= 5) pts.emplace_back(b.mean_p, b.mci_rate);
      body += Polyline(p, pts, kPalette[i % 8]);
    }
  return "<h3>Reliability after " + std::to_string(k) + " questions</h3>\n" +
         Svg(body + Legend(p, e.policies));
}

// A metric of the rows against the mean number of questions asked, with
// each policy's early-stop point as a dot.
std::string CurvePlot(const ScreeningEvaluation& e, const std::string& title,
                      const std::function<double(const ScreeningRow&)>& metric,
                      const std::function<double(const StopOutcome&)>& stop_metric) {
  const Plot p{0, static_cast<double>(e.budget), 0.4, 1.0};
  std::string body = Axes(p, "mean questions asked", title);
  for (std::size_t i = 0; i < e.policies.size(); ++i) {
    std::vector<std::pair<double, double>> pts;
    for (const ScreeningRow& r : e.rows)
      if (r.policy == e.policies[i]) pts.emplace_back(r.mean_questions, metric(r));
    body += Polyline(p, pts, kPalette[i % 8]);
    for (const StopOutcome& s : e.stops)
      if (s.policy == e.policies[i])
        body += Fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" ", p.X(s.mean_questions),
                    p.Y(stop_metric(s))) +
                "fill=\"" + kPalette[i % 8] + "\"/>";
  }
  return "<h3>" + HtmlEscape(title) + " against questions asked (dots: with early stops)</h3>\n" +
         Svg(body + Legend(p, e.policies));
}

// The Markdown tables as preformatted text (same content as the CLI's summary).
std::string Tables(const ScreeningEvaluation& e) {
  return "<pre>" + HtmlEscape(RenderScreeningMarkdown(e)) + "</pre>\n";
}

}  // namespace

std::string RenderScreeningHtml(const ScreeningEvaluation& e) {
  std::string html = report_internal::HtmlPageStart("Screening evaluation (" + e.protocol + ")");
  html += "<h1>Screening evaluation: " + HtmlEscape(e.protocol) + " protocol</h1>\n";
  for (int k : {1, 5, e.budget}) html += ReliabilityPlot(e, k);
  html += CurvePlot(
      e, "accuracy", [](const ScreeningRow& r) { return r.accuracy.mean; },
      [](const StopOutcome& s) { return s.accuracy_with_stops; });
  html += CurvePlot(
      e, "AUC", [](const ScreeningRow& r) { return r.auc.mean; },
      [](const StopOutcome& s) { return s.auc_with_stops; });
  return html + Tables(e) + "</body></html>\n";
}

}  // namespace screener
