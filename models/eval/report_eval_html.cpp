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

// Round step of about range/target.
double NiceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag + 1e-12) return m * mag;
  return 10 * mag;
}

// Mean AUC against k, one line per policy with an sd band, and corpus_all as a
// dashed reference line.
std::string AucChart(const EvaluationResult& e) {
  struct Series {
    const ChartPolicy* policy;
    std::vector<const EvaluationRow*> points;
  };
  std::vector<Series> series;
  const EvaluationRow* corpus_all = nullptr;
  std::vector<int> ks;
  for (const ChartPolicy& cp : kChartPolicies) {
    Series s{&cp, {}};
    for (const EvaluationRow& r : e.rows)
      if (r.policy == cp.name) {
        s.points.push_back(&r);
        ks.push_back(r.k);
      }
    std::stable_sort(s.points.begin(), s.points.end(),
                     [](const EvaluationRow* a, const EvaluationRow* b) { return a->k < b->k; });
    if (!s.points.empty()) series.push_back(std::move(s));
  }
  for (const EvaluationRow& r : e.rows)
    if (r.policy == "corpus_all") corpus_all = &r;
  if (series.empty() && !corpus_all) return "<p class=\"note\">No rows to plot.</p>\n";
  std::sort(ks.begin(), ks.end());
  ks.erase(std::unique(ks.begin(), ks.end()), ks.end());

  // Scales.
  double kmin = ks.empty() ? 0 : static_cast<double>(ks.front());
  double kmax = ks.empty() ? 1 : static_cast<double>(ks.back());
  if (kmax <= kmin) kmin -= 1, kmax += 1;
  double lo = 1, hi = 0;
  auto extend = [&](double v) {
    v = std::clamp(v, 0.0, 1.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (const Series& s : series)
    for (const EvaluationRow* r : s.points) {
      extend(r->auc.mean - r->auc.sd);
      extend(r->auc.mean + r->auc.sd);
    }
  if (corpus_all) extend(corpus_all->auc.mean);
  lo = std::max(0.0, std::floor(lo * 10 - 1e-9) / 10);
  hi = std::min(1.0, std::ceil(hi * 10 + 1e-9) / 10);
  if (hi - lo < 0.2) {
    hi = std::min(1.0, lo + 0.2);
    lo = hi - 0.2;
  }
  const double y_step = hi - lo > 0.35 ? 0.1 : 0.05;

  const double left = 60, top = 20, pw = 520, ph = 300, legend_w = 240;
  const double width = left + pw + 20 + legend_w, height = top + ph + 50;
  auto x_of = [&](double k) { return left + 10 + (k - kmin) / (kmax - kmin) * (pw - 20); };
  auto y_of = [&](double v) { return top + (hi - std::clamp(v, 0.0, 1.0)) / (hi - lo) * ph; };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"auc-chart\" width=\"" +
                    N(width) + "\" height=\"" + N(height) + "\" viewBox=\"0 0 " + N(width) + " " +
                    N(height) +
                    "\" role=\"img\" aria-label=\"AUC vs number of questions k\">\n"
                    "<title>AUC vs number of questions k</title>\n";
  // Grid and y ticks.
  for (double v = lo; v <= hi + 1e-9; v += y_step) {
    svg += Line(left, y_of(v), left + pw, y_of(v), "stroke=\"#e4e4e4\"");
    svg += Text(left - 6, y_of(v) + 4, Fmt(y_step < 0.1 ? "%.2f" : "%.1f", v), "end");
  }
  // x ticks: every k when few, else round steps.
  std::vector<double> xticks;
  if (ks.size() <= 12) {
    for (int k : ks) xticks.push_back(static_cast<double>(k));
  } else {
    const double step = std::max(1.0, NiceStep(kmax - kmin, 8));
    for (double k = std::ceil(kmin / step) * step; k <= kmax + 1e-9; k += step) xticks.push_back(k);
  }
  for (double k : xticks) {
    svg += Line(x_of(k), top + ph, x_of(k), top + ph + 5, "stroke=\"#444\"");
    svg += Text(x_of(k), top + ph + 18, Fmt("%.0f", k), "middle");
  }
  svg += Line(left, top, left, top + ph, "stroke=\"#444\"");
  svg += Line(left, top + ph, left + pw, top + ph, "stroke=\"#444\"");
  svg += Text(left + pw / 2, top + ph + 38, "number of questions k", "middle", 12);
  svg += Text(16, top + ph / 2, "AUC (mean over splits, band = ±sd)", "middle", 12,
              " transform=\"rotate(-90 16 " + N(top + ph / 2) + ")\"");

  // corpus_all reference.
  if (corpus_all) {
    const double y = y_of(corpus_all->auc.mean);
    svg += "<line class=\"reference\" x1=\"" + N(left) + "\" y1=\"" + N(y) + "\" x2=\"" +
           N(left + pw) + "\" y2=\"" + N(y) +
           "\" stroke=\"#333\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"><title>" +
           HtmlEscape("corpus, all turns: AUC " +
                      Fmt("%.3f ± %.3f", corpus_all->auc.mean, corpus_all->auc.sd)) +
           "</title></line>\n";
  }
  // Bands first, then lines and points on top.
  for (const Series& s : series) {
    std::string pts;
    for (const EvaluationRow* r : s.points)
      pts += N(x_of(static_cast<double>(r->k))) + "," + N(y_of(r->auc.mean + r->auc.sd)) + " ";
    for (auto it = s.points.rbegin(); it != s.points.rend(); ++it)
      pts += N(x_of(static_cast<double>((*it)->k))) + "," +
             N(y_of((*it)->auc.mean - (*it)->auc.sd)) + " ";
    pts.pop_back();
    svg += "<polygon class=\"band\" data-policy=\"" + HtmlEscape(s.policy->name) + "\" points=\"" +
           pts + "\" fill=\"" + s.policy->colour + "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
  }
  for (const Series& s : series) {
    std::string pts, dots;
    for (const EvaluationRow* r : s.points) {
      const double x = x_of(static_cast<double>(r->k)), y = y_of(r->auc.mean);
      pts += (pts.empty() ? "" : " ") + N(x) + "," + N(y);
      dots += "<circle cx=\"" + N(x) + "\" cy=\"" + N(y) + "\" r=\"3\" fill=\"" + s.policy->colour +
              "\"><title>" +
              HtmlEscape(std::string(s.policy->label) + ", k=" + std::to_string(r->k) + ": AUC " +
                         Fmt("%.3f ± %.3f", r->auc.mean, r->auc.sd)) +
              "</title></circle>\n";
    }
    svg += "<polyline class=\"auc-line\" data-policy=\"" + HtmlEscape(s.policy->name) +
           "\" points=\"" + pts + "\" fill=\"none\" stroke=\"" + s.policy->colour +
           "\" stroke-width=\"2\"/>\n" + dots;
  }
  // Legend.
  double ly = top + 10;
  const double lx = left + pw + 24;
  for (const Series& s : series) {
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
  return svg + "</svg>\n";
}

// Histogram of per-participant simulator MSE with the mean (and the baseline's
// mean) marked.
std::string MseHistogram(const EvaluationResult& e) {
  std::vector<double> v;
  for (const SimulatorEvalParticipant& p : e.simulator_evaluation.per_participant)
    v.push_back(p.mse);
  const MeanSdStat& mse = e.simulator_evaluation.mse;
  if (v.empty()) return "<p class=\"note\">No participant evaluated: no histogram.</p>\n";
  constexpr int kBins = 10;
  double lo = *std::min_element(v.begin(), v.end());
  double hi = *std::max_element(v.begin(), v.end());
  lo = std::min(lo, mse.mean);
  hi = std::max(hi, mse.mean);
  if (hi - lo < 1e-12) {
    const double pad = std::max(0.05, std::fabs(lo) * 0.1);
    lo -= pad;
    hi += pad;
  }
  lo = std::max(0.0, lo);
  const double bw = (hi - lo) / kBins;
  std::vector<int> counts(kBins, 0);
  for (double x : v) {
    int b = static_cast<int>((x - lo) / bw);
    counts[static_cast<std::size_t>(std::clamp(b, 0, kBins - 1))]++;
  }
  const int cmax = *std::max_element(counts.begin(), counts.end());
  const double ystep = std::max(1.0, std::ceil(cmax / 5.0));
  const double ytop = std::max(1.0, std::ceil(cmax / ystep) * ystep);

  const double left = 50, top = 24, pw = 500, ph = 220;
  const double width = left + pw + 30, height = top + ph + 50;
  auto x_of = [&](double x) { return left + (x - lo) / (hi - lo) * pw; };
  auto y_of = [&](double c) { return top + ph - c / ytop * ph; };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"mse-histogram\" width=\"" +
                    N(width) + "\" height=\"" + N(height) + "\" viewBox=\"0 0 " + N(width) + " " +
                    N(height) +
                    "\" role=\"img\" aria-label=\"Histogram of per-participant simulator MSE\">\n"
                    "<title>Histogram of per-participant simulator MSE</title>\n";
  for (double c = 0; c <= ytop + 1e-9; c += ystep) {
    svg += Line(left, y_of(c), left + pw, y_of(c), "stroke=\"#e4e4e4\"");
    svg += Text(left - 6, y_of(c) + 4, Fmt("%.0f", c), "end");
  }
  for (int b = 0; b < kBins; ++b) {
    const double x0 = lo + b * bw, x1 = x0 + bw;
    const int c = counts[static_cast<std::size_t>(b)];
    svg += "<rect class=\"bin\" x=\"" + N(x_of(x0) + 1) + "\" y=\"" + N(y_of(c)) + "\" width=\"" +
           N(std::max(0.0, x_of(x1) - x_of(x0) - 2)) + "\" height=\"" + N(y_of(0) - y_of(c)) +
           "\" fill=\"#4e79a7\"><title>" + Fmt("MSE %.4f–", x0) + Fmt("%.4f: ", x1) +
           std::to_string(c) + " participant" + (c == 1 ? "" : "s") + "</title></rect>\n";
  }
  for (int b = 0; b <= kBins; b += 2) {
    const double x = lo + b * bw;
    svg += Line(x_of(x), top + ph, x_of(x), top + ph + 5, "stroke=\"#444\"");
    svg += Text(x_of(x), top + ph + 18, Fmt("%.3g", x), "middle");
  }
  svg += Line(left, top, left, top + ph, "stroke=\"#444\"");
  svg += Line(left, top + ph, left + pw, top + ph, "stroke=\"#444\"");
  svg +=
      Text(left + pw / 2, top + ph + 38, "per-turn MSE of the held-out conversation", "middle", 12);
  svg += Text(14, top + ph / 2, "participants", "middle", 12,
              " transform=\"rotate(-90 14 " + N(top + ph / 2) + ")\"");
  const double xm = x_of(mse.mean);
  svg += "<line class=\"mean\" x1=\"" + N(xm) + "\" y1=\"" + N(top - 4) + "\" x2=\"" + N(xm) +
         "\" y2=\"" + N(top + ph) +
         "\" stroke=\"#e15759\" stroke-width=\"2\" stroke-dasharray=\"5 3\"><title>" +
         Fmt("mean MSE %.4f", mse.mean) + "</title></line>\n";
  svg += Text(xm + 4, top + 6, Fmt("mean %.3f", mse.mean), "start", 11, " fill=\"#e15759\"");
  return svg + "</svg>\n";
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
