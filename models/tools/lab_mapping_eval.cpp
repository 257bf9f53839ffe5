#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/question_mapper.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

int RunMappingEval(const std::string& labelled, const std::string& catalogue, double threshold,
                   bool sweep, bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto text = ReadFile(labelled);
  if (!text.ok()) return Fail(text.status());
  std::vector<std::pair<std::string, std::size_t>> items;
  std::size_t pos = 0, line_no = 0;
  while (pos < text->size()) {
    std::size_t end = text->find('\n', pos);
    if (end == std::string::npos) end = text->size();
    std::string line = text->substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = labelled + ":" + std::to_string(line_no) + ": ";
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("text") || !j.contains("question_id") ||
        !j["text"].is_string() || !j["question_id"].is_string())
      return Fail(
          Status::InvalidArgument(where + "expected {\"text\": ..., \"question_id\": ...}"));
    auto q = cat->IndexOf(j["question_id"].get<std::string>());
    if (!q) return Fail(Status::InvalidArgument(where + "unknown question_id"));
    items.emplace_back(j["text"].get<std::string>(), *q);
  }
  if (items.empty()) return Fail(Status::InvalidArgument(labelled + ": no items"));
  std::vector<double> thresholds = {threshold};
  if (sweep) {
    thresholds.clear();
    for (int t = 5; t <= 60; t += 5) thresholds.push_back(t / 100.0);
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (double th : thresholds) {
    QuestionMapperOptions mo;
    mo.threshold = th;
    QuestionMapper mapper(*cat, mo);
    int correct = 0, correct_unspec = 0, n_unspec = 0;
    for (const auto& [t, q] : items) {
      bool unspec = cat->question(q).category == Category::kUnspecified;
      bool ok = mapper.Map(t).question == q;
      correct += ok;
      n_unspec += unspec;
      correct_unspec += ok && unspec;
    }
    const double acc = double(correct) / items.size();
    rows.push_back({{"threshold", th},
                    {"items", items.size()},
                    {"top1_accuracy", acc},
                    {"unspecified_items", n_unspec},
                    {"unspecified_correct", correct_unspec}});
    if (!json)
      std::printf("threshold %.2f: top-1 accuracy %.4f (%d/%zu); unspecified %d/%d\n", th, acc,
                  correct, items.size(), correct_unspec, n_unspec);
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
