#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "models/tools/lab_flags.h"

namespace screener {
namespace {

// What `summary` reports about a corpus.
struct CorpusCounts {
  int participants = 0, mci = 0, nl = 0, unlabelled = 0, conversations = 0;
  long long turns = 0, answered = 0, words = 0;
  std::vector<std::size_t> per_conversation;  // turns, sorted
  std::vector<long long> per_category = std::vector<long long>(kCategoryCount, 0);

  std::size_t median() const {
    return per_conversation.empty() ? 0 : per_conversation[per_conversation.size() / 2];
  }
  std::size_t max() const { return per_conversation.empty() ? 0 : per_conversation.back(); }
  double words_per_answer() const { return answered ? double(words) / answered : 0.0; }
};

// Words of a response: runs of characters other than ' '.
long long CountWords(const std::string& response) {
  long long words = 0;
  bool in_word = false;
  for (char ch : response) {
    const bool sp = ch == ' ';
    if (!sp && !in_word) ++words;
    in_word = !sp;
  }
  return words;
}

void CountConversation(const CorpusConversation& c, const QuestionCatalogue& cat, CorpusCounts* n) {
  ++n->conversations;
  n->per_conversation.push_back(c.turns.size());
  for (const auto& t : c.turns) {
    ++n->turns;
    ++n->per_category[static_cast<std::size_t>(cat.question(t.question).category)];
    if (!t.answered) continue;
    ++n->answered;
    n->words += CountWords(t.response);
  }
}

CorpusCounts Count(const Corpus& corpus, const QuestionCatalogue& cat) {
  CorpusCounts n;
  n.participants = static_cast<int>(corpus.participants.size());
  for (const auto& p : corpus.participants) {
    if (!p.label)
      ++n.unlabelled;
    else if (*p.label == Label::kMCI)
      ++n.mci;
    else
      ++n.nl;
    for (const auto& c : p.conversations) CountConversation(c, cat, &n);
  }
  std::sort(n.per_conversation.begin(), n.per_conversation.end());
  return n;
}

void PrintJson(const std::string& dir, const Corpus& corpus, const CorpusCounts& n) {
  nlohmann::ordered_json j = {{"corpus", dir},
                              {"transcripts_sha256", corpus.transcripts_sha256},
                              {"participants", n.participants},
                              {"mci", n.mci},
                              {"nl", n.nl},
                              {"unlabelled", n.unlabelled},
                              {"conversations", n.conversations},
                              {"turns", n.turns},
                              {"answered_turns", n.answered},
                              {"median_turns_per_conversation", n.median()},
                              {"max_turns_per_conversation", n.max()},
                              {"mean_words_per_answer", n.words_per_answer()}};
  nlohmann::ordered_json cats;
  for (std::size_t c = 0; c < kCategoryCount; ++c)
    cats[std::string(CategoryName(static_cast<Category>(c)))] = n.per_category[c];
  j["turns_per_category"] = cats;
  std::cout << j.dump(2) << "\n";
}

void PrintText(const std::string& dir, const Corpus& corpus, const CorpusCounts& n) {
  std::printf("corpus %s (transcripts sha256 %.12s)\n", dir.c_str(),
              corpus.transcripts_sha256.c_str());
  std::printf("  participants %d: MCI %d, NL %d, unlabelled %d\n", n.participants, n.mci, n.nl,
              n.unlabelled);
  std::printf("  conversations %d (%.2f per participant), turns %lld (answered %lld)\n",
              n.conversations, n.participants ? double(n.conversations) / n.participants : 0.0,
              n.turns, n.answered);
  std::printf("  turns per conversation: median %zu, max %zu; words per answer: mean %.1f\n",
              n.median(), n.max(), n.words_per_answer());
  std::printf("  turns by category:");
  for (std::size_t c = 0; c < kCategoryCount; ++c)
    if (n.per_category[c])
      std::printf(" %s %lld", std::string(CategoryName(static_cast<Category>(c))).c_str(),
                  n.per_category[c]);
  std::printf("\n");
}

int RunSummary(const std::string& dir, const std::string& catalogue, bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadCorpus(dir, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  const CorpusCounts n = Count(*corpus, *cat);
  if (json)
    PrintJson(dir, *corpus, n);
  else
    PrintText(dir, *corpus, n);
  return kExitOk;
}

}  // namespace

LabCommand AddSummaryCommand(CLI::App* app, const std::string* catalogue) {
  struct Args {
    std::string corpus_dir;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* sum = app->add_subcommand("summary", "summarise an imported corpus directory");
  sum->add_option("--corpus", a->corpus_dir, "corpus directory")->required();
  sum->add_flag("--json", a->json, "print JSON");
  return {sum, [a, catalogue] { return RunSummary(a->corpus_dir, *catalogue, a->json); }};
}

}  // namespace screener
