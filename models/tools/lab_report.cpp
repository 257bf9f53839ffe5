#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "models/eval/report.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

int RunReport(const std::string& results, const std::string& out, const std::string& markdown,
              bool json) {
  auto text = ReadFile(results);
  if (!text.ok()) return Fail(text.status());
  // An evaluation document (screener-lab evaluate) or a baselines result.
  auto report = RenderResultsText(*text);
  if (!report.ok()) return Fail(report.status().WithContext(results));
  Status st = WriteFileAtomically(out, report->html);
  if (!st.ok()) return Fail(st);
  if (!markdown.empty()) {
    st = WriteFileAtomically(markdown, report->markdown);
    if (!st.ok()) return Fail(st);
  }
  if (json) {
    const nlohmann::ordered_json j = {
        {"html", out},
        {"markdown",
         markdown.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(markdown)}};
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("wrote %s\n", out.c_str());
  if (!markdown.empty()) std::printf("wrote %s\n", markdown.c_str());
  return kExitOk;
}

}  // namespace

LabCommand AddReportCommand(CLI::App* app, const std::string* /*catalogue*/) {
  struct Args {
    std::string results, out, markdown;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* rep = app->add_subcommand("report", "render results as a self-contained HTML page");
  rep->add_option("--results", a->results, "results JSON (from baselines or evaluate)")->required();
  rep->add_option("--out", a->out, "HTML file to write")->required();
  rep->add_option("--markdown", a->markdown, "also write Markdown");
  rep->add_flag("--json", a->json, "print {html, markdown}: the files written");
  return {rep, [a] { return RunReport(a->results, a->out, a->markdown, a->json); }};
}

}  // namespace screener
