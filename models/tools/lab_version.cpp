// screener-lab version: the build's version and the bundle format it reads
// and writes (scripts/serve asks for the latter to decide whether the
// default bundle must be retrained).
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/build_info.h"
#include "models/runtime/bundle.h"
#include "models/tools/lab_flags.h"

namespace screener {

LabCommand AddVersionCommand(CLI::App* app, const std::string* /*catalogue*/) {
  struct Flags {
    bool bundle_format = false, json = false;
  };
  auto f = std::make_shared<Flags>();
  auto* cmd = app->add_subcommand("version", "print the version and the bundle format");
  cmd->add_flag("--bundle-format", f->bundle_format,
                "print only the bundle format version this build reads and writes");
  cmd->add_flag("--json", f->json, "print {version, commit, build_type, bundle_format}");
  return {cmd, [f] {
            const BuildInfo& b = GetBuildInfo();
            if (f->json) {
              const nlohmann::ordered_json j = {{"version", b.version},
                                                {"commit", b.commit},
                                                {"build_type", b.build_type},
                                                {"bundle_format", kBundleFormatVersion}};
              std::cout << j.dump(2) << "\n";
            } else if (f->bundle_format) {
              std::cout << kBundleFormatVersion << "\n";
            } else {
              std::cout << VersionLine("screener-lab") << "\n"
                        << "bundle format " << kBundleFormatVersion << "\n";
            }
            return kExitOk;
          }};
}

}  // namespace screener
