#include "models/trainer/answer_model_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/random.h"
#include "models/learn/classifier.h"
#include "models/learn/platt.h"

namespace screener {
namespace {

constexpr double kMinVar = 1e-6;

// One answered turn of a training participant.
struct Answer {
  std::size_t participant = 0;  // index into the corpus
  std::size_t question = 0;
  std::size_t row = 0;  // into corpus.vectors
};

std::vector<Answer> AnswersOf(const EncodedCorpus& corpus, std::size_t p) {
  std::vector<Answer> out;
  for (const EncodedConversation& c : corpus.participants[p].conversations)
    for (const EncodedTurn& t : c.turns)
      if (t.answered) out.push_back({p, t.question, t.row});
  return out;
}

std::vector<Answer> AnswersOf(const EncodedCorpus& corpus, const std::vector<std::size_t>& ps) {
  std::vector<Answer> out;
  for (std::size_t p : ps) {
    std::vector<Answer> a = AnswersOf(corpus, p);
    out.insert(out.end(), a.begin(), a.end());
  }
  return out;
}

// Stage 1: per-question mean and sd, shrunk towards all answers.
void FitQuestionStats(const EncodedCorpus& corpus, const std::vector<Answer>& answers, double prior,
                      AnswerModel::Parameters* p) {
  const std::size_t d = corpus.dim, nq = p->num_questions;
  std::vector<double> gsum(d, 0.0), gsq(d, 0.0), sum(nq * d, 0.0), sq(nq * d, 0.0);
  std::vector<double> n(nq, 0.0);
  for (const Answer& a : answers) {
    const float* v = corpus.vector(a.row);
    n[a.question] += 1.0;
    for (std::size_t j = 0; j < d; ++j) {
      gsum[j] += v[j];
      gsq[j] += v[j] * v[j];
      sum[a.question * d + j] += v[j];
      sq[a.question * d + j] += v[j] * v[j];
    }
  }
  const double total = static_cast<double>(answers.size());
  p->question_mean.assign(nq * d, 0.0);
  p->question_sd.assign(nq * d, 1.0);
  for (std::size_t j = 0; j < d; ++j) {
    const double gm = gsum[j] / total;
    const double gv = std::max(kMinVar, gsq[j] / total - gm * gm);
    for (std::size_t q = 0; q < nq; ++q) {
      const std::size_t i = q * d + j;
      const double mean = (sum[i] + prior * gm) / (n[q] + prior);
      // Second moment about the shrunk mean, with the prior's spread.
      const double m2 = (sq[i] - 2 * mean * sum[i] + n[q] * mean * mean + prior * gv +
                         prior * (gm - mean) * (gm - mean)) /
                        (n[q] + prior);
      p->question_mean[i] = mean;
      p->question_sd[i] = std::sqrt(std::max(kMinVar, m2));
    }
  }
}

// Question-normalised answer z of one turn.
std::vector<double> Normalised(const EncodedCorpus& corpus, const Answer& a,
                               const AnswerModel::Parameters& p) {
  const std::size_t d = corpus.dim;
  const float* v = corpus.vector(a.row);
  std::vector<double> z(d);
  for (std::size_t j = 0; j < d; ++j)
    z[j] = (v[j] - p.question_mean[a.question * d + j]) / p.question_sd[a.question * d + j];
  return z;
}

// Stage 2, "lda": the shrinkage linear discriminant w = S^-1 (m1 - m0) of
// the question-normalised answers, S the pooled within-class covariance
// shrunk towards its mean variance (S = (1 - a) S_w + a tr(S_w)/d I).
Status FitLdaDirection(const EncodedCorpus& corpus, const std::vector<Answer>& answers,
                       double shrinkage, AnswerModel::Parameters* p) {
  const auto d = static_cast<Eigen::Index>(corpus.dim);
  Eigen::VectorXd mean[2] = {Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(d)};
  Eigen::MatrixXd z(static_cast<Eigen::Index>(answers.size()), d);
  std::vector<int> y(answers.size());
  double n[2] = {0, 0};
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const std::vector<double> zi = Normalised(corpus, answers[i], *p);
    z.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::VectorXd>(zi.data(), d);
    y[i] = corpus.participants[answers[i].participant].label;
    mean[y[i]] += z.row(static_cast<Eigen::Index>(i)).transpose();
    n[y[i]] += 1;
  }
  if (n[0] < 1 || n[1] < 1) return Status::InvalidArgument("answer model: one class has no answer");
  for (int c = 0; c < 2; ++c) mean[c] /= n[c];
  for (std::size_t i = 0; i < answers.size(); ++i)
    z.row(static_cast<Eigen::Index>(i)) -= mean[y[i]].transpose();
  Eigen::MatrixXd s = (z.transpose() * z) / static_cast<double>(answers.size());
  const double avg = s.trace() / static_cast<double>(d);
  s = (1 - shrinkage) * s + shrinkage * avg * Eigen::MatrixXd::Identity(d, d);
  const Eigen::VectorXd w = s.ldlt().solve(mean[1] - mean[0]);
  p->direction.assign(w.data(), w.data() + d);
  return Status::Ok();
}

// Stage 2: the discriminant direction on question-normalised answers.
Status FitDirection(const EncodedCorpus& corpus, const std::vector<std::size_t>& train,
                    const AnswerModelOptions& o, std::uint64_t seed, AnswerModel::Parameters* p) {
  const std::size_t d = corpus.dim;
  // Answer-level: every training answer is an example labelled with its
  // participant's label. Many more examples than participants (the
  // direction generalises better to new people than one fitted on 41 means).
  const std::vector<Answer> answers = AnswersOf(corpus, train);
  if (o.direction_classifier == "lda") return FitLdaDirection(corpus, answers, 0.1, p);
  Matrix x(answers.size(), d);
  std::vector<int> y;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const std::vector<double> z = Normalised(corpus, answers[i], *p);
    for (std::size_t j = 0; j < d; ++j) x.at(i, j) = z[j];
    y.push_back(corpus.participants[answers[i].participant].label);
  }
  Standardizer st;
  st.Fit(x);
  ClassifierOptions co;
  co.linear = o.direction_options;
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Classifier> clf,
                            MakeClassifier(o.direction_classifier, co));
  SCREENER_RETURN_IF_ERROR(clf->Fit(st.Transform(x), y, seed));
  SCREENER_ASSIGN_OR_RETURN(LinearExport lin, clf->ExportLinear());
  p->direction.assign(d, 0.0);
  for (std::size_t j = 0; j < d; ++j)
    if (st.sd()[j] > 0) p->direction[j] = lin.weights[j] / st.sd()[j];
  return Status::Ok();
}

