#include "models/eval/report_util.h"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace screener::report_internal {

std::string HtmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string Fmt(const char* format, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, a, b);
  return buf;
}

std::string HtmlPageStart(const std::string& title, const std::string& extra_css) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
         HtmlEscape(title) +
         "</title><style>"
         "body{font-family:system-ui,sans-serif;margin:2em;color:#222}"
         "table{border-collapse:collapse}th,td{padding:4px 10px;border-bottom:1px solid #ddd;"
         "text-align:right}th:first-child,td:first-child{text-align:left}"
         "caption{text-align:left;font-weight:600;margin-bottom:6px}.note{color:#555;font-size:90%"
         "}" +
         extra_css + "</style></head><body>\n";
}

std::string VersionsText(const std::string& versions_json) {
  // By name (the order the report has always shown).
  const nlohmann::json versions =
      nlohmann::json::parse(versions_json, nullptr, /*allow_exceptions=*/false);
  if (!versions.is_object()) return "";
  std::string s;
  for (const auto& [name, value] : versions.items())
    s += (s.empty() ? "" : ", ") + name + " " +
         (value.is_string() ? value.get<std::string>() : value.dump());
  return s;
}

const char* PolicyTitle(const std::string& p) {
  if (p == "corpus_all") return "Corpus, all turns";
  if (p == "corpus") return "Corpus@k (first k real questions, real responses)";
  if (p == "rl_T") return "RL(T=k): agent trained and run with budget k";
  if (p == "pi") return "π*@k: the T=max agent's episode truncated at k";
  if (p == "pi_real") return "π*@k with real responses where answered";
  if (p == "random") return "Random questions @k";
  if (p == "ranked") return "Fixed order ranked by univariate AUC @k";
  return nullptr;
}

}  // namespace screener::report_internal
