// HTML rendering of evaluation documents (schema/evaluation.schema.json): a
// self-contained page (inline CSS and SVG, no scripts or external resources)
// with the provenance, AUC against k, the rows per policy, the simulator
// evaluation with an MSE histogram, the policy tables and the agent training.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "models/eval/report.h"
#include "models/eval/report_util.h"

namespace screener {
namespace {

using report_internal::Fmt;
using report_internal::HtmlEscape;
using report_internal::PolicyTitle;

constexpr const char* kMetricTitles[4] = {"AUC", "Sensitivity", "Specificity", "F1"};

// AUC, sensitivity, specificity, F1 of a row.
std::array<MeanSdStat, 4> Metrics(const EvaluationRow& r) {
  return {r.auc, r.sensitivity, r.specificity, r.f1};
}

std::string IntList(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ", ") + std::to_string(x);
  return s;
}

// (label, text) rows of the provenance table (texts unescaped).
std::vector<std::pair<std::string, std::string>> Provenance(const EvaluationResult& e) {
  const long long participants = static_cast<long long>(e.participants);
  std::vector<std::pair<std::string, std::string>> pv;
  pv.emplace_back("Encoder", e.encoder_id);
  pv.emplace_back("Classifier", e.options.classifier);
  pv.emplace_back("Profile", e.options.profile);
  pv.emplace_back("Q-value masking", e.options.masking);
  pv.emplace_back("Splits", std::to_string(e.split_count) + " stratified (" +
                                Fmt("%.0f%% test", 100.0 * e.test_fraction) + "), seed " +
                                std::to_string(e.seed));
  pv.emplace_back("Participants", std::to_string(participants) + " (" + std::to_string(e.mci) +
                                      " MCI, " + std::to_string(participants - e.mci) + " NL), " +
                                      std::to_string(e.unlabelled_skipped) + " unlabelled skipped");
  pv.emplace_back("k values", IntList(e.ks));
  pv.emplace_back("RL budgets T", IntList(e.rl_budgets));
  pv.emplace_back("Corpus SHA-256", e.corpus_sha256.substr(0, 12) + "…");
  pv.emplace_back("Catalogue SHA-256", e.catalogue_sha256.substr(0, 12) + "…");
  pv.emplace_back("Versions", report_internal::VersionsText(e.versions_json));
  pv.emplace_back("Run time", Fmt("%.1f s", e.seconds));
  return pv;
}

// The one-line description under the title.
std::string Summary(const EvaluationResult& e) {
  return std::to_string(e.participants) + " participants (" + std::to_string(e.mci) + " MCI), " +
         std::to_string(e.split_count) + " stratified splits, encoder " + e.encoder_id +
         ", classifier " + e.options.classifier + ", profile " + e.options.profile + ", masking " +
         e.options.masking;
}

// ------------------------------------------------------------ rendering
// Policies drawn in the chart, with their legend labels and colours.
struct ChartPolicy {
  const char* name;
  const char* label;
  const char* colour;
};
constexpr ChartPolicy kChartPolicies[] = {
    {"corpus", "corpus@k", "#4e79a7"}, {"rl_T", "RL(T=k)", "#f28e2b"},
    {"pi", "π*@k", "#59a14f"},         {"pi_real", "π*@k, real responses", "#e15759"},
    {"random", "random@k", "#9c755f"}, {"ranked", "ranked@k", "#b07aa1"},
};

std::string N(double v) { return Fmt("%.1f", v); }

std::string Text(double x, double y, const std::string& body, const char* anchor = "start",
                 int size = 11, const std::string& extra = "") {
  return "<text x=\"" + N(x) + "\" y=\"" + N(y) + "\" text-anchor=\"" + anchor + "\" font-size=\"" +
         std::to_string(size) + "\"" + extra + ">" + body + "</text>\n";
}

std::string Line(double x1, double y1, double x2, double y2, const std::string& style) {
  return "<line x1=\"" + N(x1) + "\" y1=\"" + N(y1) + "\" x2=\"" + N(x2) + "\" y2=\"" + N(y2) +
         "\" " + style + "/>\n";
}

// from, from + step, ... while at most `to` (+1e-9), accumulated step by step.
std::vector<double> Ticks(double from, double to, double step) {
  std::vector<double> out;
  double v = from;
  while (v <= to + 1e-9) {
    out.push_back(v);
    v += step;
  }
  return out;
}

// Round step of about range/target.
double NiceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag + 1e-12) return m * mag;
  return 10 * mag;
}

