// How the client's commands (interview, simulate, sessions show, replay)
// write a prediction on a terminal, in one form:
//   "P(MCI) 0.412 -> NL from 3 answers (advice: continue)".
// The advice is the server's early_stop (the bundle's stop rule): "stop" or
// "continue".
//
// Thread-safety: pure functions.
#pragma once

#include <string>

#include "common/api/v1.h"

namespace screener::client {

// `label` "MCI" or "NL" (P(MCI) >= 0.5); `answers` the answers the
// prediction rests on.
std::string PredictionSummary(double p_mci, const std::string& label, int answers, bool early_stop);
// The same for a Prediction body; "no prediction yet" before any answer.
std::string PredictionSummary(const api::PredictionBody& p);
// A bundle id as the terminal shows it: its first 12 characters.
std::string ShortId(const std::string& id);

}  // namespace screener::client
