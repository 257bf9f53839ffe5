#include "common/question_mapper.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/hash.h"

namespace screener {
namespace {

constexpr std::uint64_t kWordSeed = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kBigramSeed = 0xc2b2ae3d27d4eb4fULL;
constexpr std::uint64_t kCharSeed = 0x165667b19e3779f9ULL;
// Term frequency given to the sentence-form feature (see Features()).
constexpr int kFormWeight = 1;
// Similarity-scale vote a slot value in a remark gives to its topic.
constexpr double kSlotVote = 0.3;

bool IsPlaceholder(std::string_view t) { return t.size() > 2 && t.front() == '<'; }

// Lower-cases ASCII, maps punctuation to spaces, keeps <slot> placeholders
// and apostrophes inside words, folds U+2019 to '\''. Collapses spaces.
std::string Normalise(std::string_view in) {
  std::string out;
  out.reserve(in.size());
  auto space = [&] {
    if (!out.empty() && out.back() != ' ') out.push_back(' ');
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    auto c = static_cast<unsigned char>(in[i]);
    if (c >= 'A' && c <= 'Z') {
      out.push_back(static_cast<char>(c - 'A' + 'a'));
    } else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c >= 0x80) {
      if (c == 0xE2 && i + 2 < in.size() && static_cast<unsigned char>(in[i + 1]) == 0x80 &&
          (static_cast<unsigned char>(in[i + 2]) == 0x99 ||
           static_cast<unsigned char>(in[i + 2]) == 0x98)) {
        out.push_back('\'');  // ’ or ‘
        i += 2;
      } else {
        out.push_back(static_cast<char>(c));
      }
    } else if (c == '\'') {
      out.push_back('\'');
    } else if (c == '<') {
      // A placeholder: <[a-z_]+>, kept whole.
      std::size_t j = i + 1;
      while (j < in.size() && ((in[j] >= 'a' && in[j] <= 'z') || in[j] == '_')) ++j;
      if (j < in.size() && in[j] == '>' && j > i + 1) {
        space();
        out.push_back('<');
        out.append(in.substr(i + 1, j - i - 1));
        out.push_back('>');
        out.push_back(' ');
        i = j;
      } else {
        space();
      }
    } else {
      space();
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

void Tokens(std::string_view s, std::vector<std::string_view>* out) {
  out->clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && s[i] == ' ') ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ') ++j;
    if (j > i) {
      std::string_view t = s.substr(i, j - i);
      // Trim apostrophes at word edges ('cause, friends').
      while (!t.empty() && t.front() == '\'') t.remove_prefix(1);
      while (!t.empty() && t.back() == '\'') t.remove_suffix(1);
      if (!t.empty()) out->push_back(t);
    }
    i = j;
  }
}

// Spoken-question cue words: wh-words, auxiliaries and request verbs that open
// a question; leading discourse fillers are skipped before the check.
bool IsInterrogative(std::string_view raw, const std::vector<std::string_view>& tokens) {
  if (raw.find('?') != std::string_view::npos) return true;
  static const std::unordered_map<std::string_view, bool> kCue = {
      {"what", true},  {"when", true},   {"where", true},    {"who", true},      {"whom", true},
      {"why", true},   {"how", true},    {"which", true},    {"whose", true},    {"did", true},
      {"do", true},    {"does", true},   {"are", true},      {"is", true},       {"was", true},
      {"were", true},  {"have", true},   {"has", true},      {"had", true},      {"can", true},
      {"could", true}, {"would", true},  {"will", true},     {"shall", true},    {"should", true},
      {"may", true},   {"tell", true},   {"describe", true}, {"anyone", true},   {"anything", true},
      {"any", true},   {"so", false},    {"and", false},     {"okay", false},    {"ok", false},
      {"um", false},   {"uh", false},    {"well", false},    {"oh", false},      {"alright", false},
      {"now", false},  {"mm", false},    {"hmm", false},     {"then", false},    {"right", false},
      {"hi", false},   {"hello", false}, {"yeah", false},    {"alright", false}, {"mhm", false},
      {"but", false},  {"also", false},  {"let's", false},   {"see", false}};
  for (std::string_view t : tokens) {
    auto it = kCue.find(t);
    if (it == kCue.end()) return false;
    if (it->second) return true;
  }
  return false;
}

// The normalised slot values of `catalogue` in first-seen order, each with
// its placeholder tokens ("<hobby>", or "<activity>|<hobby>" for a value of
// several slot types).
void CollectSlotValues(const QuestionCatalogue& catalogue,
                       std::unordered_map<std::string, std::string>* value_placeholders,
                       std::vector<std::string>* value_order) {
  for (const SlotType& st : catalogue.slot_types()) {
    for (const std::string& v : st.values) {
      std::string norm = Normalise(v);
      if (norm.empty()) continue;
      auto [it, inserted] = value_placeholders->emplace(norm, "<" + st.name + ">");
      if (inserted) {
        value_order->push_back(norm);
      } else if (it->second.find("<" + st.name + ">") == std::string::npos) {
        it->second += "|<" + st.name + ">";
      }
    }
  }
}

}  // namespace

std::string_view QuestionMapper::TopicOf(Category category) {
  switch (category) {
    case Category::kActivityCheck:
      return "activity";
    case Category::kLivingSituation:
      return "living";
    case Category::kTravel:
      return "travel";
    case Category::kEntertainment:
      return "entertainment";
    case Category::kSocial:
      return "social";
    case Category::kPicture:
      return "picture";
    case Category::kTech:
      return "tech";
    case Category::kOccupation:
      return "occupational";
    case Category::kHobbies:
      return "hobby";
    case Category::kFamily:
      return "family";
    case Category::kPets:
      return "pet";
    default:
      return "";
  }
}

std::string_view QuestionMapper::TopicOfQuestion(std::size_t question) const {
  const Question& q = catalogue_->question(question);
  if (q.category == Category::kUnspecified) return q.unspecified_topic;
  return TopicOf(q.category);
}

QuestionMapper::QuestionMapper(const QuestionCatalogue& catalogue, QuestionMapperOptions options)
    : catalogue_(&catalogue), options_(options) {
  BuildSlotLexicon();
  BuildSlotTopics();
  const std::vector<std::vector<std::uint64_t>> doc_features = BuildDocuments();
  BuildVocabulary(doc_features);
  BuildPostings(doc_features);
  if (options_.cache_capacity > 0)
    cache_.reserve(std::min<std::size_t>(options_.cache_capacity, 1 << 16));
}

void QuestionMapper::BuildSlotLexicon() {
  std::unordered_map<std::string, std::string> value_placeholders;
  std::vector<std::string> value_order;
  CollectSlotValues(*catalogue_, &value_placeholders, &value_order);
  std::vector<std::string_view> toks;
  for (const std::string& v : value_order) {
    Tokens(v, &toks);
    if (toks.empty()) continue;
    SlotValue sv;
    for (auto t : toks) sv.tokens.emplace_back(t);
    sv.placeholders = value_placeholders[v];
    slot_values_[sv.tokens.front()].push_back(std::move(sv));
  }
  // Longest values first so the longest match wins.
  for (auto& [_, list] : slot_values_)
    std::stable_sort(list.begin(), list.end(), [](const SlotValue& a, const SlotValue& b) {
      return a.tokens.size() > b.tokens.size();
    });
}

void QuestionMapper::BuildSlotTopics() {
  std::unordered_map<std::string, std::unordered_map<std::string_view, int>> uses;
  for (std::size_t q = 0; q < catalogue_->size(); ++q) {
    std::string_view topic = TopicOfQuestion(q);
    if (topic.empty()) continue;
    for (const std::string& slot : catalogue_->question(q).slots) ++uses["<" + slot + ">"][topic];
  }
  for (const auto& [placeholder, counts] : uses) {
    std::string_view best;
    int best_n = 0;
    for (const auto& [topic, n] : counts)
      if (n > best_n || (n == best_n && topic < best)) {
        best = topic;
        best_n = n;
      }
    slot_topic_[placeholder] = best;
  }
}

std::vector<std::vector<std::uint64_t>> QuestionMapper::BuildDocuments() {
  std::vector<std::vector<std::uint64_t>> doc_features;
  for (std::size_t q = 0; q < catalogue_->size(); ++q) {
    const Question& question = catalogue_->question(q);
    std::vector<std::string> texts = question.paraphrases;
    if (question.category != Category::kUnspecified) texts.insert(texts.begin(), question.text);
    for (const std::string& t : texts) {
      std::vector<std::uint64_t> f;
      Features(t, Delexicalise(t), &f);
      std::sort(f.begin(), f.end());
      doc_features.push_back(std::move(f));
      doc_question_.push_back(q);
      doc_topic_.push_back(TopicOfQuestion(q));
    }
  }
  return doc_features;
}

void QuestionMapper::BuildVocabulary(const std::vector<std::vector<std::uint64_t>>& doc_features) {
  std::unordered_map<std::uint64_t, std::uint32_t> df;
  for (const auto& f : doc_features) {
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i == 0 || f[i] != f[i - 1]) ++df[f[i]];
  }
  const double n_docs = static_cast<double>(doc_features.size());
  for (const auto& [h, d] : df) {
    vocab_.emplace(h, static_cast<std::uint32_t>(idf_.size()));
    idf_.push_back(static_cast<float>(std::log((1.0 + n_docs) / (1.0 + d)) + 1.0));
  }
  unseen_idf_ = static_cast<float>(std::log(1.0 + n_docs) + 1.0);
  real_docs_ = doc_features.size();
}