// The scores of `answers`, and the direction rescaled so they have sd 1.
std::vector<double> ScoresWithUnitSd(const EncodedCorpus& corpus,
                                     const std::vector<Answer>& answers,
                                     AnswerModel::Parameters* p) {
  std::vector<double> s(answers.size());
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const std::vector<double> z = Normalised(corpus, answers[i], *p);
    for (std::size_t j = 0; j < corpus.dim; ++j) s[i] += p->direction[j] * z[j];
    sum += s[i];
    sq += s[i] * s[i];
  }
  const double n = static_cast<double>(s.size());
  const double sd = std::sqrt(std::max(0.0, sq / n - (sum / n) * (sum / n)));
  if (sd > 0) {
    for (double& w : p->direction) w /= sd;
    for (double& v : s) v /= sd;
  }
  return s;
}

// Stage 3a: class means per question, each shrunk towards its class's mean
// by `prior` pseudo-answers. (An empirical-Bayes shrinkage of each question's
// class difference was tried too: on fresh participants of the synthetic
// generator it shrank real differences away and made the greedy policy worse,
// AUC@5 0.593 against 0.655; docs/method.md.)
void FitClassMeans(const EncodedCorpus& corpus, const std::vector<Answer>& answers,
                   const std::vector<double>& s, double prior, AnswerModel::Parameters* p) {
  const std::size_t nq = p->num_questions;
  for (int c = 0; c < 2; ++c) {
    std::vector<double> sum(nq, 0.0), n(nq, 0.0);
    double all = 0, count = 0;
    for (std::size_t i = 0; i < answers.size(); ++i) {
      if (corpus.participants[answers[i].participant].label != c) continue;
      sum[answers[i].question] += s[i];
      n[answers[i].question] += 1;
      all += s[i];
      count += 1;
    }
    const double mean = count > 0 ? all / count : 0.0;
    p->class_mean[c].assign(nq, mean);
    for (std::size_t q = 0; q < nq; ++q)
      p->class_mean[c][q] = (sum[q] + prior * mean) / (n[q] + prior);
  }
}

