// The encoder factory of programs that link libtorch: every kind of
// MakeEncoder (models/text/encoder_factory.h) plus the TorchScript encoder.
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
// spec.torchscript_vocab (kInvalidArgument without them).
Result<std::unique_ptr<Encoder>> MakeAnyEncoder(const EncoderSpec& spec,
                                                const std::vector<std::string>& training_texts,
                                                std::uint64_t seed);

}  // namespace screener