void QuestionMapper::BuildPostings(const std::vector<std::vector<std::uint64_t>>& doc_features) {
  std::vector<std::vector<std::pair<std::uint32_t, float>>> columns(idf_.size());
  for (std::uint32_t d = 0; d < doc_features.size(); ++d) {
    const auto& f = doc_features[d];
    std::vector<std::pair<std::uint32_t, float>> weights;
    double norm = 0;
    for (std::size_t i = 0; i < f.size();) {
      std::size_t j = i;
      while (j < f.size() && f[j] == f[i]) ++j;
      std::uint32_t col = vocab_.at(f[i]);
      float w = static_cast<float>(j - i) * idf_[col];
      weights.emplace_back(col, w);
      norm += static_cast<double>(w) * w;
      i = j;
    }
    const float inv = norm > 0 ? static_cast<float>(1.0 / std::sqrt(norm)) : 0.0f;
    for (auto [col, w] : weights) columns[col].emplace_back(d, w * inv);
  }
  posting_start_.push_back(0);
  for (const auto& col : columns) {
    for (auto [d, w] : col) {
      posting_doc_.push_back(d);
      posting_weight_.push_back(w);
    }
    posting_start_.push_back(static_cast<std::uint32_t>(posting_doc_.size()));
  }
}

std::string QuestionMapper::Delexicalise(std::string_view utterance) const {
  const std::string norm = Normalise(utterance);
  std::vector<std::string_view> toks;
  Tokens(norm, &toks);
  std::string out;
  out.reserve(norm.size());
  for (std::size_t i = 0; i < toks.size();) {
    std::size_t consumed = 0;
    const std::string* placeholders = nullptr;
    if (!IsPlaceholder(toks[i])) {
      auto it = slot_values_.find(std::string(toks[i]));
      if (it != slot_values_.end()) {
        for (const SlotValue& sv : it->second) {
          if (i + sv.tokens.size() > toks.size()) continue;
          bool match = true;
          for (std::size_t k = 1; k < sv.tokens.size() && match; ++k)
            match = toks[i + k] == sv.tokens[k];
          if (match) {
            consumed = sv.tokens.size();
            placeholders = &sv.placeholders;
            break;
          }
        }
      }
    }
    if (!out.empty()) out.push_back(' ');
    if (placeholders) {
      out += *placeholders;
      i += consumed;
    } else {
      out.append(toks[i]);
      ++i;
    }
  }
  return out;
}

