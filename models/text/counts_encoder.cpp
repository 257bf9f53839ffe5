#include "models/text/counts_encoder.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <unordered_set>
#include <utility>

#include "common/corpus.h"
#include "common/hash.h"
#include "models/text/word_tokens.h"

namespace screener {
namespace {

constexpr const char* kFormat = "screener-counts-vocabulary";
constexpr int kCountsFormatVersion = 1;
constexpr std::size_t kCountsIdHexDigits = 12;

Status CheckOptions(const CountsOptions& o) {
  if (o.min_df < 1)
    return Status::InvalidArgument("counts: min_df must be >= 1, got " + std::to_string(o.min_df));
  if (o.max_vocab < 1)
    return Status::InvalidArgument("counts: max_vocab must be >= 1, got " +
                                   std::to_string(o.max_vocab));
  return Status::Ok();
}

Status CheckUtf8(std::string_view text, std::string_view what) {
  std::size_t bad = 0;
  if (!IsValidUtf8(text, &bad))
    return Status::InvalidArgument(std::string(what) + ": invalid UTF-8 at byte " +
                                   std::to_string(bad));
  return Status::Ok();
}

std::string CanonicalVocabularyText(const std::vector<std::string>& words, const CountsOptions& o) {
  std::string text =
      "min_df=" + std::to_string(o.min_df) + ";max_vocab=" + std::to_string(o.max_vocab) + "\n";
  for (const auto& w : words) {
    text += w;
    text += '\n';
  }
  return text;
}

}  // namespace

CountsEncoder::CountsEncoder(std::vector<std::string> words, CountsOptions options)
    : words_(std::move(words)), options_(options) {
  index_.reserve(words_.size());
  for (std::size_t i = 0; i < words_.size(); ++i) index_.emplace(words_[i], i);
  id_ = "counts/v1/" +
        Sha256Hex(CanonicalVocabularyText(words_, options_)).substr(0, kCountsIdHexDigits);
}

Result<std::unique_ptr<CountsEncoder>> CountsEncoder::Fit(
    const std::vector<std::string>& training_texts, CountsOptions options) {
  SCREENER_RETURN_IF_ERROR(CheckOptions(options));
  std::unordered_map<std::string, int> df;
  std::vector<std::string> tokens;
  std::unordered_set<std::string_view> seen;
  for (std::size_t i = 0; i < training_texts.size(); ++i) {
    SCREENER_RETURN_IF_ERROR(
        CheckUtf8(training_texts[i], "counts: training text " + std::to_string(i)));
    TokenizeWords(training_texts[i], &tokens);
    seen.clear();
    for (const auto& t : tokens)
      if (seen.insert(t).second) ++df[t];
  }
  std::vector<std::pair<std::string, int>> kept;
  for (auto& [word, n] : df)
    if (n >= options.min_df) kept.emplace_back(word, n);
  if (kept.empty())
    return Status::InvalidArgument(
        "counts: no word occurs in at least min_df=" + std::to_string(options.min_df) + " of the " +
        std::to_string(training_texts.size()) + " training texts");
  // Highest document frequency first, ties by the word's bytes.
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  if (kept.size() > static_cast<std::size_t>(options.max_vocab))
    kept.resize(static_cast<std::size_t>(options.max_vocab));
  std::vector<std::string> words;
  words.reserve(kept.size());
  for (auto& [word, n] : kept) words.push_back(std::move(word));
  std::sort(words.begin(), words.end());
  return std::unique_ptr<CountsEncoder>(new CountsEncoder(std::move(words), options));
}

std::string CountsEncoder::SaveToString() const {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = kCountsFormatVersion;
  j["min_df"] = options_.min_df;
  j["max_vocab"] = options_.max_vocab;
  j["id"] = id_;
  j["words"] = words_;
  return j.dump(1) + "\n";
}

Status CountsEncoder::Save(const std::string& path) const {
  return WriteFileAtomically(path, SaveToString());
}

Result<std::unique_ptr<CountsEncoder>> CountsEncoder::LoadFromString(std::string_view json) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("counts vocabulary: malformed JSON: ") + e.what());
  }
  auto bad = [](const std::string& what) {
    return Status::InvalidArgument("counts vocabulary: " + what);
  };
  if (!j.is_object()) return bad("expected a JSON object");
  if (!j.contains("format") || !j["format"].is_string() || j["format"] != kFormat)
    return bad(std::string("\"format\" must be \"") + kFormat + "\"");
  if (!j.contains("version") || !j["version"].is_number_integer())
    return bad("\"version\" must be an integer");
  if (j["version"].get<std::int64_t>() != kCountsFormatVersion)
    return bad("unsupported version " + j["version"].dump() + " (this build reads version " +
               std::to_string(kCountsFormatVersion) + ")");
  CountsOptions o;
  for (const char* key : {"min_df", "max_vocab"}) {
    if (!j.contains(key) || !j[key].is_number_integer())
      return bad(std::string("\"") + key + "\" must be an integer");
    const auto v = j[key].get<std::int64_t>();
    if (v < 1 || v > 1'000'000'000) return bad(std::string("\"") + key + "\" out of range");
    (std::string_view(key) == "min_df" ? o.min_df : o.max_vocab) = static_cast<int>(v);
  }
  if (!j.contains("words") || !j["words"].is_array()) return bad("\"words\" must be an array");
  const auto& arr = j["words"];
  if (arr.empty()) return bad("\"words\" is empty");
  if (arr.size() > static_cast<std::size_t>(o.max_vocab))
    return bad("\"words\" has " + std::to_string(arr.size()) +
               " entries, more than max_vocab=" + std::to_string(o.max_vocab));
  std::vector<std::string> words;
  words.reserve(arr.size());
  std::vector<std::string> tokens;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string where = "words[" + std::to_string(i) + "]";
    if (!arr[i].is_string()) return bad(where + " is not a string");
    std::string w = arr[i].get<std::string>();
    SCREENER_RETURN_IF_ERROR(CheckUtf8(w, "counts vocabulary: " + where));
    TokenizeWords(w, &tokens);
    if (tokens.size() != 1 || tokens[0] != w)
      return bad(where + " \"" + w + "\" is not a single normalised token");
    if (!words.empty() && !(words.back() < w))
      return bad(where + " \"" + w + "\" is duplicated or out of order (words must be sorted)");
    words.push_back(std::move(w));
  }
  return std::unique_ptr<CountsEncoder>(new CountsEncoder(std::move(words), o));
}

Result<std::unique_ptr<CountsEncoder>> CountsEncoder::Load(const std::string& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  auto enc = LoadFromString(*text);
  if (!enc.ok()) return enc.status().WithContext(path);
  return enc;
}

std::vector<std::string> CountsEncoder::dimension_names() const {
  std::vector<std::string> names;
  names.reserve(words_.size());
  for (const auto& w : words_) names.push_back("w:" + w);
  return names;
}

Status CountsEncoder::Encode(std::string_view text, float* out) const {
  SCREENER_RETURN_IF_ERROR(CheckUtf8(text, "counts: text"));
  std::fill(out, out + words_.size(), 0.0f);
  thread_local std::vector<std::string> tokens;
  TokenizeWords(text, &tokens);
  if (tokens.empty()) return Status::Ok();
  for (const auto& t : tokens) {
    auto it = index_.find(t);
    if (it != index_.end()) out[it->second] += 1.0f;
  }
  // Counts are exact in float up to 2^24 tokens; one division per dimension.
  const auto n = static_cast<float>(tokens.size());
  for (std::size_t i = 0; i < words_.size(); ++i)
    if (out[i] != 0.0f) out[i] /= n;
  return Status::Ok();
}

}  // namespace screener
