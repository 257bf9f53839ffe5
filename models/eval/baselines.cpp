#include "models/eval/baselines.h"

#include <atomic>
#include <filesystem>
#include <mutex>
#include <thread>

#include "common/hash.h"
#include "common/random.h"
#include "common/stats.h"
#include "models/learn/versions.h"
#include "models/text/any_encoder.h"
#include "models/text/encoding_cache.h"

namespace screener {

Result<ParticipantTexts> CollectParticipantTexts(const Corpus& corpus, int* unlabelled) {
  ParticipantTexts out;
  int skipped = 0;
  for (const CorpusParticipant& p : corpus.participants) {
    if (!p.label) {
      ++skipped;
      continue;
    }
    std::vector<std::string> texts;
    for (const CorpusConversation& c : p.conversations)
      for (const CorpusTurn& t : c.turns)
        if (t.answered) texts.push_back(t.response);
    if (texts.empty()) continue;
    out.ids.push_back(p.id);
    out.labels.push_back(*p.label == Label::kMCI ? 1 : 0);
    out.texts.push_back(std::move(texts));
  }
  if (unlabelled) *unlabelled = skipped;
  if (out.ids.empty())
    return Status::InvalidArgument(
        "the corpus has no labelled participant with answered turns (is labels.csv there?)");
  return out;
}

Result<Matrix> ParticipantMeans(const ParticipantTexts& data, const Encoder& encoder,
                                const std::vector<std::size_t>& participants) {
  const std::size_t dim = encoder.dim();
  Matrix m(participants.size(), dim);
  std::vector<float> buf;
  for (std::size_t r = 0; r < participants.size(); ++r) {
    const auto& texts = data.texts[participants[r]];
    std::vector<std::string_view> views(texts.begin(), texts.end());
    SCREENER_RETURN_IF_ERROR(encoder.EncodeBatch(views, &buf));
    double* row = m.row(r);
    for (std::size_t t = 0; t < texts.size(); ++t)
      for (std::size_t d = 0; d < dim; ++d) row[d] += buf[t * dim + d];
    for (std::size_t d = 0; d < dim; ++d) row[d] /= static_cast<double>(texts.size());
  }
  return m;
}

namespace {

// Mean vectors of every participant, encoding each distinct text once and
// through the disk cache when `cache_dir` is set.
Result<Matrix> AllParticipantMeans(const ParticipantTexts& data, const Encoder& encoder,
                                   const std::string& cache_dir,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<std::size_t> all(data.ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::size_t total = 0;
  for (const auto& t : data.texts) total += t.size();
  if (cache_dir.empty()) {
    Matrix m(all.size(), encoder.dim());
    std::size_t done = 0;
    for (std::size_t p = 0; p < all.size(); ++p) {
      SCREENER_ASSIGN_OR_RETURN(Matrix row, ParticipantMeans(data, encoder, {p}));
      std::copy(row.data.begin(), row.data.end(), m.row(p));
      done += data.texts[p].size();
      if (progress) progress(done, total);
    }
    return m;
  }
  SCREENER_ASSIGN_OR_RETURN(EncodingCache cache, EncodingCache::Open(cache_dir, encoder));
  std::vector<std::string> texts;
  for (const auto& t : data.texts) texts.insert(texts.end(), t.begin(), t.end());
  std::vector<float> vectors;
  SCREENER_RETURN_IF_ERROR(cache.EncodeAll(texts, &vectors, progress));
  SCREENER_RETURN_IF_ERROR(cache.Flush());
  const std::size_t dim = encoder.dim();
  Matrix m(all.size(), dim);
  std::size_t k = 0;
  for (std::size_t p = 0; p < all.size(); ++p) {
    const std::size_t n = data.texts[p].size();
    for (std::size_t t = 0; t < n; ++t, ++k)
      for (std::size_t d = 0; d < dim; ++d) m.at(p, d) += vectors[k * dim + d];
    for (std::size_t d = 0; d < dim; ++d) m.at(p, d) /= static_cast<double>(n);
  }
  return m;
}

struct CellResult {
  BinaryMetrics metrics;
  std::string hyperparameters = "{}";
};

std::vector<std::string> TrainingTexts(const ParticipantTexts& data,
                                       const std::vector<std::size_t>& train) {
  std::vector<std::string> out;
  for (std::size_t p : train) out.insert(out.end(), data.texts[p].begin(), data.texts[p].end());
  return out;
}

// A private temporary directory, removed with everything in it.
struct TempDir {
  std::string path;
  TempDir() = default;
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
};

Status MakeTempDir(const char* prefix, TempDir* dir) {
  std::string tmpl = (std::filesystem::temp_directory_path() / prefix).string() + "-XXXXXX";
  if (!mkdtemp(tmpl.data())) return Status::IOError("cannot create a temporary directory");
  dir->path = tmpl;
  return Status::Ok();
}

std::vector<EncoderSpec> ResolveEncoders(const BaselinesOptions& options) {
  std::vector<EncoderSpec> encoders = options.encoders;
  if (encoders.empty())
    for (const char* k : {"counts", "lexical", "fasttext"}) {
      EncoderSpec spec;
      spec.kind = k;
      encoders.push_back(spec);
    }
  return encoders;
}

// Everything one run of the harness shares across its (split, encoder) tasks.
// Each task writes only its own [e][c][s] and [e][s] slots.
struct BaselinesRun {
  const BaselinesOptions* options = nullptr;
  ParticipantTexts data;
  int unlabelled = 0;
  std::vector<Split> splits;
  std::vector<EncoderSpec> encoders;
  TempDir work_dir;  // fitted encoders write here
  // Encoders that do not fit: built once, every participant encoded once.
  std::vector<std::unique_ptr<Encoder>> shared;
  std::vector<Matrix> shared_means;
  std::vector<std::vector<std::vector<CellResult>>> results;  // [e][c][s]
  std::vector<std::vector<std::string>> encoder_ids;          // [e][s]
  std::vector<std::vector<std::size_t>> encoder_dims;         // [e][s]

  std::size_t n_enc() const { return encoders.size(); }
  std::size_t n_clf() const { return options->classifiers.size(); }
  std::size_t n_split() const { return splits.size(); }
};

// Stage 1: the data, the splits, the encoders and classifiers checked, the
// result slots sized.
Status PrepareRun(const Corpus& corpus, const BaselinesOptions& options, BaselinesRun* run) {
  run->options = &options;
  SCREENER_ASSIGN_OR_RETURN(run->data, CollectParticipantTexts(corpus, &run->unlabelled));
  SCREENER_ASSIGN_OR_RETURN(run->splits, StratifiedShuffleSplits(run->data.labels, options.splits));
  run->encoders = ResolveEncoders(options);
  for (const std::string& c : options.classifiers)
    SCREENER_RETURN_IF_ERROR(MakeClassifier(c).status());
  SCREENER_RETURN_IF_ERROR(MakeTempDir("screener-baselines", &run->work_dir));
  const std::size_t n_enc = run->n_enc(), n_clf = run->n_clf(), n_split = run->n_split();
  run->results.assign(
      n_enc, std::vector<std::vector<CellResult>>(n_clf, std::vector<CellResult>(n_split)));
  run->encoder_ids.assign(n_enc, std::vector<std::string>(n_split));
  run->encoder_dims.assign(n_enc, std::vector<std::size_t>(n_split, 0));
  run->shared.resize(n_enc);
  run->shared_means.resize(n_enc);
  return Status::Ok();
}

// Stage 2: encoders that do not fit encode every participant once.
Status EncodeSharedMeans(BaselinesRun* run) {
  const BaselinesOptions& o = *run->options;
  for (std::size_t e = 0; e < run->n_enc(); ++e) {
    if (EncoderNeedsFitting(run->encoders[e])) continue;
    SCREENER_ASSIGN_OR_RETURN(run->shared[e], MakeAnyEncoder(run->encoders[e], {}, o.splits.seed));
    SCREENER_ASSIGN_OR_RETURN(
        run->shared_means[e],
        AllParticipantMeans(run->data, *run->shared[e], o.cache_dir, o.encode_progress));
  }
  return Status::Ok();
}

// An encoder fitted on split s's training participants.
Result<std::unique_ptr<Encoder>> FitSplitEncoder(const BaselinesRun& run, std::size_t s,
                                                 std::size_t e) {
  EncoderSpec spec = run.encoders[e];
  spec.work_dir = run.work_dir.path + "/split" + std::to_string(s) + "-enc" + std::to_string(e);
  std::error_code ec;
  std::filesystem::create_directories(spec.work_dir, ec);
  if (ec) return Status::IOError(spec.work_dir + ": cannot create: " + ec.message());
  const std::uint64_t split_seed = DeriveSeed(run.options->splits.seed, s);
  return MakeAnyEncoder(spec, TrainingTexts(run.data, run.splits[s].train),
                        DeriveSeed(split_seed, Fnv1a64(run.encoders[e].kind)));
}

struct SplitFeatures {
  Matrix train_x, test_x;  // standardised with training statistics
  std::vector<int> train_y, test_y;
};

Result<SplitFeatures> MakeSplitFeatures(const BaselinesRun& run, std::size_t s, std::size_t e,
                                        const Encoder* fitted) {
  const Split& split = run.splits[s];
  SplitFeatures f;
  if (fitted) {
    SCREENER_ASSIGN_OR_RETURN(f.train_x, ParticipantMeans(run.data, *fitted, split.train));
    SCREENER_ASSIGN_OR_RETURN(f.test_x, ParticipantMeans(run.data, *fitted, split.test));
  } else {
    f.train_x = run.shared_means[e].Rows(split.train);
    f.test_x = run.shared_means[e].Rows(split.test);
  }
  Standardizer standardizer;
  standardizer.Fit(f.train_x);
  f.train_x = standardizer.Transform(f.train_x);
  f.test_x = standardizer.Transform(f.test_x);
  for (std::size_t p : split.train) f.train_y.push_back(run.data.labels[p]);
  for (std::size_t p : split.test) f.test_y.push_back(run.data.labels[p]);
  return f;
}

// One task: split s, encoder e, every classifier.
Status RunBaselineTask(BaselinesRun* run, std::size_t s, std::size_t e) {
  std::unique_ptr<Encoder> fitted;
  const Encoder* encoder = run->shared[e].get();
  if (!encoder) {
    SCREENER_ASSIGN_OR_RETURN(fitted, FitSplitEncoder(*run, s, e));
    encoder = fitted.get();
  }
  run->encoder_ids[e][s] = encoder->id();
  run->encoder_dims[e][s] = encoder->dim();
  SCREENER_ASSIGN_OR_RETURN(SplitFeatures f, MakeSplitFeatures(*run, s, e, fitted.get()));
  const std::uint64_t split_seed = DeriveSeed(run->options->splits.seed, s);
  for (std::size_t c = 0; c < run->n_clf(); ++c) {
    const std::string& name = run->options->classifiers[c];
    SCREENER_ASSIGN_OR_RETURN(auto clf, MakeClassifier(name));
    Status st = clf->Fit(f.train_x, f.train_y, DeriveSeed(split_seed, 200 + c));
    if (!st.ok())
      return st.WithContext("split " + std::to_string(s) + ", " + run->encoders[e].kind + ", " +
                            name);
    SCREENER_ASSIGN_OR_RETURN(std::vector<double> p, clf->PredictProba(f.test_x));
    run->results[e][c][s] = {ComputeMetrics(p, f.test_y), clf->HyperparametersJson()};
  }
  return Status::Ok();
}

// Stage 3: every (split, encoder) task on options.threads workers; the first
// error stops the others from starting new tasks.
Status RunAllTasks(BaselinesRun* run) {
  const BaselinesOptions& o = *run->options;
  const int total = static_cast<int>(run->n_split() * run->n_enc());
  std::atomic<int> next{0}, done{0};
  std::mutex mu;
  Status first_error;
  auto worker = [&] {
    for (int task = next++; task < total; task = next++) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (!first_error.ok()) return;
      }
      Status st;
      try {
        st = RunBaselineTask(run, static_cast<std::size_t>(task) / run->n_enc(),
                             static_cast<std::size_t>(task) % run->n_enc());
      } catch (const std::exception& ex) {  // never let an exception end the process
        st = Status::Internal(std::string("baselines task failed: ") + ex.what());
      }
      std::lock_guard<std::mutex> lock(mu);
      if (!st.ok() && first_error.ok()) first_error = st;
      const int d = ++done;
      if (o.progress) o.progress(d, total);
    }
  };
  std::vector<std::thread> pool;
  const int threads = std::max(1, std::min(o.threads, total));
  pool.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return first_error;
}

BaselineRow MakeRow(const BaselinesRun& run, std::size_t e, std::size_t c) {
  BaselineRow row;
  row.encoder = run.encoders[e].kind;
  row.encoder_ids = run.encoder_ids[e];
  row.dims = run.encoder_dims[e];
  // A user-supplied model is fixed for all splits: if it was trained on this
  // corpus it has seen the test participants (see docs/encoders.md).
  row.fitted_per_split = EncoderNeedsFitting(run.encoders[e]);
  row.classifier = run.options->classifiers[c];
  std::vector<double> values[kBaselineMetricCount];
  for (const CellResult& cell : run.results[e][c]) {
    const BinaryMetrics& m = cell.metrics;
    const BaselineMetrics v{{m.auc, m.sensitivity, m.specificity, m.f1}};
    for (std::size_t k = 0; k < kBaselineMetricCount; ++k) values[k].push_back(v.value[k]);
    row.per_split.push_back({v, cell.hyperparameters});
  }
  for (std::size_t k = 0; k < kBaselineMetricCount; ++k) {
    const MeanSd ms = Summarise(values[k]);
    row.mean.value[k] = ms.mean;
    row.sd.value[k] = ms.sd;
  }
  return row;
}

// Stage 4: the results document.
BaselinesResult AssembleResult(const BaselinesRun& run, const Corpus& corpus,
                               const QuestionCatalogue& catalogue) {
  BaselinesResult r;
  r.seed = run.options->splits.seed;
  r.transcripts_sha256 = corpus.transcripts_sha256;
  r.participants = run.data.ids.size();
  for (int l : run.data.labels) r.mci += l;
  r.nl = static_cast<int>(run.data.ids.size()) - r.mci;
  r.unlabelled_skipped = run.unlabelled;
  r.catalogue_sha256 = catalogue.content_hash();
  r.versions_json = VersionsJson().dump();
  r.test_fraction = run.options->splits.test_fraction;
  for (const Split& s : run.splits) {
    BaselineSplitIds ids;
    for (std::size_t p : s.train) ids.train.push_back(run.data.ids[p]);
    for (std::size_t p : s.test) ids.test.push_back(run.data.ids[p]);
    r.splits.push_back(std::move(ids));
  }
  for (std::size_t e = 0; e < run.n_enc(); ++e)
    for (std::size_t c = 0; c < run.n_clf(); ++c) r.rows.push_back(MakeRow(run, e, c));
  return r;
}

}  // namespace

Result<BaselinesResult> RunBaselines(const Corpus& corpus, const QuestionCatalogue& catalogue,
                                     const BaselinesOptions& options) {
  BaselinesRun run;
  SCREENER_RETURN_IF_ERROR(PrepareRun(corpus, options, &run));
  SCREENER_RETURN_IF_ERROR(EncodeSharedMeans(&run));
  SCREENER_RETURN_IF_ERROR(RunAllTasks(&run));
  return AssembleResult(run, corpus, catalogue);
}

}  // namespace screener