// One policy's rows, by k.
struct AucSeries {
  const ChartPolicy* policy;
  std::vector<const EvaluationRow*> points;
};

// The charted policies' rows and every k they have (sorted, unique).
std::vector<AucSeries> CollectSeries(const EvaluationResult& e, std::vector<int>* ks) {
  std::vector<AucSeries> series;
  for (const ChartPolicy& cp : kChartPolicies) {
    AucSeries s{&cp, {}};
    for (const EvaluationRow& r : e.rows)
      if (r.policy == cp.name) {
        s.points.push_back(&r);
        ks->push_back(r.k);
      }
    std::stable_sort(s.points.begin(), s.points.end(),
                     [](const EvaluationRow* a, const EvaluationRow* b) { return a->k < b->k; });
    if (!s.points.empty()) series.push_back(std::move(s));
  }
  std::sort(ks->begin(), ks->end());
  ks->erase(std::unique(ks->begin(), ks->end()), ks->end());
  return series;
}

// The AUC chart's plot area and scales.
struct AucFrame {
  double kmin = 0, kmax = 1, lo = 1, hi = 0, y_step = 0.1;
  static constexpr double left = 60, top = 20, pw = 520, ph = 300, legend_w = 240;
  double width() const { return left + pw + 20 + legend_w; }
  double height() const { return top + ph + 50; }
  double X(double k) const { return left + 10 + (k - kmin) / (kmax - kmin) * (pw - 20); }
  double Y(double v) const { return top + (hi - std::clamp(v, 0.0, 1.0)) / (hi - lo) * ph; }
};

// k from the first to the last k; AUC from the lowest mean - sd to the
// highest mean + sd (corpus_all included), rounded to tenths, at least 0.2.
AucFrame FrameFor(const std::vector<AucSeries>& series, const EvaluationRow* corpus_all,
                  const std::vector<int>& ks) {
  AucFrame f;
  f.kmin = ks.empty() ? 0 : static_cast<double>(ks.front());
  f.kmax = ks.empty() ? 1 : static_cast<double>(ks.back());
  if (f.kmax <= f.kmin) f.kmin -= 1, f.kmax += 1;
  auto extend = [&](double v) {
    v = std::clamp(v, 0.0, 1.0);
    f.lo = std::min(f.lo, v);
    f.hi = std::max(f.hi, v);
  };
  for (const AucSeries& s : series)
    for (const EvaluationRow* r : s.points) {
      extend(r->auc.mean - r->auc.sd);
      extend(r->auc.mean + r->auc.sd);
    }
  if (corpus_all) extend(corpus_all->auc.mean);
  f.lo = std::max(0.0, std::floor(f.lo * 10 - 1e-9) / 10);
  f.hi = std::min(1.0, std::ceil(f.hi * 10 + 1e-9) / 10);
  if (f.hi - f.lo < 0.2) {
    f.hi = std::min(1.0, f.lo + 0.2);
    f.lo = f.hi - 0.2;
  }
  f.y_step = f.hi - f.lo > 0.35 ? 0.1 : 0.05;
  return f;
}

