// The encoder factory of the programs that may run libtorch (the server,
// screener-lab): every kind of MakeEncoder (models/text/encoder_factory.h) plus
// the TorchScript encoder, which the libtorch plugin (common/torch_plugin.h)
// loads; nothing of libtorch is opened for the other kinds.
//
// Thread-safety: a pure function.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "models/text/encoder_factory.h"

namespace screener {

// As MakeEncoder; the torchscript kind needs spec.torchscript_module and
// spec.torchscript_vocab (kInvalidArgument without them), and the plugin
// (kFailedPrecondition when it cannot be opened; TorchscriptEncoder::Load's
// errors otherwise, models/torch/torchscript_encoder.h).
Result<std::unique_ptr<Encoder>> MakeAnyEncoder(const EncoderSpec& spec,
                                                const std::vector<std::string>& training_texts,
                                                std::uint64_t seed);

// The plugin's entry point for the TorchScript encoder (models/torch/plugin.cpp).
inline constexpr char kLoadTorchscriptEncoderSymbol[] = "screener_torch_load_torchscript_encoder";
using LoadTorchscriptEncoderFn = void (*)(const std::string& module_path,
                                          const std::string& vocab_path,
                                          Result<std::unique_ptr<Encoder>>* out);

}  // namespace screener
