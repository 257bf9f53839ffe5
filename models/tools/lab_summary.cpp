#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "models/tools/lab_flags.h"

namespace screener {
namespace {

int RunSummary(const std::string& dir, const std::string& catalogue, bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadCorpus(dir, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  int mci = 0, nl = 0, unlabelled = 0, conversations = 0;
  long long turns = 0, answered = 0, words = 0;
  std::vector<std::size_t> per_conv;
  std::vector<long long> per_category(kCategoryCount, 0);
  for (const auto& p : corpus->participants) {
    if (!p.label)
      ++unlabelled;
    else if (*p.label == Label::kMCI)
      ++mci;
    else
      ++nl;
    for (const auto& c : p.conversations) {
      ++conversations;
      per_conv.push_back(c.turns.size());
      for (const auto& t : c.turns) {
        ++turns;
        ++per_category[static_cast<std::size_t>(cat->question(t.question).category)];
        if (!t.answered) continue;
        ++answered;
        bool in_word = false;
        for (char ch : t.response) {
          bool sp = ch == ' ';
          if (!sp && !in_word) ++words;
          in_word = !sp;
        }
      }
    }
  }
  std::sort(per_conv.begin(), per_conv.end());
  const std::size_t median = per_conv.empty() ? 0 : per_conv[per_conv.size() / 2];
  const int n = static_cast<int>(corpus->participants.size());
  if (json) {
    nlohmann::ordered_json j = {
        {"corpus", dir},
        {"transcripts_sha256", corpus->transcripts_sha256},
        {"participants", n},
        {"mci", mci},
        {"nl", nl},
        {"unlabelled", unlabelled},
        {"conversations", conversations},
        {"turns", turns},
        {"answered_turns", answered},
        {"median_turns_per_conversation", median},
        {"max_turns_per_conversation", per_conv.empty() ? 0 : per_conv.back()},
        {"mean_words_per_answer", answered ? double(words) / answered : 0.0}};
    nlohmann::ordered_json cats;
    for (std::size_t c = 0; c < kCategoryCount; ++c)
      cats[std::string(CategoryName(static_cast<Category>(c)))] = per_category[c];
    j["turns_per_category"] = cats;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("corpus %s (transcripts sha256 %.12s)\n", dir.c_str(),
              corpus->transcripts_sha256.c_str());
  std::printf("  participants %d: MCI %d, NL %d, unlabelled %d\n", n, mci, nl, unlabelled);
  std::printf("  conversations %d (%.2f per participant), turns %lld (answered %lld)\n",
              conversations, n ? double(conversations) / n : 0.0, turns, answered);
  std::printf("  turns per conversation: median %zu, max %zu; words per answer: mean %.1f\n",
              median, per_conv.empty() ? std::size_t{0} : per_conv.back(),
              answered ? double(words) / answered : 0.0);
  std::printf("  turns by category:");
  for (std::size_t c = 0; c < kCategoryCount; ++c)
    if (per_category[c])
      std::printf(" %s %lld", std::string(CategoryName(static_cast<Category>(c))).c_str(),
                  per_category[c]);
  std::printf("\n");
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
