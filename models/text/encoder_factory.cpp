#include "models/text/encoder_factory.h"

#include <filesystem>

#include "models/text/counts_encoder.h"
#include "models/text/fasttext_encoder.h"
#include "models/text/lexical_encoder.h"

namespace screener {

const std::vector<std::string>& EncoderKinds() {
  static const std::vector<std::string> kKinds = {"counts", "fasttext", "lexical", "torchscript"};
  return kKinds;
}

bool EncoderNeedsFitting(const EncoderSpec& spec) {
  return spec.kind == "counts" || (spec.kind == "fasttext" && spec.fasttext_bin.empty());
}

Result<std::unique_ptr<Encoder>> MakeEncoder(const EncoderSpec& spec,
                                             const std::vector<std::string>& training_texts,
                                             std::uint64_t seed) {
  if (spec.kind == "counts") {
    SCREENER_ASSIGN_OR_RETURN(auto e, CountsEncoder::Fit(training_texts));
    return std::unique_ptr<Encoder>(std::move(e));
  }
  if (spec.kind == "lexical") {
    const std::string path = spec.lexical_categories.empty()
                                 ? LexicalEncoder::DefaultCategoriesPath()
                                 : spec.lexical_categories;
    SCREENER_ASSIGN_OR_RETURN(auto e, LexicalEncoder::Load(path));
    return std::unique_ptr<Encoder>(std::move(e));
  }
  if (spec.kind == "fasttext") {
    if (!spec.fasttext_bin.empty()) {
      SCREENER_ASSIGN_OR_RETURN(auto e, FasttextEncoder::Load(spec.fasttext_bin));
      return std::unique_ptr<Encoder>(std::move(e));
    }
    if (spec.work_dir.empty())
      return Status::InvalidArgument("fasttext: training needs a work directory");
    FasttextTrainOptions o;
    o.seed = seed;
    SCREENER_ASSIGN_OR_RETURN(
        auto e, FasttextEncoder::Train(training_texts, o, spec.work_dir + "/fasttext.bin"));
    return std::unique_ptr<Encoder>(std::move(e));
  }
  if (spec.kind == "torchscript")
    return Status::FailedPrecondition(
        "the torchscript encoder needs libtorch, which this program does not link "
        "(screener-lab and screener-server do)");
  std::string known;
  for (const auto& k : EncoderKinds()) known += (known.empty() ? "" : ", ") + k;
  return Status::InvalidArgument("unknown encoder \"" + spec.kind + "\" (known: " + known + ")");
}

}  // namespace screener