void QuestionMapper::Features(std::string_view raw, std::string_view delexicalised,
                              std::vector<std::uint64_t>* out) const {
  std::vector<std::string_view> toks;
  Tokens(delexicalised, &toks);
  // Sentence form: questions and remarks (unspecified comments) differ in it.
  const std::uint64_t form =
      Fnv1a64(IsInterrogative(raw, toks) ? "form:question" : "form:remark", kWordSeed);
  for (int i = 0; i < kFormWeight; ++i) out->push_back(form);
  // A token "<a>|<b>" stands for several placeholders at one position.
  std::vector<std::vector<std::string_view>> alts(toks.size());
  for (std::size_t i = 0; i < toks.size(); ++i) {
    std::string_view t = toks[i];
    if (IsPlaceholder(t)) {
      std::size_t start = 0;
      while (start < t.size()) {
        std::size_t bar = t.find('|', start);
        if (bar == std::string_view::npos) bar = t.size();
        alts[i].push_back(t.substr(start, bar - start));
        start = bar + 1;
      }
    } else {
      alts[i].push_back(t);
    }
  }
  char buf[64];
  for (std::size_t i = 0; i < toks.size(); ++i) {
    for (std::string_view a : alts[i]) out->push_back(Fnv1a64(a, kWordSeed));
    if (i + 1 < toks.size()) {
      for (std::string_view a : alts[i])
        for (std::string_view b : alts[i + 1])
          out->push_back(Fnv1a64(b, Fnv1a64(a, kBigramSeed) ^ 0x20));
    }
    if (IsPlaceholder(toks[i]) || toks[i].size() + 2 > sizeof(buf)) continue;
    // Character n-grams of " word ".
    const std::size_t len = toks[i].size() + 2;
    buf[0] = ' ';
    std::copy(toks[i].begin(), toks[i].end(), buf + 1);
    buf[len - 1] = ' ';
    for (std::size_t n = 3; n <= 5; ++n)
      for (std::size_t s = 0; s + n <= len; ++s)
        out->push_back(Fnv1a64(std::string_view(buf + s, n), kCharSeed + n));
  }
}