// Grid, ticks (every k when few, else round steps), axes and their labels.
std::string AucAxes(const AucFrame& f, const std::vector<int>& ks) {
  const double left = f.left, top = f.top, pw = f.pw, ph = f.ph;
  std::string svg;
  for (double v : Ticks(f.lo, f.hi, f.y_step)) {
    svg += Line(left, f.Y(v), left + pw, f.Y(v), "stroke=\"#e4e4e4\"");
    svg += Text(left - 6, f.Y(v) + 4, Fmt(f.y_step < 0.1 ? "%.2f" : "%.1f", v), "end");
  }
  std::vector<double> xticks;
  if (ks.size() <= 12) {
    for (int k : ks) xticks.push_back(static_cast<double>(k));
  } else {
    const double step = std::max(1.0, NiceStep(f.kmax - f.kmin, 8));
    xticks = Ticks(std::ceil(f.kmin / step) * step, f.kmax, step);
  }
  for (double k : xticks) {
    svg += Line(f.X(k), top + ph, f.X(k), top + ph + 5, "stroke=\"#444\"");
    svg += Text(f.X(k), top + ph + 18, Fmt("%.0f", k), "middle");
  }
  svg += Line(left, top, left, top + ph, "stroke=\"#444\"");
  svg += Line(left, top + ph, left + pw, top + ph, "stroke=\"#444\"");
  svg += Text(left + pw / 2, top + ph + 38, "number of questions k", "middle", 12);
  svg += Text(16, top + ph / 2, "AUC (mean over splits, band = ±sd)", "middle", 12,
              " transform=\"rotate(-90 16 " + N(top + ph / 2) + ")\"");
  return svg;
}

// The dashed corpus_all line.
std::string AucReference(const AucFrame& f, const EvaluationRow& corpus_all) {
  const double y = f.Y(corpus_all.auc.mean);
  return "<line class=\"reference\" x1=\"" + N(f.left) + "\" y1=\"" + N(y) + "\" x2=\"" +
         N(f.left + f.pw) + "\" y2=\"" + N(y) +
         "\" stroke=\"#333\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"><title>" +
         HtmlEscape("corpus, all turns: AUC " +
                    Fmt("%.3f ± %.3f", corpus_all.auc.mean, corpus_all.auc.sd)) +
         "</title></line>\n";
}

// The mean ± sd band of one policy.
std::string AucBand(const AucFrame& f, const AucSeries& s) {
  std::string pts;
  for (const EvaluationRow* r : s.points)
    pts += N(f.X(static_cast<double>(r->k))) + "," + N(f.Y(r->auc.mean + r->auc.sd)) + " ";
  for (std::size_t i = s.points.size(); i-- > 0;) {
    const EvaluationRow* r = s.points[i];
    pts += N(f.X(static_cast<double>(r->k))) + "," + N(f.Y(r->auc.mean - r->auc.sd)) + " ";
  }
  pts.pop_back();
  return "<polygon class=\"band\" data-policy=\"" + HtmlEscape(s.policy->name) + "\" points=\"" +
         pts + "\" fill=\"" + s.policy->colour + "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
}

// The mean line of one policy and a dot per k with its figure.
std::string AucLine(const AucFrame& f, const AucSeries& s) {
  std::string pts, dots;
  for (const EvaluationRow* r : s.points) {
    const double x = f.X(static_cast<double>(r->k)), y = f.Y(r->auc.mean);
    pts += (pts.empty() ? "" : " ") + N(x) + "," + N(y);
    dots += "<circle cx=\"" + N(x) + "\" cy=\"" + N(y) + "\" r=\"3\" fill=\"" + s.policy->colour +
            "\"><title>" +
            HtmlEscape(std::string(s.policy->label) + ", k=" + std::to_string(r->k) + ": AUC " +
                       Fmt("%.3f ± %.3f", r->auc.mean, r->auc.sd)) +
            "</title></circle>\n";
  }
  return "<polyline class=\"auc-line\" data-policy=\"" + HtmlEscape(s.policy->name) +
         "\" points=\"" + pts + "\" fill=\"none\" stroke=\"" + s.policy->colour +
         "\" stroke-width=\"2\"/>\n" + dots;
}

