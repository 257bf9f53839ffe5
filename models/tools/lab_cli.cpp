#include "models/tools/lab_cli.h"

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/build_info.h"
#include "common/cli_conventions.h"
#include "common/torch_plugin.h"
#include "models/tools/lab_flags.h"

namespace screener {

int RunLab(int argc, char** argv) {
  ExpectTorchPluginBuild(BuildId());
  CLI::App app{"screener-lab: offline tool of the Screener MCI screening service"};
  app.require_subcommand(1);
  AddCliConventions(&app, VersionLine("screener-lab"));
  std::string catalogue;
  app.add_option("--catalogue", catalogue, "question catalogue (default: schema/questions.json)");
  // In --help order.
  const std::vector<LabCommand> commands = {
      AddImportCommand(&app, &catalogue),    AddSynthCommand(&app, &catalogue),
      AddSummaryCommand(&app, &catalogue),   AddMappingEvalCommand(&app, &catalogue),
      AddBaselinesCommand(&app, &catalogue), AddFeaturesCommand(&app, &catalogue),
      AddReportCommand(&app, &catalogue),    AddEmbedCommand(&app, &catalogue),
      AddEvaluateCommand(&app, &catalogue),  AddTrainCommand(&app, &catalogue),
      AddVersionCommand(&app, &catalogue)};
  if (std::optional<int> rc = ParseCommandLine(&app, "screener-lab", argc, argv)) return *rc;
  for (const LabCommand& c : commands)
    if (*c.cmd) return c.run();
  return kExitUsage;
}

}  // namespace screener