QuestionMapper::Nearest QuestionMapper::NearestEntry(std::string_view utterance) const {
  thread_local std::vector<std::uint64_t> features;
  thread_local std::vector<float> scores;
  features.clear();
  const std::string delex = Delexicalise(utterance);
  if (delex.empty()) return {FallbackFor("general"), 0.0, {}, 0.0};  // no words at all
  Features(utterance, delex, &features);
  std::sort(features.begin(), features.end());
  const double qnorm = ScoreDocuments(features, &scores);
  Nearest best;
  if (qnorm <= 0) {
    best.question = FallbackFor("general");
    return best;
  }
  std::size_t best_doc = 0;
  for (std::size_t d = 1; d < real_docs_; ++d)
    if (scores[d] > scores[best_doc]) best_doc = d;
  const double inv_norm = 1.0 / std::sqrt(qnorm);
  best.question = doc_question_.empty() ? 0 : doc_question_[best_doc];
  best.score = scores.empty() ? 0.0 : scores[best_doc] * inv_norm;
  VoteTopic(delex, scores, inv_norm, &best);
  return best;
}

double QuestionMapper::ScoreDocuments(const std::vector<std::uint64_t>& features,
                                      std::vector<float>* scores) const {
  scores->assign(doc_topic_.size(), 0.0f);
  double qnorm = 0;
  for (std::size_t i = 0; i < features.size();) {
    std::size_t j = i;
    while (j < features.size() && features[j] == features[i]) ++j;
    const float tf = static_cast<float>(j - i);
    auto it = vocab_.find(features[i]);
    if (it == vocab_.end()) {
      qnorm += static_cast<double>(tf * unseen_idf_) * (tf * unseen_idf_);
    } else {
      const std::uint32_t col = it->second;
      const float w = tf * idf_[col];
      qnorm += static_cast<double>(w) * w;
      for (std::uint32_t p = posting_start_[col]; p < posting_start_[col + 1]; ++p)
        (*scores)[posting_doc_[p]] += w * posting_weight_[p];
    }
    i = j;
  }
  return qnorm;
}

