#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/question_mapper.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

// A labelled utterance: its text and the catalogue index of its question.
using LabelledItem = std::pair<std::string, std::size_t>;

// Reads the JSONL of {"text", "question_id"} at `labelled`; errors name
// `path:line`.
Result<std::vector<LabelledItem>> ReadLabelledItems(const std::string& labelled,
                                                    const QuestionCatalogue& cat) {
  SCREENER_ASSIGN_OR_RETURN(const std::string text, ReadFile(labelled));
  std::vector<LabelledItem> items;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = labelled + ":" + std::to_string(line_no) + ": ";
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("text") || !j.contains("question_id") ||
        !j["text"].is_string() || !j["question_id"].is_string())
      return Status::InvalidArgument(where + "expected {\"text\": ..., \"question_id\": ...}");
    auto q = cat.IndexOf(j["question_id"].get<std::string>());
    if (!q) return Status::InvalidArgument(where + "unknown question_id");
    items.emplace_back(j["text"].get<std::string>(), *q);
  }
  if (items.empty()) return Status::InvalidArgument(labelled + ": no items");
  return items;
}

// Top-1 accuracy of the mapper at one threshold, overall and on the
// unspecified entries.
struct MappingScore {
  int correct = 0;
  int unspecified = 0;
  int unspecified_correct = 0;
};

MappingScore ScoreMapping(const QuestionCatalogue& cat, const std::vector<LabelledItem>& items,
                          double threshold) {
  QuestionMapperOptions mo;
  mo.threshold = threshold;
  QuestionMapper mapper(cat, mo);
  MappingScore score;
  for (const auto& [t, q] : items) {
    bool unspec = cat.question(q).category == Category::kUnspecified;
    bool ok = mapper.Map(t).question == q;
    score.correct += ok;
    score.unspecified += unspec;
    score.unspecified_correct += ok && unspec;
  }
  return score;
}

int RunMappingEval(const std::string& labelled, const std::string& catalogue, double threshold,
                   bool sweep, bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto items = ReadLabelledItems(labelled, *cat);
  if (!items.ok()) return Fail(items.status());
  std::vector<double> thresholds = {threshold};
  if (sweep) {
    thresholds.clear();
    for (int t = 5; t <= 60; t += 5) thresholds.push_back(t / 100.0);
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (double th : thresholds) {
    const MappingScore score = ScoreMapping(*cat, *items, th);
    const double acc = double(score.correct) / items->size();
    rows.push_back({{"threshold", th},
                    {"items", items->size()},
                    {"top1_accuracy", acc},
                    {"unspecified_items", score.unspecified},
                    {"unspecified_correct", score.unspecified_correct}});
    if (!json)
      std::printf("threshold %.2f: top-1 accuracy %.4f (%d/%zu); unspecified %d/%d\n", th, acc,
                  score.correct, items->size(), score.unspecified_correct, score.unspecified);
  }
  if (json) std::cout << rows.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

LabCommand AddMappingEvalCommand(CLI::App* app, const std::string* catalogue) {
  struct Args {
    std::string labelled;
    double threshold = QuestionMapperOptions{}.threshold;
    bool sweep = false, json = false;
  };
  auto a = std::make_shared<Args>();
  auto* me = app->add_subcommand("mapping-eval",
                                 "top-1 accuracy of question mapping on a labelled JSONL set");
  me->add_option("--labelled", a->labelled, "JSONL of {\"text\", \"question_id\"}")->required();
  me->add_option("--threshold", a->threshold, "similarity threshold")->check(CLI::Range(0.0, 1.0));
  me->add_flag("--sweep", a->sweep, "evaluate thresholds 0.05..0.60");
  me->add_flag("--json", a->json, "print JSON");
  return {me, [a, catalogue] {
            return RunMappingEval(a->labelled, *catalogue, a->threshold, a->sweep, a->json);
          }};
}

}  // namespace screener
