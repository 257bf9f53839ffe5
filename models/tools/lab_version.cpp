// screener-lab version: the build's version and the bundle format it reads
// and writes (scripts/serve asks for the latter to decide whether the
// default bundle must be retrained).
#include <iostream>

#include "models/runtime/bundle.h"
#include "models/tools/lab_flags.h"

namespace screener {

LabCommand AddVersionCommand(CLI::App* app, const std::string* /*catalogue*/) {
  auto bundle_format = std::make_shared<bool>(false);
  auto* cmd = app->add_subcommand("version", "print the version and the bundle format");
  cmd->add_flag("--bundle-format", *bundle_format,
                "print only the bundle format version this build reads and writes");
  return {cmd, [bundle_format] {
            if (*bundle_format) {
              std::cout << kBundleFormatVersion << "\n";
            } else {
              std::cout << "screener-lab " << SCREENER_VERSION << "\n"
                        << "bundle format " << kBundleFormatVersion << "\n";
            }
            return kExitOk;
          }};
}

}  // namespace screener