void QuestionMapper::VoteTopic(const std::string& delex, const std::vector<float>& scores,
                               double inv_norm, Nearest* best) const {
  thread_local std::vector<std::uint32_t> order;
  const std::size_t k = NearestTopicSetters(scores, &order);
  thread_local std::vector<std::string_view> slot_votes;
  SlotTopics(delex, &slot_votes);
  auto vote = [&](std::string_view topic) {
    double sum = 0;
    for (std::size_t j = 0; j < k; ++j)
      if (doc_topic_[order[j]] == topic) sum += scores[order[j]] * inv_norm;
    for (std::string_view t : slot_votes)
      if (t == topic) sum += kSlotVote;
    if (sum > best->topic_score) {
      best->topic_score = sum;
      best->topic = topic;
    }
  };
  for (std::size_t i = 0; i < k; ++i) vote(doc_topic_[order[i]]);
  for (std::string_view t : slot_votes) vote(t);
}

std::size_t QuestionMapper::NearestTopicSetters(const std::vector<float>& scores,
                                                std::vector<std::uint32_t>* order) const {
  constexpr std::size_t kTopicVoters = 5;
  order->clear();
  for (std::uint32_t d = 0; d < real_docs_; ++d)
    if (!doc_topic_[d].empty() && scores[d] > 0) order->push_back(d);
  const std::size_t k = std::min(kTopicVoters, order->size());
  std::partial_sort(order->begin(), order->begin() + k, order->end(),
                    [&](std::uint32_t a, std::uint32_t b) { return scores[a] > scores[b]; });
  return k;
}

void QuestionMapper::SlotTopics(const std::string& delex,
                                std::vector<std::string_view>* topics) const {
  topics->clear();
  for (std::size_t p = delex.find('<'); p != std::string::npos; p = delex.find('<', p + 1)) {
    std::size_t e = delex.find('>', p);
    if (e == std::string::npos) break;
    auto it = slot_topic_.find(delex.substr(p, e - p + 1));
    if (it != slot_topic_.end()) topics->push_back(it->second);
  }
}

std::size_t QuestionMapper::FallbackFor(std::string_view topic) const {
  if (!topic.empty())
    if (auto idx = catalogue_->UnspecifiedFor(topic)) return *idx;
  if (auto idx = catalogue_->UnspecifiedFor("general")) return *idx;
  return 0;
}

QuestionMapping QuestionMapper::Resolve(const Nearest& nearest,
                                        std::string_view context_topic) const {
  QuestionMapping m;
  m.nearest = nearest.question;
  m.score = nearest.score;
  if (nearest.score >= options_.threshold) {
    m.question = nearest.question;
    return m;
  }
  m.below_threshold = true;
  std::string_view topic;
  if (nearest.topic_score >= options_.topic_threshold) topic = nearest.topic;
  if (topic.empty()) topic = context_topic;
  m.question = FallbackFor(topic);
  return m;
}

QuestionMapping QuestionMapper::Map(std::string_view utterance,
                                    std::string_view context_topic) const {
  return Resolve(NearestEntry(utterance), context_topic);
}

QuestionMapping QuestionMapper::MapCached(std::string_view utterance,
                                          std::string_view context_topic) {
  if (options_.cache_capacity == 0) return Map(utterance, context_topic);
  std::string key(utterance);
  auto it = cache_.find(key);
  if (it != cache_.end()) return Resolve(it->second, context_topic);
  Nearest n = NearestEntry(utterance);
  // A full cache is cleared rather than evicted piecemeal: simple, bounded,
  // and the working set of an interviewer's phrasings refills it quickly.
  if (cache_.size() >= options_.cache_capacity) cache_.clear();
  cache_.emplace(std::move(key), n);
  return Resolve(n, context_topic);
}

}  // namespace screener
