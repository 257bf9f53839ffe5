#include "client/prediction_text.h"

#include <cstdio>

namespace screener::client {

std::string PredictionSummary(double p_mci, const std::string& label, int answers,
                              bool early_stop) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "P(MCI) %.3f -> %s from %d answer%s (advice: %s)", p_mci,
                label.c_str(), answers, answers == 1 ? "" : "s", early_stop ? "stop" : "continue");
  return buf;
}

std::string ShortId(const std::string& id) { return id.size() > 12 ? id.substr(0, 12) : id; }

std::string PredictionSummary(const api::PredictionBody& p) {
  if (p.label.empty()) return "no prediction yet";
  return PredictionSummary(p.p_mci, p.label, p.answers, p.early_stop);
}

}  // namespace screener::client
