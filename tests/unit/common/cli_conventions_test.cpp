#include "common/cli_conventions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <vector>

namespace screener {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A two-level tool like screener's: `run --server S [--json]` and
// `things list`.
struct Tool {
  CLI::App app{"tool"};
  std::string server;
  bool json = false;
  CLI::App* run = nullptr;
  CLI::App* list = nullptr;

  Tool() {
    app.require_subcommand(1);
    AddCliConventions(&app, "tool 1.2.3 (commit abc, Test build)");
    run = app.add_subcommand("run", "run it");
    run->add_option("--server", server, "where")->required();
    run->add_flag("--json", json, "JSON");
    auto* things = app.add_subcommand("things", "things");
    things->require_subcommand(1);
    list = things->add_subcommand("list", "list them");
  }
};

struct Outcome {
  std::optional<int> rc;
  std::string out, err;
};

Outcome Parse(std::vector<std::string> args) {
  Tool t;
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  argv.reserve(args.size());
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  Outcome o;
  o.rc = ParseCommandLine(&t.app, "tool", static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  o.out = out.str();
  o.err = err.str();
  return o;
}

TEST(CliConventionsTest, AChosenCommandGoesOn) {
  const Outcome o = Parse({"run", "--server", "s", "--json"});
  EXPECT_FALSE(o.rc.has_value());
  EXPECT_EQ(o.err, "");
}

TEST(CliConventionsTest, UnknownCommandsAndFlagsAreNamedBeforeAnythingElse) {
  EXPECT_EQ(Parse({"nosuch"}).err,
            "tool: error: unknown command 'nosuch'\nRun 'tool --help' for more information.\n");
  EXPECT_THAT(Parse({"--bogus"}).err, HasSubstr("tool: error: unknown flag '--bogus'"));
  // --server is missing too, but the unknown flag is what the user got wrong.
  const Outcome o = Parse({"run", "--bogus"});
  EXPECT_EQ(o.rc, kCliExitUsage);
  EXPECT_THAT(o.err, HasSubstr("tool: error: run: unknown flag '--bogus'"));
  EXPECT_THAT(o.err, HasSubstr("Run 'tool run --help'"));
  EXPECT_THAT(o.err, Not(HasSubstr("--server is required")));
  EXPECT_THAT(Parse({"things", "nope"}).err,
              HasSubstr("tool: error: things: unknown command 'nope'"));
  EXPECT_THAT(Parse({"run", "--server", "s", "extra"}).err,
              HasSubstr("tool: error: run: unexpected argument 'extra'"));
}

TEST(CliConventionsTest, OtherErrorsHaveThePrefixAndTheCommand) {
  const Outcome o = Parse({"run"});
  EXPECT_EQ(o.rc, kCliExitUsage);
  EXPECT_THAT(o.err, HasSubstr("tool: error: run: --server is required"));
}

TEST(CliConventionsTest, VersionAndHelpExitZero) {
  const Outcome v = Parse({"--version"});
  EXPECT_EQ(v.rc, 0);
  EXPECT_EQ(v.out, "tool 1.2.3 (commit abc, Test build)\n");
  const Outcome h = Parse({"help", "things", "list"});
  EXPECT_EQ(h.rc, 0);
  EXPECT_THAT(h.out, HasSubstr("Usage: tool things list"));
  const Outcome top = Parse({"help"});
  EXPECT_EQ(top.rc, 0);
  EXPECT_THAT(top.out, HasSubstr("run it"));
  const Outcome bad = Parse({"help", "run", "nope"});
  EXPECT_EQ(bad.rc, kCliExitUsage);
  EXPECT_THAT(bad.err, HasSubstr("tool: error: run: unknown command 'nope'"));
}

TEST(CliConventionsTest, TheBashCompletionListsEveryCommandsWords) {
  Tool t;
  const std::string script = BashCompletion(t.app, "my-tool");
  EXPECT_THAT(script,
              HasSubstr("    \"\") echo \"help completion run things --help -h --version\" ;;"));
  EXPECT_THAT(script, HasSubstr("    \"run\") echo \"--help -h --server --json\" ;;"));
  EXPECT_THAT(script, HasSubstr("    \"things\") echo \"list --help -h\" ;;"));
  EXPECT_THAT(script, HasSubstr("    \"things list\") echo \"--help -h\" ;;"));
  EXPECT_THAT(script, HasSubstr("complete -F _my_tool my-tool\n"));
  // `completion bash` prints it; another shell is a usage error.
  const Outcome bash = Parse({"completion", "bash"});
  EXPECT_EQ(bash.rc, 0);
  EXPECT_EQ(bash.out, BashCompletion(Tool().app, "tool"));
  EXPECT_EQ(Parse({"completion", "zsh"}).rc, 2);
}

}  // namespace
}  // namespace screener
