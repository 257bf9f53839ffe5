#include "models/eval/baselines.h"

#include <atomic>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/hash.h"
#include "common/random.h"
#include "common/stats.h"
#include "models/learn/versions.h"
#include "models/text/encoding_cache.h"
#include "models/torchscript/any_encoder.h"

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

}  // namespace

Result<std::string> RunBaselines(const Corpus& corpus, const QuestionCatalogue& catalogue,
                                 const BaselinesOptions& options) {
  int unlabelled = 0;
  SCREENER_ASSIGN_OR_RETURN(ParticipantTexts data, CollectParticipantTexts(corpus, &unlabelled));
  SCREENER_ASSIGN_OR_RETURN(std::vector<Split> splits,
                            StratifiedShuffleSplits(data.labels, options.splits));
  std::vector<EncoderSpec> encoders = options.encoders;
  if (encoders.empty())
    for (const char* k : {"counts", "lexical", "fasttext"}) {
      EncoderSpec spec;
      spec.kind = k;
      encoders.push_back(spec);
    }
  for (const std::string& c : options.classifiers)
    SCREENER_RETURN_IF_ERROR(MakeClassifier(c).status());

  // Fitted encoders write into a private work directory.
  std::string tmpl =
      (std::filesystem::temp_directory_path() / "screener-baselines-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) return Status::IOError("cannot create a temporary directory");
  const std::string work_dir = tmpl;
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{work_dir};

  const std::size_t n_enc = encoders.size(), n_clf = options.classifiers.size();
  const std::size_t n_split = splits.size();
  // results[e][c][s]
  std::vector<std::vector<std::vector<CellResult>>> results(
      n_enc, std::vector<std::vector<CellResult>>(n_clf, std::vector<CellResult>(n_split)));
  std::vector<std::vector<std::string>> encoder_ids(n_enc, std::vector<std::string>(n_split));
  std::vector<std::vector<std::size_t>> encoder_dims(n_enc, std::vector<std::size_t>(n_split, 0));

  // Encoders that do not fit are built once and every participant encoded
  // once; splits take rows of that matrix.
  std::vector<std::unique_ptr<Encoder>> shared(n_enc);
  std::vector<Matrix> shared_means(n_enc);
  for (std::size_t e = 0; e < n_enc; ++e) {
    if (EncoderNeedsFitting(encoders[e])) continue;
    SCREENER_ASSIGN_OR_RETURN(shared[e], MakeAnyEncoder(encoders[e], {}, options.splits.seed));
    SCREENER_ASSIGN_OR_RETURN(
        shared_means[e],
        AllParticipantMeans(data, *shared[e], options.cache_dir, options.encode_progress));
  }

  const int total = static_cast<int>(n_split * n_enc);
  std::atomic<int> next{0}, done{0};
  std::mutex mu;
  Status first_error;
  auto run_task = [&](int task) -> Status {
    const std::size_t s = static_cast<std::size_t>(task) / n_enc;
    const std::size_t e = static_cast<std::size_t>(task) % n_enc;
    const Split& split = splits[s];
    const std::uint64_t split_seed = DeriveSeed(options.splits.seed, s);
    std::unique_ptr<Encoder> fitted;
    const Encoder* encoder = shared[e].get();
    if (!encoder) {
      EncoderSpec spec = encoders[e];
      spec.work_dir = work_dir + "/split" + std::to_string(s) + "-enc" + std::to_string(e);
      std::error_code ec;
      std::filesystem::create_directories(spec.work_dir, ec);
      if (ec) return Status::IOError(spec.work_dir + ": cannot create: " + ec.message());
      SCREENER_ASSIGN_OR_RETURN(fitted,
                                MakeAnyEncoder(spec, TrainingTexts(data, split.train),
                                               DeriveSeed(split_seed, Fnv1a64(encoders[e].kind))));
      encoder = fitted.get();
    }
    encoder_ids[e][s] = encoder->id();  // this task's own slots
    encoder_dims[e][s] = encoder->dim();
    Matrix train_x, test_x;
    if (fitted) {
      SCREENER_ASSIGN_OR_RETURN(train_x, ParticipantMeans(data, *encoder, split.train));
      SCREENER_ASSIGN_OR_RETURN(test_x, ParticipantMeans(data, *encoder, split.test));
    } else {
      train_x = shared_means[e].Rows(split.train);
      test_x = shared_means[e].Rows(split.test);
    }
    Standardizer standardizer;
    standardizer.Fit(train_x);
    train_x = standardizer.Transform(train_x);
    test_x = standardizer.Transform(test_x);
    std::vector<int> train_y, test_y;
    for (std::size_t p : split.train) train_y.push_back(data.labels[p]);
    for (std::size_t p : split.test) test_y.push_back(data.labels[p]);
    for (std::size_t c = 0; c < n_clf; ++c) {
      SCREENER_ASSIGN_OR_RETURN(auto clf, MakeClassifier(options.classifiers[c]));
      Status st = clf->Fit(train_x, train_y, DeriveSeed(split_seed, 200 + c));
      if (!st.ok())
        return st.WithContext("split " + std::to_string(s) + ", " + encoders[e].kind + ", " +
                              options.classifiers[c]);
      SCREENER_ASSIGN_OR_RETURN(std::vector<double> p, clf->PredictProba(test_x));
      results[e][c][s] = {ComputeMetrics(p, test_y), clf->HyperparametersJson()};
    }
    return Status::Ok();
  };
  auto worker = [&] {
    for (;;) {
      const int task = next.fetch_add(1);
      if (task >= total) return;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (!first_error.ok()) return;
      }
      Status st;
      try {
        st = run_task(task);
      } catch (const std::exception& ex) {  // never let an exception end the process
        st = Status::Internal(std::string("baselines task failed: ") + ex.what());
      }
      std::lock_guard<std::mutex> lock(mu);
      if (!st.ok() && first_error.ok()) first_error = st;
      const int d = ++done;
      if (options.progress) options.progress(d, total);
    }
  };
  std::vector<std::thread> pool;
  const int threads = std::max(1, std::min(options.threads, total));
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!first_error.ok()) return first_error;

  // The results document.
  nlohmann::ordered_json doc;
  doc["format"] = "screener-baselines";
  doc["version"] = 1;
  doc["seed"] = options.splits.seed;
  int mci = 0;
  for (int l : data.labels) mci += l;
  doc["corpus"] = {{"transcripts_sha256", corpus.transcripts_sha256},
                   {"participants", data.ids.size()},
                   {"mci", mci},
                   {"nl", static_cast<int>(data.ids.size()) - mci},
                   {"unlabelled_skipped", unlabelled}};
  doc["catalogue_sha256"] = catalogue.content_hash();
  doc["versions"] = VersionsJson();
  nlohmann::ordered_json split_json = nlohmann::ordered_json::array();
  for (const Split& s : splits) {
    nlohmann::ordered_json tr = nlohmann::ordered_json::array(),
                           te = nlohmann::ordered_json::array();
    for (std::size_t p : s.train) tr.push_back(data.ids[p]);
    for (std::size_t p : s.test) te.push_back(data.ids[p]);
    split_json.push_back({{"train", tr}, {"test", te}});
  }
  doc["splits"] = {
      {"count", n_split}, {"test_fraction", options.splits.test_fraction}, {"indices", split_json}};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  static const char* kMetrics[] = {"auc", "sensitivity", "specificity", "f1"};
  for (std::size_t e = 0; e < n_enc; ++e) {
    for (std::size_t c = 0; c < n_clf; ++c) {
      nlohmann::ordered_json row;
      row["encoder"] = encoders[e].kind;
      row["encoder_ids"] = encoder_ids[e];
      row["dims"] = encoder_dims[e];
      // A user-supplied model is fixed for all splits: if it was trained on this
      // corpus it has seen the test participants (see docs/encoders.md).
      row["fitted_per_split"] = EncoderNeedsFitting(encoders[e]);
      row["classifier"] = options.classifiers[c];
      nlohmann::ordered_json per = nlohmann::ordered_json::array();
      std::vector<double> values[4];
      for (std::size_t s = 0; s < n_split; ++s) {
        const BinaryMetrics& m = results[e][c][s].metrics;
        const double v[4] = {m.auc, m.sensitivity, m.specificity, m.f1};
        nlohmann::ordered_json one;
        for (int k = 0; k < 4; ++k) {
          one[kMetrics[k]] = v[k];
          values[k].push_back(v[k]);
        }
        one["hyperparameters"] = nlohmann::ordered_json::parse(results[e][c][s].hyperparameters);
        per.push_back(one);
      }
      nlohmann::ordered_json mean, sd;
      for (int k = 0; k < 4; ++k) {
        MeanSd ms = Summarise(values[k]);
        mean[kMetrics[k]] = ms.mean;
        sd[kMetrics[k]] = ms.sd;
      }
      row["mean"] = mean;
      row["sd"] = sd;
      row["per_split"] = per;
      rows.push_back(row);
    }
  }
  doc["results"] = rows;
  return doc.dump(2) + "\n";
}

}  // namespace screener
