#include "models/eval/baselines_result.h"

#include "models/runtime/json_fields.h"

namespace screener {
namespace {

using json_fields::FieldError;
using json_fields::Json;
using json_fields::JsonNode;

constexpr const char* kBaselinesFormat = "screener-baselines";

Json MetricsJson(const BaselineMetrics& m) {
  Json j;
  for (std::size_t k = 0; k < kBaselineMetricCount; ++k) j[kBaselineMetricKeys[k]] = m.value[k];
  return j;
}

Json RowJson(const BaselineRow& r) {
  Json row;
  row["encoder"] = r.encoder;
  row["encoder_ids"] = r.encoder_ids;
  row["dims"] = r.dims;
  row["fitted_per_split"] = r.fitted_per_split;
  row["classifier"] = r.classifier;
  row["mean"] = MetricsJson(r.mean);
  row["sd"] = MetricsJson(r.sd);
  Json per = Json::array();
  for (const BaselineSplitResult& s : r.per_split) {
    Json one = MetricsJson(s.metrics);
    one["hyperparameters"] = Json::parse(s.hyperparameters_json);
    per.push_back(one);
  }
  row["per_split"] = per;
  return row;
}

Json SplitsJson(const BaselinesResult& r) {
  Json indices = Json::array();
  for (const BaselineSplitIds& s : r.splits)
    indices.push_back({{"train", s.train}, {"test", s.test}});
  return {{"count", r.splits.size()}, {"test_fraction", r.test_fraction}, {"indices", indices}};
}

BaselineMetrics ReadMetrics(const JsonNode& n) {
  BaselineMetrics m;
  for (std::size_t k = 0; k < kBaselineMetricCount; ++k)
    m.value[k] = n.At(kBaselineMetricKeys[k]).Number();
  return m;
}

std::vector<std::string> ReadStrings(const JsonNode& n) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.Size(); ++i) out.push_back(n.Index(i).String());
  return out;
}

BaselineRow ReadRow(const JsonNode& n) {
  BaselineRow r;
  r.encoder = n.At("encoder").String();
  r.encoder_ids = ReadStrings(n.At("encoder_ids"));
  const JsonNode dims = n.At("dims");
  for (std::size_t i = 0; i < dims.Size(); ++i)
    r.dims.push_back(static_cast<std::size_t>(dims.Index(i).Unsigned()));
  r.fitted_per_split = n.At("fitted_per_split").Bool();
  r.classifier = n.At("classifier").String();
  r.mean = ReadMetrics(n.At("mean"));
  r.sd = ReadMetrics(n.At("sd"));
  const JsonNode per = n.At("per_split");
  for (std::size_t i = 0; i < per.Size(); ++i) {
    const JsonNode s = per.Index(i);
    r.per_split.push_back({ReadMetrics(s), s.At("hyperparameters").ObjectText()});
  }
  return r;
}

void ReadCorpusAndSplits(const JsonNode& d, BaselinesResult* r) {
  const JsonNode corpus = d.At("corpus");
  r->transcripts_sha256 = corpus.At("transcripts_sha256").String();
  r->participants = static_cast<std::size_t>(corpus.At("participants").Unsigned());
  r->mci = static_cast<int>(corpus.At("mci").Integer());
  r->nl = static_cast<int>(corpus.At("nl").Integer());
  r->unlabelled_skipped = static_cast<int>(corpus.At("unlabelled_skipped").Integer());
  const JsonNode splits = d.At("splits");
  r->test_fraction = splits.At("test_fraction").Number();
  const JsonNode indices = splits.At("indices");
  for (std::size_t i = 0; i < indices.Size(); ++i)
    r->splits.push_back(
        {ReadStrings(indices.Index(i).At("train")), ReadStrings(indices.Index(i).At("test"))});
}

BaselinesResult ReadBaselines(const JsonNode& d) {
  if (!d.Has("format") || d.At("format").value() != kBaselinesFormat)
    throw FieldError{"not a baselines result: \"format\" is not \"screener-baselines\""};
  BaselinesResult r;
  r.seed = d.At("seed").Unsigned();
  ReadCorpusAndSplits(d, &r);
  r.catalogue_sha256 = d.At("catalogue_sha256").String();
  r.versions_json = d.At("versions").ObjectText();
  const JsonNode rows = d.At("results");
  for (std::size_t i = 0; i < rows.Size(); ++i) r.rows.push_back(ReadRow(rows.Index(i)));
  if (r.rows.empty()) throw FieldError{"no rows"};
  return r;
}

}  // namespace

std::string BaselinesResult::ToJson() const {
  Json doc;
  doc["format"] = kBaselinesFormat;
  doc["version"] = 1;
  doc["seed"] = seed;
  doc["corpus"] = {{"transcripts_sha256", transcripts_sha256},
                   {"participants", participants},
                   {"mci", mci},
                   {"nl", nl},
                   {"unlabelled_skipped", unlabelled_skipped}};
  doc["catalogue_sha256"] = catalogue_sha256;
  doc["versions"] = Json::parse(versions_json);
  doc["splits"] = SplitsJson(*this);
  Json rows_json = Json::array();
  for (const BaselineRow& r : rows) rows_json.push_back(RowJson(r));
  doc["results"] = rows_json;
  return doc.dump(2) + "\n";
}

Result<BaselinesResult> BaselinesResult::FromJson(const std::string& text) {
  return json_fields::ReadDocument<BaselinesResult>(text, "baselines result", ReadBaselines);
}

}  // namespace screener