// Stage 3b: per-question noise around each person's effect, and the
// variance of person effects (method of moments).
void FitVariances(const EncodedCorpus& corpus, const std::vector<Answer>& answers,
                  const std::vector<double>& s, double prior, AnswerModel::Parameters* p) {
  const std::size_t nq = p->num_questions;
  std::vector<double> r(answers.size());
  std::vector<double> person_sum(corpus.participants.size(), 0.0),
      person_n(corpus.participants.size(), 0.0);
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const Answer& a = answers[i];
    r[i] = s[i] - p->class_mean[corpus.participants[a.participant].label][a.question];
    person_sum[a.participant] += r[i];
    person_n[a.participant] += 1;
  }
  std::vector<double> esq(nq, 0.0), n(nq, 0.0);
  double all = 0;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const double e = r[i] - person_sum[answers[i].participant] / person_n[answers[i].participant];
    esq[answers[i].question] += e * e;
    n[answers[i].question] += 1;
    all += e * e;
  }
  const double global = std::max(kMinVar, all / static_cast<double>(answers.size()));
  p->noise_var.assign(nq, global);
  for (std::size_t q = 0; q < nq; ++q)
    p->noise_var[q] = std::max(kMinVar, (esq[q] + prior * global) / (n[q] + prior));
  double bsum = 0, bsq = 0, noise = 0, people = 0;
  for (std::size_t i = 0; i < person_n.size(); ++i) {
    if (person_n[i] == 0) continue;
    const double b = person_sum[i] / person_n[i];
    bsum += b;
    bsq += b * b;
    noise += global / person_n[i];
    people += 1;
  }
  const double mean_b = bsum / people;
  p->person_var = std::max(1e-4, bsq / people - mean_b * mean_b - noise / people);
}

// Stages 1-3 on `train`; calibration left at the identity.
Result<AnswerModel::Parameters> FitUncalibrated(const EncodedCorpus& corpus,
                                                const std::vector<std::size_t>& train,
                                                std::size_t num_questions,
                                                const AnswerModelOptions& o, std::uint64_t seed) {
  AnswerModel::Parameters p;
  p.dim = corpus.dim;
  p.num_questions = num_questions;
  const std::vector<Answer> answers = AnswersOf(corpus, train);
  FitQuestionStats(corpus, answers, o.question_prior, &p);
  SCREENER_RETURN_IF_ERROR(FitDirection(corpus, train, o, seed, &p));
  const std::vector<double> s = ScoresWithUnitSd(corpus, answers, &p);
  FitClassMeans(corpus, answers, s, o.class_prior, &p);
  FitVariances(corpus, answers, s, o.class_prior, &p);
  int mci = 0;
  for (std::size_t i : train) mci += corpus.participants[i].label;
  const int nl = static_cast<int>(train.size()) - mci;
  p.prior_log_odds = std::log(static_cast<double>(mci) / nl);
  return p;
}

// Log-odds of random k-answer interviews of participant `p` under `model`.
void DrawInterviews(const EncodedCorpus& corpus, const AnswerModel& model, std::size_t p,
                    const AnswerModelOptions& o, Rng* rng, std::vector<PartialInterview>* out) {
  std::vector<Answer> answers = AnswersOf(corpus, p);
  for (int k : o.calibration_k) {
    if (k > static_cast<int>(answers.size())) continue;
    for (int d = 0; d < o.calibration_draws; ++d) {
      rng->Shuffle(&answers);
      AnswerModel::Evidence e;
      for (int i = 0; i < k; ++i)
        e = model.Add(e, answers[i].question,
                      model.Score(answers[i].question, corpus.vector(answers[i].row)));
      out->push_back({p, k, model.LogOdds(e), 0.5, corpus.participants[p].label});
    }
  }
}

