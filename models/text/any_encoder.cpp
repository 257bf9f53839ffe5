#include "models/text/any_encoder.h"

#include "common/torch_plugin.h"

namespace screener {

Result<std::unique_ptr<Encoder>> MakeAnyEncoder(const EncoderSpec& spec,
                                                const std::vector<std::string>& training_texts,
                                                std::uint64_t seed) {
  if (spec.kind != "torchscript") return MakeEncoder(spec, training_texts, seed);
  if (spec.torchscript_module.empty() || spec.torchscript_vocab.empty())
    return Status::InvalidArgument(
        "torchscript: needs a module (--model FILE.pt) and its vocabulary (--vocab vocab.txt)");
  SCREENER_ASSIGN_OR_RETURN(
      auto load, TorchPluginFunction<LoadTorchscriptEncoderFn>(kLoadTorchscriptEncoderSymbol,
                                                               "the torchscript encoder"));
  Result<std::unique_ptr<Encoder>> out =
      Status::Internal("the torchscript encoder returned nothing");
  load(spec.torchscript_module, spec.torchscript_vocab, &out);
  return out;
}

}  // namespace screener
