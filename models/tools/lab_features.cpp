#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/hash.h"
#include "common/random.h"
#include "models/eval/baselines.h"
#include "models/text/any_encoder.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

// The texts a fitting encoder kind is fitted on: every labelled
// participant's (a feature export), or with fit_split K the training side of
// split K only, which reproduces what `baselines` feeds its classifiers on
// that split. Errors: kInvalidArgument for a split index out of range.
Result<std::vector<std::string>> FitTexts(const ParticipantTexts& data, const SplitOptions& splits,
                                          int fit_split) {
  std::vector<std::string> texts;
  if (fit_split < 0) {
    for (const auto& t : data.texts) texts.insert(texts.end(), t.begin(), t.end());
    return texts;
  }
  SCREENER_ASSIGN_OR_RETURN(std::vector<Split> sp, StratifiedShuffleSplits(data.labels, splits));
  if (fit_split >= static_cast<int>(sp.size()))
    return Status::InvalidArgument("--fit-split " + std::to_string(fit_split) +
                                   " out of range (0.." + std::to_string(sp.size() - 1) + ")");
  for (std::size_t p : sp[static_cast<std::size_t>(fit_split)].train)
    texts.insert(texts.end(), data.texts[p].begin(), data.texts[p].end());
  return texts;
}

// The encoder fitted (when its kind fits) in a temporary work directory that
// is removed afterwards, and every participant's mean vector.
Result<Matrix> EncodeMeans(const ParticipantTexts& data, EncoderSpec spec,
                           const std::vector<std::string>& fit_texts, std::uint64_t fit_seed,
                           std::unique_ptr<Encoder>* encoder) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "screener-features-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) return Status::IOError("cannot create a temporary directory");
  spec.work_dir = tmpl;
  auto enc = MakeAnyEncoder(spec, fit_texts, fit_seed);
  std::error_code ec;
  if (!enc.ok()) {
    std::filesystem::remove_all(tmpl, ec);
    return enc.status();
  }
  std::vector<std::size_t> all(data.ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  auto m = ParticipantMeans(data, **enc, all);
  std::filesystem::remove_all(tmpl, ec);
  *encoder = std::move(*enc);
  return m;
}

// participant,label,<dimension names> and one row per participant (%.9g).
std::string FeaturesCsv(const ParticipantTexts& data, const Encoder& encoder, const Matrix& m) {
  std::string csv = "participant,label";
  for (const std::string& n : encoder.dimension_names()) csv += "," + n;
  csv += "\n";
  char buf[32];
  for (std::size_t p = 0; p < data.ids.size(); ++p) {
    csv += data.ids[p] + (data.labels[p] ? ",MCI" : ",NL");
    for (std::size_t d = 0; d < m.cols; ++d) {
      std::snprintf(buf, sizeof(buf), ",%.9g", m.at(p, d));
      csv += buf;
    }
    csv += "\n";
  }
  return csv;
}

// The split indices as participant ids (format screener-splits, version 1).
std::string SplitsJson(const ParticipantTexts& data, const SplitOptions& splits,
                       const std::vector<Split>& sp) {
  nlohmann::ordered_json j;
  j["format"] = "screener-splits";
  j["version"] = 1;
  j["seed"] = splits.seed;
  j["test_fraction"] = splits.test_fraction;
  j["participants"] = data.ids;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Split& s : sp) {
    nlohmann::ordered_json tr = nlohmann::ordered_json::array(),
                           te = nlohmann::ordered_json::array();
    for (std::size_t i : s.train) tr.push_back(data.ids[i]);
    for (std::size_t i : s.test) te.push_back(data.ids[i]);
    list.push_back({{"train", tr}, {"test", te}});
  }
  j["splits"] = list;
  return j.dump(2) + "\n";
}

// What `features` wrote, printed as text or (--json) as JSON.
struct FeaturesWritten {
  std::string out, splits_out, encoder;
  std::size_t participants = 0, dimensions = 0, splits = 0;

  void Print(bool json) const {
    if (json) {
      const nlohmann::ordered_json j = {
          {"features", out},
          {"participants", participants},
          {"dimensions", dimensions},
          {"encoder", encoder},
          {"splits_out",
           splits_out.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(splits_out)},
          {"splits",
           splits_out.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(splits)}};
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("wrote %s: %zu participants x %zu dimensions of %s\n", out.c_str(), participants,
                dimensions, encoder.c_str());
    if (!splits_out.empty()) std::printf("wrote %s: %zu splits\n", splits_out.c_str(), splits);
  }
};

int RunFeatures(const std::string& corpus_dir, const std::string& encoder,
                const EncoderFlags& files, const std::string& out, const std::string& splits_out,
                const SplitOptions& splits, int fit_split, const std::string& catalogue,
                bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(corpus_dir, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  auto data = CollectParticipantTexts(*corpus);
  if (!data.ok()) return Fail(data.status());
  auto fit_texts = FitTexts(*data, splits, fit_split);
  if (!fit_texts.ok()) return Fail(fit_texts.status());
  // The fitting seed `baselines` derives for this encoder kind on split K.
  const std::uint64_t fit_seed =
      fit_split < 0 ? splits.seed
                    : DeriveSeed(DeriveSeed(splits.seed, static_cast<std::uint64_t>(fit_split)),
                                 Fnv1a64(encoder));
  std::unique_ptr<Encoder> enc;
  auto m = EncodeMeans(*data, files.Spec(encoder), *fit_texts, fit_seed, &enc);
  if (!m.ok()) return Fail(m.status());
  Status st = WriteFileAtomically(out, FeaturesCsv(*data, *enc, *m));
  if (!st.ok()) return Fail(st);
  FeaturesWritten written{out, splits_out, enc->id(), data->ids.size(), m->cols, 0};
  if (!splits_out.empty()) {
    auto sp = StratifiedShuffleSplits(data->labels, splits);
    if (!sp.ok()) return Fail(sp.status());
    st = WriteFileAtomically(splits_out, SplitsJson(*data, splits, *sp));
    if (!st.ok()) return Fail(st);
    written.splits = sp->size();
  }
  written.Print(json);
  return kExitOk;
}

}  // namespace

LabCommand AddFeaturesCommand(CLI::App* app, const std::string* catalogue) {
  struct Args {
    std::string corpus, encoder, out, splits_out;
    EncoderFlags files;
    SplitOptions splits;
    int fit_split = -1;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* fe = app->add_subcommand("features", "participant-level feature matrix as CSV");
  fe->add_option("--corpus", a->corpus, "imported corpus directory with labels.csv")->required();
  fe->add_option("--encoder", a->encoder, "counts, lexical, fasttext or torchscript")->required();
  fe->add_option("--out", a->out, "features.csv to write")->required();
  fe->add_option("--splits-out", a->splits_out, "also write the split indices (JSON)");
  fe->add_option("--fit-split", a->fit_split,
                 "fit counts/fasttext on the training side of this split only (as baselines does)");
  fe->add_flag("--json", a->json, "print what was written as JSON");
  a->files.Add(fe);
  AddSplitFlags(fe, &a->splits);
  return {fe, [a, catalogue] {
            return RunFeatures(a->corpus, a->encoder, a->files, a->out, a->splits_out, a->splits,
                               a->fit_split, *catalogue, a->json);
          }};
}

}  // namespace screener