std::string AucLegend(const AucFrame& f, const std::vector<AucSeries>& series, bool corpus_all) {
  std::string svg;
  double ly = f.top + 10;
  const double lx = f.left + f.pw + 24;
  for (const AucSeries& s : series) {
    svg += "<rect x=\"" + N(lx) + "\" y=\"" + N(ly - 6) + "\" width=\"22\" height=\"12\" fill=\"" +
           s.policy->colour + "\" fill-opacity=\"0.15\"/>";
    svg += Line(lx, ly, lx + 22, ly,
                std::string("stroke=\"") + s.policy->colour + "\" stroke-width=\"2\"");
    svg += Text(lx + 28, ly + 4, HtmlEscape(s.policy->label), "start", 12);
    ly += 20;
  }
  if (corpus_all) {
    svg +=
        Line(lx, ly, lx + 22, ly, "stroke=\"#333\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"");
    svg += Text(lx + 28, ly + 4, "corpus, all turns", "start", 12);
  }
  return svg;
}

// Mean AUC against k, one line per policy with an sd band, and corpus_all as a
// dashed reference line.
std::string AucChart(const EvaluationResult& e) {
  std::vector<int> ks;
  const std::vector<AucSeries> series = CollectSeries(e, &ks);
  const EvaluationRow* corpus_all = nullptr;
  for (const EvaluationRow& r : e.rows)
    if (r.policy == "corpus_all") corpus_all = &r;
  if (series.empty() && !corpus_all) return "<p class=\"note\">No rows to plot.</p>\n";
  const AucFrame f = FrameFor(series, corpus_all, ks);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"auc-chart\" width=\"" +
                    N(f.width()) + "\" height=\"" + N(f.height()) + "\" viewBox=\"0 0 " +
                    N(f.width()) + " " + N(f.height()) +
                    "\" role=\"img\" aria-label=\"AUC vs number of questions k\">\n"
                    "<title>AUC vs number of questions k</title>\n";
  svg += AucAxes(f, ks);
  if (corpus_all) svg += AucReference(f, *corpus_all);
  for (const AucSeries& s : series) svg += AucBand(f, s);  // bands first, lines on top
  for (const AucSeries& s : series) svg += AucLine(f, s);
  return svg + AucLegend(f, series, corpus_all != nullptr) + "</svg>\n";
}

// The histogram's bins over [lo, hi] (the values and the mean inside) and
// its count scale.
struct MseBins {
  static constexpr int kBins = 10;
  double lo = 0, hi = 0, bw = 0, ystep = 1, ytop = 1;
  std::vector<int> counts;
  static constexpr double left = 50, top = 24, pw = 500, ph = 220;
  double width() const { return left + pw + 30; }
  double height() const { return top + ph + 50; }
  double X(double x) const { return left + (x - lo) / (hi - lo) * pw; }
  double Y(double c) const { return top + ph - c / ytop * ph; }
};

MseBins BinMse(const std::vector<double>& v, double mean) {
  MseBins h;
  h.lo = std::min(*std::min_element(v.begin(), v.end()), mean);
  h.hi = std::max(*std::max_element(v.begin(), v.end()), mean);
  if (h.hi - h.lo < 1e-12) {
    const double pad = std::max(0.05, std::fabs(h.lo) * 0.1);
    h.lo -= pad;
    h.hi += pad;
  }
  h.lo = std::max(0.0, h.lo);
  h.bw = (h.hi - h.lo) / MseBins::kBins;
  h.counts.assign(MseBins::kBins, 0);
  for (double x : v) {
    const int b = static_cast<int>((x - h.lo) / h.bw);
    h.counts[static_cast<std::size_t>(std::clamp(b, 0, MseBins::kBins - 1))]++;
  }
  const int cmax = *std::max_element(h.counts.begin(), h.counts.end());
  h.ystep = std::max(1.0, std::ceil(cmax / 5.0));
  h.ytop = std::max(1.0, std::ceil(cmax / h.ystep) * h.ystep);
  return h;
}

// Count grid lines and one bar per bin with its range and count.
std::string MseBars(const MseBins& h) {
  std::string svg;
  for (double c : Ticks(0, h.ytop, h.ystep)) {
    svg += Line(h.left, h.Y(c), h.left + h.pw, h.Y(c), "stroke=\"#e4e4e4\"");
    svg += Text(h.left - 6, h.Y(c) + 4, Fmt("%.0f", c), "end");
  }
  for (int b = 0; b < MseBins::kBins; ++b) {
    const double x0 = h.lo + b * h.bw, x1 = x0 + h.bw;
    const int c = h.counts[static_cast<std::size_t>(b)];
    svg += "<rect class=\"bin\" x=\"" + N(h.X(x0) + 1) + "\" y=\"" + N(h.Y(c)) + "\" width=\"" +
           N(std::max(0.0, h.X(x1) - h.X(x0) - 2)) + "\" height=\"" + N(h.Y(0) - h.Y(c)) +
           "\" fill=\"#4e79a7\"><title>" + Fmt("MSE %.4f–", x0) + Fmt("%.4f: ", x1) +
           std::to_string(c) + " participant" + (c == 1 ? "" : "s") + "</title></rect>\n";
  }
  return svg;
}

// MSE ticks, axes and labels, and the mean as a dashed line.
std::string MseAxes(const MseBins& h, double mean) {
  const double left = h.left, top = h.top, pw = h.pw, ph = h.ph;
  std::string svg;
  for (int b = 0; b <= MseBins::kBins; b += 2) {
    const double x = h.lo + b * h.bw;
    svg += Line(h.X(x), top + ph, h.X(x), top + ph + 5, "stroke=\"#444\"");
    svg += Text(h.X(x), top + ph + 18, Fmt("%.3g", x), "middle");
  }
  svg += Line(left, top, left, top + ph, "stroke=\"#444\"");
  svg += Line(left, top + ph, left + pw, top + ph, "stroke=\"#444\"");
  svg +=
      Text(left + pw / 2, top + ph + 38, "per-turn MSE of the held-out conversation", "middle", 12);
  svg += Text(14, top + ph / 2, "participants", "middle", 12,
              " transform=\"rotate(-90 14 " + N(top + ph / 2) + ")\"");
  const double xm = h.X(mean);
  svg += "<line class=\"mean\" x1=\"" + N(xm) + "\" y1=\"" + N(top - 4) + "\" x2=\"" + N(xm) +
         "\" y2=\"" + N(top + ph) +
         "\" stroke=\"#e15759\" stroke-width=\"2\" stroke-dasharray=\"5 3\"><title>" +
         Fmt("mean MSE %.4f", mean) + "</title></line>\n";
  svg += Text(xm + 4, top + 6, Fmt("mean %.3f", mean), "start", 11, " fill=\"#e15759\"");
  return svg;
}

// Histogram of per-participant simulator MSE with the mean marked.
std::string MseHistogram(const EvaluationResult& e) {
  std::vector<double> v;
  for (const SimulatorEvalParticipant& p : e.simulator_evaluation.per_participant)
    v.push_back(p.mse);
  const MeanSdStat& mse = e.simulator_evaluation.mse;
  if (v.empty()) return "<p class=\"note\">No participant evaluated: no histogram.</p>\n";
  const MseBins h = BinMse(v, mse.mean);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"mse-histogram\" width=\"" +
                    N(h.width()) + "\" height=\"" + N(h.height()) + "\" viewBox=\"0 0 " +
                    N(h.width()) + " " + N(h.height()) +
                    "\" role=\"img\" aria-label=\"Histogram of per-participant simulator MSE\">\n"
                    "<title>Histogram of per-participant simulator MSE</title>\n";
  return svg + MseBars(h) + MseAxes(h, mse.mean) + "</svg>\n";
}

std::string Pm(const MeanSdStat& s) { return Fmt("%.3f &plusmn; %.3f", s.mean, s.sd); }
std::string Pct(double f) { return Fmt("%.1f%%", 100 * f); }

std::string RowTables(const EvaluationResult& e) {
  std::string h;
  std::string current;
  bool open = false;
  for (const EvaluationRow& r : e.rows) {
    if (!open || r.policy != current) {
      if (open) h += "</tbody></table>\n";
      current = r.policy;
      open = true;
      const char* title = PolicyTitle(r.policy);
      h += "<h3>" + HtmlEscape(title ? title : r.policy) +
           "</h3>\n<table class=\"rows\" data-policy=\"" + HtmlEscape(r.policy) +
           "\"><thead><tr><th>k</th>";
      for (const char* t : kMetricTitles) h += std::string("<th>") + t + "</th>";
      h += "</tr></thead><tbody>\n";
    }
    h += "<tr><td>" + (r.policy == "corpus_all" ? std::string("all") : std::to_string(r.k)) +
         "</td>";
    for (const MeanSdStat& m : Metrics(r)) h += "<td>" + Pm(m) + "</td>";
    h += "</tr>\n";
  }
  if (open) h += "</tbody></table>\n";
  return h;
}

std::string QuestionCell(const QuestionCount& q) {
  std::string s = "<td class=\"l\"><code>" + HtmlEscape(q.question) + "</code>";
  if (!q.text.empty()) s += "<br><span class=\"note\">" + HtmlEscape(q.text) + "</span>";
  return s + "</td>";
}

std::string SimulatorSection(const EvaluationResult& e) {
  const SimulatorEvaluation& se = e.simulator_evaluation;
  std::string h = "<h2>User simulators (last conversation held out)</h2>\n" + MseHistogram(e) +
                  "<table class=\"summary\"><tbody>\n<tr><td>Participants evaluated</td><td>" +
                  std::to_string(se.participants_evaluated) +
                  "</td></tr>\n<tr><td>Skipped (one conversation)</td><td>" +
                  std::to_string(se.skipped_single_conversation) +
                  "</td></tr>\n<tr><td>Per-turn MSE (mean &plusmn; sd)</td><td>" +
                  Fmt("%.4f &plusmn; %.4f", se.mse.mean, se.mse.sd) +
                  "</td></tr>\n<tr><td>Median MSE</td><td>" + Fmt("%.4f", se.median_mse) +
                  "</td></tr>\n<tr><td>Per-question-mean baseline MSE (mean &plusmn; sd)</td><td>" +
                  Fmt("%.4f &plusmn; %.4f", se.baseline_mse.mean, se.baseline_mse.sd) +
                  "</td></tr>\n";
  h += "<tr><td>Target variance</td><td>" + Fmt("%.4f", se.target_variance) + "</td></tr>\n";
  h += "<tr><td>MSE / target variance</td><td>" + Fmt("%.3f", se.relative_to_variance) +
       "</td></tr>\n<tr><td>MSE / baseline</td><td>" + Fmt("%.3f", se.relative_to_baseline) +
       "</td></tr>\n<tr><td>Held-out turns with a question unseen in training</td><td>" +
       Fmt("%.1f%% &plusmn; %.1f%%", 100 * se.unseen_question_share.mean,
           100 * se.unseen_question_share.sd) +
       "</td></tr>\n</tbody></table>\n";
  return h;
}

std::string PolicySection(const EvaluationResult& e) {
  const PolicySummary& pol = e.policy;
  std::string h =
      "<h2>Policy (T=" + std::to_string(pol.budget) +
      " agent on test participants)</h2>\n<table class=\"summary\"><tbody>\n"
      "<tr><td>Episodes</td><td>" +
      std::to_string(pol.episodes) + "</td></tr>\n<tr><td>Mean length (questions)</td><td>" +
      Fmt("%.1f", pol.mean_length) + "</td></tr>\n<tr><td>Goodbye before the budget</td><td>" +
      std::to_string(pol.goodbye_early) + " (" + Pct(pol.goodbye_early_rate) +
      ")</td></tr>\n<tr><td>Asked questions the participant never answered in the "
      "corpus</td><td>" +
      Pct(pol.unseen_question_rate) + "</td></tr>\n</tbody></table>\n";
  h += "<table class=\"windows\"><caption>Most frequent questions by turn window</caption>"
       "<thead><tr><th>Turns</th><th class=\"l\">Question</th><th>Count</th></tr></thead><tbody>\n";
  for (const TurnWindow& w : pol.windows) {
    const std::string turns = HtmlEscape(w.turns);
    if (w.top.empty()) {
      h += "<tr><td>" + turns + "</td><td class=\"l\">&mdash;</td><td></td></tr>\n";
      continue;
    }
    for (std::size_t i = 0; i < w.top.size(); ++i) {
      h += "<tr>";
      if (i == 0) h += "<td rowspan=\"" + std::to_string(w.top.size()) + "\">" + turns + "</td>";
      h += QuestionCell(w.top[i]) + "<td>" + std::to_string(w.top[i].count) + "</td></tr>\n";
    }
  }
  h += "</tbody></table>\n";
  h += "<table class=\"last15\"><caption>Last 15 turns, top 10</caption><thead><tr><th>#</th>"
       "<th class=\"l\">Question</th><th class=\"l\">Category</th><th>Count</th></tr></thead>"
       "<tbody>\n";
  for (std::size_t i = 0; i < pol.last15_top10.size(); ++i)
    h += "<tr><td>" + std::to_string(i + 1) + "</td>" + QuestionCell(pol.last15_top10[i]) +
         "<td class=\"l\">" + HtmlEscape(pol.last15_top10[i].category) + "</td><td>" +
         std::to_string(pol.last15_top10[i].count) + "</td></tr>\n";
  if (pol.last15_top10.empty()) h += "<tr><td colspan=\"4\">&mdash;</td></tr>\n";
  h += "</tbody></table>\n";
  h += "<table class=\"ranked\"><caption>Ranked order (split 0), top 10 by univariate AUC"
       "</caption><thead><tr><th>#</th><th class=\"l\">Question</th><th>AUC</th></tr></thead>"
       "<tbody>\n";
  for (std::size_t i = 0; i < e.ranked_order_split0_top10.size(); ++i)
    h += "<tr><td>" + std::to_string(i + 1) + "</td><td class=\"l\"><code>" +
         HtmlEscape(e.ranked_order_split0_top10[i].question) + "</code></td><td>" +
         Fmt("%.3f", e.ranked_order_split0_top10[i].auc) + "</td></tr>\n";
  if (e.ranked_order_split0_top10.empty()) h += "<tr><td colspan=\"3\">&mdash;</td></tr>\n";
  return h + "</tbody></table>\n";
}

std::string TrainingSection(const EvaluationResult& e) {
  std::string h =
      "<h2>Agent training</h2>\n<table class=\"training\"><thead><tr><th>Split</th>"
      "<th>Budget T</th><th>Episodes</th><th>Steps</th><th>Steps/s</th><th>Seconds</th>"
      "<th>Final mean return</th><th>Final accuracy</th></tr></thead><tbody>\n";
  for (const AgentTrainingRow& t : e.training)
    h += "<tr><td>" + std::to_string(t.split) + "</td><td>" + std::to_string(t.budget) +
         "</td><td>" + std::to_string(t.episodes) + "</td><td>" + std::to_string(t.steps) +
         "</td><td>" + Fmt("%.0f", t.steps_per_second) + "</td><td>" + Fmt("%.2f", t.seconds) +
         "</td><td>" + Fmt("%.1f", t.final_mean_return) + "</td><td>" +
         Fmt("%.3f", t.final_accuracy) + "</td></tr>\n";
  if (e.training.empty()) h += "<tr><td colspan=\"8\">&mdash;</td></tr>\n";
  return h + "</tbody></table>\n";
}

std::string Page(const EvaluationResult& e) {
  std::string h = report_internal::HtmlPageStart(
      "Screener agent evaluation",
      "th.l,td.l{text-align:left}table{margin-bottom:1.5em}h3{margin-top:1.4em}"
      "table.provenance td:first-child{color:#555}svg{display:block;margin:0.5em 0 1em}");
  h += "<h1>Agent evaluation</h1>\n<p class=\"note\">" + HtmlEscape(Summary(e)) +
       ". Mean &plusmn; sd over splits; MCI is the positive class.</p>\n";
  h += "<table class=\"provenance\"><caption>Provenance</caption><tbody>\n";
  for (const auto& [label, value] : Provenance(e))
    h += "<tr><td>" + HtmlEscape(label) + "</td><td class=\"l\">" + HtmlEscape(value) +
         "</td></tr>\n";
  h += "</tbody></table>\n<h2>AUC vs number of questions k</h2>\n" + AucChart(e);
  h += "<h2>Results by policy</h2>\n" + RowTables(e);
  h += SimulatorSection(e) + PolicySection(e) + TrainingSection(e);
  return h + "</body></html>\n";
}

}  // namespace

std::string RenderEvaluationHtml(const EvaluationResult& result) { return Page(result); }

}  // namespace screener
