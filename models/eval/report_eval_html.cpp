// HTML rendering of evaluation documents (schema/evaluation.schema.json): a
// self-contained page (inline CSS and SVG, no scripts or external resources)
// with the provenance, AUC against k, the rows per policy, the simulator
// evaluation with an MSE histogram, the policy tables and the agent training.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/eval/report.h"
#include "models/eval/report_util.h"

namespace screener {
namespace {

using json = nlohmann::json;
using report_internal::Fmt;
using report_internal::HtmlEscape;
using report_internal::PolicyTitle;

// ------------------------------------------------------------ reading
// Field access that names the offending field (dotted path) when it is
// missing or of the wrong type.
struct FieldError {
  std::string message;
};

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

const json& Field(const json& obj, const std::string& path, const char* key) {
  if (!obj.is_object())
    throw FieldError{(path.empty() ? std::string("the document") : "'" + path + "'") +
                     " is not an object"};
  auto it = obj.find(key);
  if (it == obj.end()) throw FieldError{"missing field '" + Join(path, key) + "'"};
  return *it;
}

bool Has(const json& obj, const char* key) { return obj.is_object() && obj.contains(key); }

double Number(const json& obj, const std::string& path, const char* key) {
  const json& v = Field(obj, path, key);
  if (!v.is_number()) throw FieldError{"field '" + Join(path, key) + "' is not a number"};
  return v.get<double>();
}

long long Integer(const json& obj, const std::string& path, const char* key) {
  const json& v = Field(obj, path, key);
  if (!v.is_number_integer()) throw FieldError{"field '" + Join(path, key) + "' is not an integer"};
  return v.get<long long>();
}

// An integer of any width (e.g. a 64-bit seed) as text.
std::string IntegerText(const json& obj, const std::string& path, const char* key) {
  const json& v = Field(obj, path, key);
  if (!v.is_number_integer()) throw FieldError{"field '" + Join(path, key) + "' is not an integer"};
  return v.dump();
}

std::string String(const json& obj, const std::string& path, const char* key) {
  const json& v = Field(obj, path, key);
  if (!v.is_string()) throw FieldError{"field '" + Join(path, key) + "' is not a string"};
  return v.get<std::string>();
}

const json& Array(const json& obj, const std::string& path, const char* key) {
  const json& v = Field(obj, path, key);
  if (!v.is_array()) throw FieldError{"field '" + Join(path, key) + "' is not an array"};
  return v;
}

const json& Object(const json& obj, const std::string& path, const char* key) {
  const json& v = Field(obj, path, key);
  if (!v.is_object()) throw FieldError{"field '" + Join(path, key) + "' is not an object"};
  return v;
}

std::string Index(const std::string& path, const char* key, std::size_t i) {
  return Join(path, key) + "[" + std::to_string(i) + "]";
}

// A scalar as display text (strings unquoted).
std::string Scalar(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// ------------------------------------------------------------ the document
struct Stat {
  double mean = 0, sd = 0;
};

Stat ReadStat(const json& obj, const std::string& path, const char* key) {
  const json& m = Object(obj, path, key);
  const std::string p = Join(path, key);
  return {Number(m, p, "mean"), Number(m, p, "sd")};
}

constexpr const char* kMetricKeys[4] = {"auc", "sensitivity", "specificity", "f1"};
constexpr const char* kMetricTitles[4] = {"AUC", "Sensitivity", "Specificity", "F1"};

struct Row {
  std::string policy;
  long long k = 0;
  Stat metric[4];
  std::size_t splits = 0;
};

struct QuestionCount {
  std::string question, category, text;
  long long count = 0;
};

struct Window {
  std::string turns;
  std::vector<QuestionCount> top;
};

struct TrainingRow {
  long long split = 0, budget = 0, episodes = 0, steps = 0;
  double steps_per_second = 0, final_mean_return = 0, final_accuracy = 0, seconds = -1;
};

struct Evaluation {
  std::vector<std::pair<std::string, std::string>> provenance;  // label, text (unescaped)
  std::string summary;                                          // one-line description
  std::vector<Row> rows;
  // Simulator evaluation.
  long long sim_evaluated = 0, sim_skipped = 0;
  Stat mse, baseline_mse, unseen_share;
  double median_mse = 0, target_variance = -1, relative_to_variance = 0, relative_to_baseline = 0;
  std::vector<double> participant_mse;
  // Policy.
  long long budget = 0, episodes = 0, goodbye_early = 0;
  double goodbye_early_rate = 0, mean_length = 0, unseen_question_rate = 0;
  std::vector<Window> windows;
  std::vector<QuestionCount> last15;
  std::vector<std::pair<std::string, double>> ranked;
  std::vector<TrainingRow> training;
};

std::vector<QuestionCount> ReadQuestionCounts(const json& arr, const std::string& path) {
  std::vector<QuestionCount> out;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    QuestionCount q;
    q.question = String(arr[i], p, "question");
    q.count = Integer(arr[i], p, "count");
    if (Has(arr[i], "category")) q.category = String(arr[i], p, "category");
    if (Has(arr[i], "text")) q.text = String(arr[i], p, "text");
    out.push_back(std::move(q));
  }
  return out;
}

std::string IntList(const json& arr) {
  std::string s;
  for (const auto& v : arr) s += (s.empty() ? "" : ", ") + Scalar(v);
  return s;
}

Evaluation Read(const json& doc) {
  Evaluation e;
  const std::string format = String(doc, "", "format");
  if (format != "screener.evaluation/1")
    throw FieldError{"not an evaluation document (format \"" + format + "\")"};

  // Provenance.
  const json& options = Object(doc, "", "options");
  const json& dqn = Object(options, "options", "dqn");
  const json& splits = Object(doc, "", "splits");
  const long long participants = Integer(doc, "", "participants");
  const long long mci = Integer(doc, "", "mci");
  const std::string encoder_id = String(doc, "", "encoder_id");
  const std::string classifier = String(options, "options", "classifier");
  const std::string profile = String(options, "options", "profile");
  const std::string masking = String(dqn, "options.dqn", "masking");
  const long long split_count = Integer(splits, "splits", "count");
  const double test_fraction = Number(splits, "splits", "test_fraction");
  const std::string split_seed = IntegerText(splits, "splits", "seed");
  const std::string corpus_sha = String(doc, "", "corpus_sha256");
  const json& versions = Object(doc, "", "versions");
  auto& pv = e.provenance;
  pv.emplace_back("Encoder", encoder_id);
  pv.emplace_back("Classifier", classifier);
  pv.emplace_back("Profile", profile);
  pv.emplace_back("Q-value masking", masking);
  pv.emplace_back("Splits", std::to_string(split_count) + " stratified (" +
                                Fmt("%.0f%% test", 100.0 * test_fraction) + "), seed " +
                                split_seed);
  std::string parts = std::to_string(participants) + " (" + std::to_string(mci) + " MCI, " +
                      std::to_string(participants - mci) + " NL)";
  if (Has(doc, "unlabelled_skipped"))
    parts += ", " + std::to_string(Integer(doc, "", "unlabelled_skipped")) + " unlabelled skipped";
  pv.emplace_back("Participants", parts);
  if (Has(doc, "ks")) pv.emplace_back("k values", IntList(Array(doc, "", "ks")));
  if (Has(doc, "rl_budgets"))
    pv.emplace_back("RL budgets T", IntList(Array(doc, "", "rl_budgets")));
  pv.emplace_back("Corpus SHA-256", corpus_sha.substr(0, 12) + "…");
  if (Has(doc, "catalogue_sha256"))
    pv.emplace_back("Catalogue SHA-256", String(doc, "", "catalogue_sha256").substr(0, 12) + "…");
  std::string vs;
  for (const auto& [name, value] : versions.items())
    vs += (vs.empty() ? "" : ", ") + name + " " + Scalar(value);
  pv.emplace_back("Versions", vs);
  if (Has(doc, "seconds")) pv.emplace_back("Run time", Fmt("%.1f s", Number(doc, "", "seconds")));
  e.summary = std::to_string(participants) + " participants (" + std::to_string(mci) + " MCI), " +
              std::to_string(split_count) + " stratified splits, encoder " + encoder_id +
              ", classifier " + classifier + ", profile " + profile + ", masking " + masking;

  // Rows.
  const json& rows = Array(doc, "", "rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string p = Index("", "rows", i);
    Row r;
    r.policy = String(rows[i], p, "policy");
    r.k = Integer(rows[i], p, "k");
    for (int m = 0; m < 4; ++m) r.metric[m] = ReadStat(rows[i], p, kMetricKeys[m]);
    if (Has(rows[i], "per_split_auc")) r.splits = Array(rows[i], p, "per_split_auc").size();
    e.rows.push_back(std::move(r));
  }

  // Simulator evaluation.
  const json& se = Object(doc, "", "simulator_evaluation");
  const std::string sp = "simulator_evaluation";
  e.sim_evaluated = Integer(se, sp, "participants_evaluated");
  e.sim_skipped = Integer(se, sp, "skipped_single_conversation");
  e.mse = ReadStat(se, sp, "mse");
  e.median_mse = Number(se, sp, "median_mse");
  e.baseline_mse = ReadStat(se, sp, "baseline_mse");
  if (Has(se, "target_variance")) e.target_variance = Number(se, sp, "target_variance");
  e.relative_to_variance = Number(se, sp, "relative_to_variance");
  e.relative_to_baseline = Number(se, sp, "relative_to_baseline");
  e.unseen_share = ReadStat(se, sp, "unseen_question_share");
  const json& pp = Array(se, sp, "per_participant");
  for (std::size_t i = 0; i < pp.size(); ++i)
    e.participant_mse.push_back(Number(pp[i], Index(sp, "per_participant", i), "mse"));

  // Policy.
  const json& pol = Object(doc, "", "policy");
  e.budget = Integer(pol, "policy", "budget");
  e.episodes = Integer(pol, "policy", "episodes");
  e.goodbye_early = Integer(pol, "policy", "goodbye_early");
  e.goodbye_early_rate = Number(pol, "policy", "goodbye_early_rate");
  e.mean_length = Number(pol, "policy", "mean_length");
  e.unseen_question_rate = Number(pol, "policy", "unseen_question_rate");
  const json& windows = Array(pol, "policy", "windows");
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::string p = Index("policy", "windows", i);
    Window w;
    w.turns = String(windows[i], p, "turns");
    w.top = ReadQuestionCounts(Array(windows[i], p, "top"), p + ".top");
    e.windows.push_back(std::move(w));
  }
  e.last15 = ReadQuestionCounts(Array(pol, "policy", "last15_top10"), "policy.last15_top10");
  const json& ranked = Array(doc, "", "ranked_order_split0_top10");
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    const std::string p = Index("", "ranked_order_split0_top10", i);
    e.ranked.emplace_back(String(ranked[i], p, "question"), Number(ranked[i], p, "auc"));
  }