// Stage 5's material: the fold model at each outlook spread tried, and how
// often each one's range held the final P(MCI) of a held-out path.
struct OutlookTally {
  std::vector<AnswerModel> models;  // the current fold's, one per spread
  std::vector<int> held;            // per spread
  int cases = 0;
};

constexpr int kOutlookAt[] = {1, 2, 3, 5, 8, 12, 20};  // answers before the outlook

std::vector<double> OutlookSpreads() {
  std::vector<double> s;
  for (int i = 7; i <= 30; ++i) s.push_back(i / 10.0);
  return s;
}

// One path as a session asks it (each question once: its first answer),
// the outlook after k answers over the questions it asks next, against its
// P(MCI) after all of them.
void TallyOutlooks(const EncodedCorpus& corpus, const std::vector<Answer>& path, OutlookTally* t) {
  const AnswerModel& model = t->models.front();  // the spread does not change the evidence
  std::vector<std::size_t> asked;
  std::vector<AnswerModel::Evidence> at(1);
  for (const Answer& a : path) {
    if (std::find(asked.begin(), asked.end(), a.question) != asked.end()) continue;
    asked.push_back(a.question);
    at.push_back(model.Add(at.back(), a.question, model.Score(a.question, corpus.vector(a.row))));
  }
  const std::size_t n = asked.size();
  const double final_p = model.ProbabilityMci(at[n]);
  for (int k : kOutlookAt) {
    const auto from = static_cast<std::size_t>(k);
    if (from >= n) break;
    const std::vector<std::size_t> next(asked.begin() + k, asked.end());
    ++t->cases;
    for (std::size_t s = 0; s < t->models.size(); ++s) {
      const AnswerModel::Range r = t->models[s].Outlook(at[from], next, static_cast<int>(n - from),
                                                        AnswerModel::kOutlookCoverage);
      t->held[s] += final_p >= r.low && final_p <= r.high;
    }
  }
}

// Uncalibrated log-odds after each answer of random orders of participant
// `p`'s answers (stored in p_mci until the calibration is known); each path's
// outlooks are tallied in `tally`.
void DrawPaths(const EncodedCorpus& corpus, const AnswerModel& model, std::size_t p,
               const AnswerModelOptions& o, Rng* rng, std::vector<HeldOutPath>* out,
               OutlookTally* tally) {
  std::vector<Answer> answers = AnswersOf(corpus, p);
  const std::size_t n = std::min(answers.size(), static_cast<std::size_t>(o.path_length));
  for (int d = 0; d < o.path_draws; ++d) {
    rng->Shuffle(&answers);
    HeldOutPath path{p, corpus.participants[p].label, {}};
    AnswerModel::Evidence e;
    path.p_mci.push_back(model.LogOdds(e));
    for (std::size_t i = 0; i < n; ++i) {
      e = model.Add(e, answers[i].question,
                    model.Score(answers[i].question, corpus.vector(answers[i].row)));
      path.p_mci.push_back(model.LogOdds(e));
    }
    TallyOutlooks(corpus, {answers.begin(), answers.begin() + static_cast<std::ptrdiff_t>(n)},
                  tally);
    out->push_back(std::move(path));
  }
}

struct HeldOut {
  std::vector<PartialInterview> interviews;
  std::vector<HeldOutPath> paths;  // log-odds, not yet calibrated
  OutlookTally outlook;
};

// The fold model at every spread of OutlookSpreads().
Result<std::vector<AnswerModel>> AtEverySpread(const AnswerModel::Parameters& p) {
  std::vector<AnswerModel> models;
  for (double s : OutlookSpreads()) {
    AnswerModel::Parameters q = p;
    q.outlook_spread = s;
    SCREENER_ASSIGN_OR_RETURN(AnswerModel m, AnswerModel::Create(std::move(q)));
    models.push_back(std::move(m));
  }
  return models;
}

