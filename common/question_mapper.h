// Maps an interviewer utterance to the nearest catalogue question.
//
// Steps (docs/formats.md, "Question mapping"):
//  1. Normalise: ASCII lower-case, punctuation to spaces, whitespace collapsed.
//  2. Delexicalise: known slot values (catalogue slot lexicons; longest match
//     first) are replaced by their placeholder, e.g. "gardening" -> <activity>.
//     A value listed under several slot types yields all their placeholders.
//  3. TF-IDF over word unigrams, word bigrams and character 3-5-grams inside
//     words, fitted on the catalogue's canonical texts and paraphrases (each a
//     document). Query terms unseen in the catalogue count in the query norm
//     (so off-catalogue remarks score low). Cosine similarity; an entry's
//     score is the best over its documents.
//  4. Below `threshold`, the utterance becomes the `<unspecified TOPIC
//     comment>` entry of its topic: the topic of the nearest entry when that
//     scores at least `topic_threshold`, else the conversation's current topic
//     (passed by the caller), else "general".
//
// Thread-safety: Map() is const and safe to call concurrently; MapCached()
// is not (it updates the cache); use one mapper per thread for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/catalogue.h"

namespace screener {

struct QuestionMapperOptions {
  // Minimum cosine similarity for a direct mapping. Default tuned on
  // tests/fixtures/mapping/dev.jsonl (never on test.jsonl); see docs/formats.md.
  double threshold = 0.35;
  // Minimum similarity for the nearest entry's category to set the topic of an
  // unspecified comment. Default 0.15.
  double topic_threshold = 0.15;
  // Entries in the exact-text cache of MapCached() (0 disables it). Interviewers
  // repeat their wording, so most utterances of a large import hit the cache.
  std::size_t cache_capacity = 1 << 16;
};

struct QuestionMapping {
  std::size_t question = 0;      // catalogue index of the result
  double score = 0.0;            // similarity of the nearest entry
  std::size_t nearest = 0;       // catalogue index of the nearest entry
  bool below_threshold = false;  // true: `question` is an unspecified fallback
};

class QuestionMapper {
 public:
  // Builds the index. `catalogue` must outlive the mapper.
  explicit QuestionMapper(const QuestionCatalogue& catalogue, QuestionMapperOptions options = {});

  // Normalised, delexicalised form of `utterance` (for reports and tests).
  std::string Delexicalise(std::string_view utterance) const;

  // Maps `utterance`. `context_topic` is the unspecified topic of the
  // conversation so far ("" when none).
  QuestionMapping Map(std::string_view utterance, std::string_view context_topic = {}) const;
  // As Map(), memoised on the exact utterance text (the fallback still depends
  // on context, so only the similarity part is cached).
  QuestionMapping MapCached(std::string_view utterance, std::string_view context_topic = {});

  // Unspecified topic a question of `category` sets for follow-up comments
  // ("occupational" for occupation, ...); "" for categories that set none
  // (greetings, goodbye, confirmation, clarification).
  static std::string_view TopicOf(Category category);
  // The topic `question` sets (its unspecified topic for unspecified entries).
  std::string_view TopicOfQuestion(std::size_t question) const;

  const QuestionMapperOptions& options() const { return options_; }

 private:
  struct Nearest {
    std::size_t question = 0;
    double score = 0.0;
    std::string_view topic;  // topic voted by the nearest documents ("" if none)
    double topic_score = 0.0;
  };
  Nearest NearestEntry(std::string_view utterance) const;
  // Index building, in the order the constructor runs them.
  // Slot lexicon (slot_values_), longest values first for each first token.
  void BuildSlotLexicon();
  // The topic each slot signals (slot_topic_): that of the category whose
  // entries use it most.
  void BuildSlotTopics();
  // Documents: canonical text and paraphrases of every entry (doc_question_,
  // doc_topic_); returns the sorted features of each. The text of an
  // unspecified entry is a tag, not an utterance: only its examples count.
  std::vector<std::vector<std::uint64_t>> BuildDocuments();
  // Document frequencies and vocabulary (vocab_, idf_, unseen_idf_, real_docs_).
  void BuildVocabulary(const std::vector<std::vector<std::uint64_t>>& doc_features);
  // L2-normalised TF-IDF document vectors into CSR postings by column.
  void BuildPostings(const std::vector<std::vector<std::uint64_t>>& doc_features);
  // Lookup stages of NearestEntry().
  // Sets (*scores)[d] to the dot product of the query's TF-IDF vector with
  // document d's (the query not normalised); returns the query's squared norm.
  double ScoreDocuments(const std::vector<std::uint64_t>& features,
                        std::vector<float>* scores) const;
  // Topic vote: the summed similarity of the kTopicVoters nearest documents
  // that set a topic, plus kSlotVote for every slot value of that topic in the
  // utterance ("knitting" -> <hobby>); sets best->topic and topic_score.
  void VoteTopic(const std::string& delex, const std::vector<float>& scores, double inv_norm,
                 Nearest* best) const;
  // The documents that set a topic and score above 0, the best k first in
  // *order; returns k (at most kTopicVoters).
  std::size_t NearestTopicSetters(const std::vector<float>& scores,
                                  std::vector<std::uint32_t>* order) const;
  // The topics the placeholders of `delex` signal, in order.
  void SlotTopics(const std::string& delex, std::vector<std::string_view>* topics) const;
  QuestionMapping Resolve(const Nearest& nearest, std::string_view context_topic) const;
  // Appends hashed features of `raw` given its normalised, delexicalised form.
  void Features(std::string_view raw, std::string_view delexicalised,
                std::vector<std::uint64_t>* out) const;
  std::size_t FallbackFor(std::string_view topic) const;

  const QuestionCatalogue* catalogue_;
  QuestionMapperOptions options_;
  // Slot lexicon: first token of a value -> (value tokens, placeholder tokens).
  struct SlotValue {
    std::vector<std::string> tokens;
    std::string placeholders;  // e.g. "<activity>" or "<activity>|<hobby>"
  };
  std::unordered_map<std::string, std::vector<SlotValue>> slot_values_;
  // Vocabulary: feature hash -> column; CSR postings column -> (doc, weight).
  std::unordered_map<std::uint64_t, std::uint32_t> vocab_;
  std::vector<float> idf_;
  std::vector<std::uint32_t> posting_start_;
  std::vector<std::uint32_t> posting_doc_;
  std::vector<float> posting_weight_;
  float unseen_idf_ = 1.0f;
  std::vector<std::size_t> doc_question_;    // document -> catalogue index
  std::size_t real_docs_ = 0;                // number of documents
  std::vector<std::string_view> doc_topic_;  // document -> topic it sets ("" if none)
  // Placeholder ("<hobby>") -> the topic of the entries that use that slot most.
  std::unordered_map<std::string, std::string_view> slot_topic_;
  std::unordered_map<std::string, Nearest> cache_;
};

}  // namespace screener