  // Agent training.
  const json& training = Array(doc, "", "training");
  for (std::size_t i = 0; i < training.size(); ++i) {
    const std::string p = Index("", "training", i);
    const json& t = training[i];
    TrainingRow r;
    r.split = Integer(t, p, "split");
    r.budget = Integer(t, p, "budget");
    r.episodes = Integer(t, p, "episodes");
    r.steps = Integer(t, p, "steps");
    r.steps_per_second = Number(t, p, "steps_per_second");
    r.final_mean_return = Number(t, p, "final_mean_return");
    r.final_accuracy = Number(t, p, "final_accuracy");
    if (Has(t, "seconds")) r.seconds = Number(t, p, "seconds");
    e.training.push_back(r);
  }
  return e;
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
std::string AucChart(const Evaluation& e) {
  struct Series {
    const ChartPolicy* policy;
    std::vector<const Row*> points;
  };
  std::vector<Series> series;
  const Row* corpus_all = nullptr;
  std::vector<long long> ks;
  for (const ChartPolicy& cp : kChartPolicies) {
    Series s{&cp, {}};
    for (const Row& r : e.rows)
      if (r.policy == cp.name) {
        s.points.push_back(&r);
        ks.push_back(r.k);
      }
    std::stable_sort(s.points.begin(), s.points.end(),
                     [](const Row* a, const Row* b) { return a->k < b->k; });
    if (!s.points.empty()) series.push_back(std::move(s));
  }
  for (const Row& r : e.rows)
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
    for (const Row* r : s.points) {
      extend(r->metric[0].mean - r->metric[0].sd);
      extend(r->metric[0].mean + r->metric[0].sd);
    }
  if (corpus_all) extend(corpus_all->metric[0].mean);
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
    for (long long k : ks) xticks.push_back(static_cast<double>(k));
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
    const double y = y_of(corpus_all->metric[0].mean);
    svg += "<line class=\"reference\" x1=\"" + N(left) + "\" y1=\"" + N(y) + "\" x2=\"" +
           N(left + pw) + "\" y2=\"" + N(y) +
           "\" stroke=\"#333\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"><title>" +
           HtmlEscape("corpus, all turns: AUC " +
                      Fmt("%.3f ± %.3f", corpus_all->metric[0].mean, corpus_all->metric[0].sd)) +
           "</title></line>\n";
  }
  // Bands first, then lines and points on top.
  for (const Series& s : series) {
    std::string pts;
    for (const Row* r : s.points)
      pts += N(x_of(static_cast<double>(r->k))) + "," +
             N(y_of(r->metric[0].mean + r->metric[0].sd)) + " ";
    for (auto it = s.points.rbegin(); it != s.points.rend(); ++it)
      pts += N(x_of(static_cast<double>((*it)->k))) + "," +
             N(y_of((*it)->metric[0].mean - (*it)->metric[0].sd)) + " ";
    pts.pop_back();
    svg += "<polygon class=\"band\" data-policy=\"" + HtmlEscape(s.policy->name) + "\" points=\"" +
           pts + "\" fill=\"" + s.policy->colour + "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
  }
  for (const Series& s : series) {
    std::string pts, dots;
    for (const Row* r : s.points) {
      const double x = x_of(static_cast<double>(r->k)), y = y_of(r->metric[0].mean);
      pts += (pts.empty() ? "" : " ") + N(x) + "," + N(y);
      dots += "<circle cx=\"" + N(x) + "\" cy=\"" + N(y) + "\" r=\"3\" fill=\"" + s.policy->colour +
              "\"><title>" +
              HtmlEscape(std::string(s.policy->label) + ", k=" + std::to_string(r->k) + ": AUC " +
                         Fmt("%.3f ± %.3f", r->metric[0].mean, r->metric[0].sd)) +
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
std::string MseHistogram(const Evaluation& e) {
  const std::vector<double>& v = e.participant_mse;
  if (v.empty()) return "<p class=\"note\">No participant evaluated: no histogram.</p>\n";
  constexpr int kBins = 10;
  double lo = *std::min_element(v.begin(), v.end());
  double hi = *std::max_element(v.begin(), v.end());
  lo = std::min(lo, e.mse.mean);
  hi = std::max(hi, e.mse.mean);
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
  const double xm = x_of(e.mse.mean);
  svg += "<line class=\"mean\" x1=\"" + N(xm) + "\" y1=\"" + N(top - 4) + "\" x2=\"" + N(xm) +
         "\" y2=\"" + N(top + ph) +
         "\" stroke=\"#e15759\" stroke-width=\"2\" stroke-dasharray=\"5 3\"><title>" +
         Fmt("mean MSE %.4f", e.mse.mean) + "</title></line>\n";
  svg += Text(xm + 4, top + 6, Fmt("mean %.3f", e.mse.mean), "start", 11, " fill=\"#e15759\"");
  return svg + "</svg>\n";
}

std::string Pm(const Stat& s) { return Fmt("%.3f &plusmn; %.3f", s.mean, s.sd); }
std::string Pct(double f) { return Fmt("%.1f%%", 100 * f); }

std::string RowTables(const Evaluation& e) {
  std::string h;
  std::string current;
  bool open = false;
  for (const Row& r : e.rows) {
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
    for (const Stat& m : r.metric) h += "<td>" + Pm(m) + "</td>";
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

std::string SimulatorSection(const Evaluation& e) {
  std::string h =
      "<h2>User simulators (last conversation held out)</h2>\n" + MseHistogram(e) +
      "<table class=\"summary\"><tbody>\n<tr><td>Participants evaluated</td><td>" +
      std::to_string(e.sim_evaluated) + "</td></tr>\n<tr><td>Skipped (one conversation)</td><td>" +
      std::to_string(e.sim_skipped) +
      "</td></tr>\n<tr><td>Per-turn MSE (mean &plusmn; sd)</td><td>" +
      Fmt("%.4f &plusmn; %.4f", e.mse.mean, e.mse.sd) + "</td></tr>\n<tr><td>Median MSE</td><td>" +
      Fmt("%.4f", e.median_mse) +
      "</td></tr>\n<tr><td>Per-question-mean baseline MSE (mean &plusmn; sd)</td><td>" +
      Fmt("%.4f &plusmn; %.4f", e.baseline_mse.mean, e.baseline_mse.sd) + "</td></tr>\n";
  if (e.target_variance >= 0)
    h += "<tr><td>Target variance</td><td>" + Fmt("%.4f", e.target_variance) + "</td></tr>\n";
  h += "<tr><td>MSE / target variance</td><td>" + Fmt("%.3f", e.relative_to_variance) +
       "</td></tr>\n<tr><td>MSE / baseline</td><td>" + Fmt("%.3f", e.relative_to_baseline) +
       "</td></tr>\n<tr><td>Held-out turns with a question unseen in training</td><td>" +
       Fmt("%.1f%% &plusmn; %.1f%%", 100 * e.unseen_share.mean, 100 * e.unseen_share.sd) +
       "</td></tr>\n</tbody></table>\n";
  return h;
}

std::string PolicySection(const Evaluation& e) {
  std::string h =
      "<h2>Policy (T=" + std::to_string(e.budget) +
      " agent on test participants)</h2>\n<table class=\"summary\"><tbody>\n"
      "<tr><td>Episodes</td><td>" +
      std::to_string(e.episodes) + "</td></tr>\n<tr><td>Mean length (questions)</td><td>" +
      Fmt("%.1f", e.mean_length) + "</td></tr>\n<tr><td>Goodbye before the budget</td><td>" +
      std::to_string(e.goodbye_early) + " (" + Pct(e.goodbye_early_rate) +
      ")</td></tr>\n<tr><td>Asked questions the participant never answered in the "
      "corpus</td><td>" +
      Pct(e.unseen_question_rate) + "</td></tr>\n</tbody></table>\n";
  h += "<table class=\"windows\"><caption>Most frequent questions by turn window</caption>"
       "<thead><tr><th>Turns</th><th class=\"l\">Question</th><th>Count</th></tr></thead><tbody>\n";
  for (const Window& w : e.windows) {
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
  for (std::size_t i = 0; i < e.last15.size(); ++i)
    h += "<tr><td>" + std::to_string(i + 1) + "</td>" + QuestionCell(e.last15[i]) +
         "<td class=\"l\">" + HtmlEscape(e.last15[i].category) + "</td><td>" +
         std::to_string(e.last15[i].count) + "</td></tr>\n";
  if (e.last15.empty()) h += "<tr><td colspan=\"4\">&mdash;</td></tr>\n";
  h += "</tbody></table>\n";
  h += "<table class=\"ranked\"><caption>Ranked order (split 0), top 10 by univariate AUC"
       "</caption><thead><tr><th>#</th><th class=\"l\">Question</th><th>AUC</th></tr></thead>"
       "<tbody>\n";
  for (std::size_t i = 0; i < e.ranked.size(); ++i)
    h += "<tr><td>" + std::to_string(i + 1) + "</td><td class=\"l\"><code>" +
         HtmlEscape(e.ranked[i].first) + "</code></td><td>" + Fmt("%.3f", e.ranked[i].second) +
         "</td></tr>\n";
  if (e.ranked.empty()) h += "<tr><td colspan=\"3\">&mdash;</td></tr>\n";
  return h + "</tbody></table>\n";
}

std::string TrainingSection(const Evaluation& e) {
  std::string h =
      "<h2>Agent training</h2>\n<table class=\"training\"><thead><tr><th>Split</th>"
      "<th>Budget T</th><th>Episodes</th><th>Steps</th><th>Steps/s</th><th>Seconds</th>"
      "<th>Final mean return</th><th>Final accuracy</th></tr></thead><tbody>\n";
  for (const TrainingRow& t : e.training)
    h += "<tr><td>" + std::to_string(t.split) + "</td><td>" + std::to_string(t.budget) +
         "</td><td>" + std::to_string(t.episodes) + "</td><td>" + std::to_string(t.steps) +
         "</td><td>" + Fmt("%.0f", t.steps_per_second) + "</td><td>" +
         (t.seconds >= 0 ? Fmt("%.2f", t.seconds) : std::string("&mdash;")) + "</td><td>" +
         Fmt("%.1f", t.final_mean_return) + "</td><td>" + Fmt("%.3f", t.final_accuracy) +
         "</td></tr>\n";
  if (e.training.empty()) h += "<tr><td colspan=\"8\">&mdash;</td></tr>\n";
  return h + "</tbody></table>\n";
}

std::string Page(const Evaluation& e) {
  std::string h = report_internal::HtmlPageStart(
      "Screener agent evaluation",
      "th.l,td.l{text-align:left}table{margin-bottom:1.5em}h3{margin-top:1.4em}"
      "table.provenance td:first-child{color:#555}svg{display:block;margin:0.5em 0 1em}");
  h += "<h1>Agent evaluation</h1>\n<p class=\"note\">" + HtmlEscape(e.summary) +
       ". Mean &plusmn; sd over splits; MCI is the positive class.</p>\n";
  h += "<table class=\"provenance\"><caption>Provenance</caption><tbody>\n";
  for (const auto& [label, value] : e.provenance)
    h += "<tr><td>" + HtmlEscape(label) + "</td><td class=\"l\">" + HtmlEscape(value) +
         "</td></tr>\n";
  h += "</tbody></table>\n<h2>AUC vs number of questions k</h2>\n" + AucChart(e);
  h += "<h2>Results by policy</h2>\n" + RowTables(e);
  h += SimulatorSection(e) + PolicySection(e) + TrainingSection(e);
  return h + "</body></html>\n";
}

}  // namespace

Result<std::string> RenderEvaluationHtml(const std::string& results_json) {
  json doc;
  try {
    doc = json::parse(results_json);
  } catch (const std::exception& e) {
    return Status::InvalidArgument(std::string("evaluation results: not JSON: ") + e.what());
  }
  try {
    return Page(Read(doc));
  } catch (const FieldError& e) {
    return Status::InvalidArgument("evaluation results: " + e.message);
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("evaluation results: missing or mistyped field: ") +
                                   e.what());
  }
}

}  // namespace screener