// Stage 5: the smallest spread whose ranges held at least the outlook's
// coverage of the held-out paths (the largest tried when none did; 1 when
// there was nothing to tally).
double ChooseSpread(const OutlookTally& t, double* coverage) {
  const std::vector<double> spreads = OutlookSpreads();
  *coverage = 0;
  if (t.cases == 0) return 1.0;
  for (std::size_t s = 0; s < spreads.size(); ++s) {
    *coverage = static_cast<double>(t.held[s]) / t.cases;
    if (*coverage >= AnswerModel::kOutlookCoverage) return spreads[s];
  }
  return spreads.back();
}

// Stage 4: held-out partial interviews and paths of each fold.
Result<HeldOut> HeldOutInterviews(const EncodedCorpus& corpus,
                                  const std::vector<std::size_t>& train, std::size_t num_questions,
                                  const AnswerModelOptions& o, std::uint64_t seed) {
  std::vector<std::size_t> order = train;
  Rng rng(DeriveSeed(seed, 1)), path_rng(DeriveSeed(seed, 2));
  rng.Shuffle(&order);
  // Stratified: NL first, then MCI, each in shuffled order, dealt round-robin,
  // so every fold's fit keeps both classes.
  std::stable_partition(order.begin(), order.end(),
                        [&](std::size_t p) { return corpus.participants[p].label == 0; });
  HeldOut out;
  out.outlook.held.assign(OutlookSpreads().size(), 0);
  const std::size_t folds = static_cast<std::size_t>(o.calibration_folds);
  for (std::size_t f = 0; f < folds; ++f) {
    std::vector<std::size_t> fit, held;
    for (std::size_t i = 0; i < order.size(); ++i)
      (i % folds == f ? held : fit).push_back(order[i]);
    SCREENER_ASSIGN_OR_RETURN(
        AnswerModel::Parameters p,
        FitUncalibrated(corpus, fit, num_questions, o, DeriveSeed(seed, 10 + f)));
    SCREENER_ASSIGN_OR_RETURN(out.outlook.models, AtEverySpread(p));
    SCREENER_ASSIGN_OR_RETURN(AnswerModel model, AnswerModel::Create(std::move(p)));
    std::sort(held.begin(), held.end());
    for (std::size_t h : held) {
      DrawInterviews(corpus, model, h, o, &rng, &out.interviews);
      DrawPaths(corpus, model, h, o, &path_rng, &out.paths, &out.outlook);
    }
  }
  return out;
}

Status ValidateOptions(const EncodedCorpus& corpus, const std::vector<std::size_t>& train,
                       const AnswerModelOptions& o) {
  int per_label[2] = {0, 0};
  for (std::size_t i : train) {
    if (i >= corpus.participants.size())
      return Status::InvalidArgument("answer model: participant index out of range");
    ++per_label[corpus.participants[i].label];
  }
  if (per_label[0] < 2 || per_label[1] < 2)
    return Status::InvalidArgument("answer model: needs at least 2 participants of each label");
  if (o.calibration_folds < 2 || o.calibration_draws < 1 || o.calibration_k.empty() ||
      !(o.question_prior >= 0) || !(o.class_prior > 0) || o.path_draws < 0 || o.path_length < 1)
    return Status::InvalidArgument("answer model: options out of range");
  if (o.calibration_folds > per_label[0] + per_label[1])
    return Status::InvalidArgument("answer model: more calibration folds than participants");
  return Status::Ok();
}

// The scores of `answers` under `model`.
std::vector<double> ScoresUnder(const EncodedCorpus& corpus, const std::vector<Answer>& answers,
                                const AnswerModel& model) {
  std::vector<double> s(answers.size());
  for (std::size_t i = 0; i < answers.size(); ++i)
    s[i] = model.Score(answers[i].question, corpus.vector(answers[i].row));
  return s;
}

