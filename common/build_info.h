// What this build is: the version, the git commit of the sources and the
// CMake build type, as `--version` of every binary and the
// `screener_build_info` metric report them. The definition is generated at
// build time (cmake/build_info.cmake) into the screener_build_info library.
//
// Thread-safety: immutable after the first call; safe from any thread.
#pragma once

#include <string>

namespace screener {

struct BuildInfo {
  std::string version;     // the project version, e.g. "0.1.0"
  std::string commit;      // 12 hex digits, "-dirty" appended; "unknown" outside git
  std::string build_type;  // CMAKE_BUILD_TYPE, e.g. "Release"
};

const BuildInfo& GetBuildInfo();

// "<binary> <version> (commit <commit>, <build type> build)", one line.
// "version commit build_type": what the libtorch plugin and the programs
// compare (common/torch_plugin.h).
inline std::string BuildId() {
  const BuildInfo& b = GetBuildInfo();
  return b.version + " " + b.commit + " " + b.build_type;
}

inline std::string VersionLine(const std::string& binary) {
  const BuildInfo& b = GetBuildInfo();
  return binary + " " + b.version + " (commit " + b.commit + ", " + b.build_type + " build)";
}

}  // namespace screener
