#include "models/torchscript/any_encoder.h"

#include "models/torchscript/torchscript_encoder.h"

namespace screener {

Result<std::unique_ptr<Encoder>> MakeAnyEncoder(const EncoderSpec& spec,
                                                const std::vector<std::string>& training_texts,
                                                std::uint64_t seed) {
  if (spec.kind != "torchscript") return MakeEncoder(spec, training_texts, seed);
  if (spec.torchscript_module.empty() || spec.torchscript_vocab.empty())
    return Status::InvalidArgument(
        "torchscript: needs a module (--model FILE.pt) and its vocabulary (--vocab vocab.txt)");
  SCREENER_ASSIGN_OR_RETURN(
      auto e, TorchscriptEncoder::Load(spec.torchscript_module, spec.torchscript_vocab, {}));
  return std::unique_ptr<Encoder>(std::move(e));
}

}  // namespace screener