// Participants of `train` drawn with replacement, as many of each label as
// `train` has (so both classes stay).
std::vector<std::size_t> Resample(const EncodedCorpus& corpus,
                                  const std::vector<std::size_t>& train, Rng* rng) {
  std::vector<std::size_t> by_label[2];
  for (std::size_t p : train) by_label[corpus.participants[p].label].push_back(p);
  std::vector<std::size_t> out;
  for (const auto& group : by_label)
    for (std::size_t i = 0; i < group.size(); ++i) out.push_back(group[rng->Index(group.size())]);
  return out;
}

}  // namespace

Result<AnswerModelOptions> AnswerModelProfile(std::string_view name) {
  AnswerModelOptions o;
  if (name == "default" || name == "paper") return o;
  if (name == "quick") {
    o.direction_options.c_grid = {0.0625, 1.0, 16.0};
    o.direction_options.inner_folds = 2;
    o.calibration_folds = 3;
    return o;
  }
  return Status::InvalidArgument("unknown profile '" + std::string(name) +
                                 "' (known: quick, default, paper)");
}

std::string AnswerModelOptionsJson(const AnswerModelOptions& o) {
  nlohmann::ordered_json j;
  j["direction_classifier"] = o.direction_classifier;
  j["c_grid"] = o.direction_options.c_grid;
  j["inner_folds"] = o.direction_options.inner_folds;
  j["calibration_folds"] = o.calibration_folds;
  j["calibration_draws"] = o.calibration_draws;
  j["path_draws"] = o.path_draws;
  j["path_length"] = o.path_length;
  return j.dump();
}

Result<AnswerModel> FitAnswerModel(const EncodedCorpus& corpus,
                                   const std::vector<std::size_t>& train, std::size_t num_questions,
                                   const AnswerModelOptions& options, std::uint64_t seed,
                                   AnswerModelFitReport* report) {
  SCREENER_RETURN_IF_ERROR(ValidateOptions(corpus, train, options));
  SCREENER_ASSIGN_OR_RETURN(HeldOut held_out,
                            HeldOutInterviews(corpus, train, num_questions, options, seed));
  std::vector<PartialInterview>& held = held_out.interviews;
  std::vector<double> f;
  std::vector<int> y;
  for (const PartialInterview& h : held) {
    f.push_back(h.log_odds);
    y.push_back(h.label);
  }
  SCREENER_ASSIGN_OR_RETURN(PlattSigmoid sig, FitPlattSigmoid(f, y));
  SCREENER_ASSIGN_OR_RETURN(AnswerModel::Parameters p,
                            FitUncalibrated(corpus, train, num_questions, options, seed));
  // Platt models P(MCI) = 1 / (1 + exp(A f + B)).
  p.calibration_a = -sig.a;
  p.calibration_b = -sig.b;
  double coverage = 0;
  p.outlook_spread = ChooseSpread(held_out.outlook, &coverage);
  SCREENER_ASSIGN_OR_RETURN(AnswerModel model, AnswerModel::Create(std::move(p)));
  if (report) {
    report->outlook_coverage = coverage;
    for (PartialInterview& h : held) h.p_mci = sig.Probability(h.log_odds);
    report->held_out = std::move(held);
    for (HeldOutPath& path : held_out.paths)
      for (double& v : path.p_mci) v = sig.Probability(v);
    report->paths = std::move(held_out.paths);
  }
  return model;
}

Result<std::vector<AnswerModel::Parameters>> BootstrapScoreModels(
    const EncodedCorpus& corpus, const std::vector<std::size_t>& train, const AnswerModel& model,
    const AnswerModelOptions& options, int count, std::uint64_t seed) {
  SCREENER_RETURN_IF_ERROR(ValidateOptions(corpus, train, options));
  if (count < 1) return Status::InvalidArgument("answer model: bootstrap count must be at least 1");
  Rng rng(seed);
  std::vector<AnswerModel::Parameters> out;
  for (int b = 0; b < count; ++b) {
    const std::vector<Answer> answers = AnswersOf(corpus, Resample(corpus, train, &rng));
    const std::vector<double> s = ScoresUnder(corpus, answers, model);
    AnswerModel::Parameters p = model.parameters();
    FitClassMeans(corpus, answers, s, options.class_prior, &p);
    FitVariances(corpus, answers, s, options.class_prior, &p);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace screener
