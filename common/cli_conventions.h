// The command-line conventions every Screener binary follows (docs/cli.md,
// "Conventions"), in one place so that screener, screener-lab and
// screener-server cannot drift apart:
//   - `--version` prints the version line (common/build_info.h's
//     VersionLine: version, git commit, build type) and exits 0;
//   - `help [COMMAND...]` prints the help of that (sub)command, like
//     `COMMAND... --help`;
//   - `completion bash` prints a bash completion script generated from the
//     app's own definition (every command's subcommands and flags), to be
//     sourced or installed in bash-completion's directory;
//   - a bad command line prints "<binary>: error: <what>" and a hint to
//     stderr and exits 2; an unknown command or flag is named before any
//     other complaint (a missing required flag, a missing subcommand).
//
// Thread-safety: call from the main thread before any other work.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace screener {

inline constexpr int kCliExitUsage = 2;

// Adds --version (printing `version_line`) and the `help` subcommand to
// `app`, the top-level app, before ParseCommandLine. (The caller passes
// VersionLine(binary): only the binaries' libraries link the generated build
// information, which changes with every commit.)
void AddCliConventions(CLI::App* app, const std::string& version_line);

// The bash completion script of `app` for the command `binary` (what
// `completion bash` prints).
std::string BashCompletion(const CLI::App& app, const std::string& binary);

// Parses argv into `app`. nullopt: a command was chosen, go on with it.
// Otherwise the exit code to return at once: 0 after printing help or the
// version (stdout), 2 after printing a usage error (stderr).
std::optional<int> ParseCommandLine(CLI::App* app, const std::string& binary, int argc,
                                    char** argv);

}  // namespace screener
