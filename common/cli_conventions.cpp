#include "common/cli_conventions.h"

#include <iostream>
#include <vector>

namespace screener {
namespace {

constexpr const char* kHelpCommand = "help";
constexpr const char* kCompletionCommand = "completion";

// The words of the (sub)command path of `cmd`, "" for the top-level app.
std::string CommandPath(const CLI::App* cmd) {
  std::string path;
  for (const CLI::App* c = cmd; c != nullptr && c->get_parent() != nullptr; c = c->get_parent())
    path = c->get_name() + (path.empty() ? "" : " " + path);
  return path;
}

int UsageError(const std::string& binary, const CLI::App* where, const std::string& what) {
  const std::string path = CommandPath(where);
  std::cerr << binary << ": error: " << (path.empty() ? "" : path + ": ") << what << "\nRun '"
            << binary << (path.empty() ? "" : " " + path) << " --help' for more information.\n";
  return kCliExitUsage;
}

// The app and the subcommands chosen on the command line, outermost first.
std::vector<const CLI::App*> ParsedChain(const CLI::App* app) {
  std::vector<const CLI::App*> chain{app};
  while (true) {
    const auto parsed = chain.back()->get_subcommands();
    if (parsed.empty()) break;
    chain.push_back(parsed.front());
  }
  return chain;
}

// The first argument that no command of the parsed chain matched, with the
// command it was given to; nullopt when every argument matched.
std::optional<std::pair<const CLI::App*, std::string>> FirstUnknown(const CLI::App* app) {
  for (const CLI::App* c : ParsedChain(app)) {
    const std::vector<std::string> left = c->remaining(false);
    if (!left.empty()) return std::make_pair(c, left.front());
  }
  return std::nullopt;
}

// The usage error of `arg`, which `cmd` did not expect.
int UnknownArgument(const std::string& binary, const CLI::App* cmd, const std::string& arg) {
  if (!arg.empty() && arg[0] == '-') return UsageError(binary, cmd, "unknown flag '" + arg + "'");
  if (!cmd->get_subcommands({}).empty())
    return UsageError(binary, cmd, "unknown command '" + arg + "'");
  return UsageError(binary, cmd, "unexpected argument '" + arg + "'");
}

// `help WORD...`: the help of that command, or a usage error naming the
// first word that is not a command.
int PrintHelpOf(const std::string& binary, CLI::App* app, const std::vector<std::string>& words) {
  CLI::App* target = app;
  for (const std::string& w : words) {
    CLI::App* next = nullptr;
    for (CLI::App* sub : target->get_subcommands({}))
      if (sub->check_name(w) && sub->get_name() != kHelpCommand) next = sub;
    if (next == nullptr) return UsageError(binary, target, "unknown command '" + w + "'");
    target = next;
  }
  // The formatter itself: App::help() would describe the parsed `help`
  // subcommand. The usage line names the whole command
  // ("screener sessions export").
  const std::string path = CommandPath(target);
  std::cout << target->get_formatter()->make_help(target, binary + (path.empty() ? "" : " " + path),
                                                  CLI::AppFormatMode::Normal);
  return 0;
}

// The words that may follow command `cmd`: its subcommands, then its flags.
std::string WordsOf(const CLI::App* cmd) {
  std::string words;
  const auto add = [&](const std::string& w) { words += (words.empty() ? "" : " ") + w; };
  for (const CLI::App* sub : cmd->get_subcommands({})) add(sub->get_name());
  for (const CLI::Option* o : cmd->get_options()) {
    for (const std::string& n : o->get_lnames()) add("--" + n);
    for (const std::string& n : o->get_snames()) add("-" + n);
  }
  return words;
}

// One case arm per command path: `"PATH") echo "WORDS" ;;`, depth first.
void CaseArms(const CLI::App* cmd, std::string* out) {
  *out += "    \"" + CommandPath(cmd) + "\") echo \"" + WordsOf(cmd) + "\" ;;\n";
  for (const CLI::App* sub : cmd->get_subcommands({})) CaseArms(sub, out);
}

// A shell function name for `binary` (screener-lab -> _screener_lab).
std::string FunctionName(const std::string& binary) {
  std::string f = "_" + binary;
  for (char& c : f)
    if (c == '-') c = '_';
  return f;
}

}  // namespace

std::string BashCompletion(const CLI::App& app, const std::string& binary) {
  const std::string f = FunctionName(binary);
  std::string s = "# bash completion for " + binary + ", generated from its command line (" +
                  binary + " completion bash)\n";
  s += f + "_words() {\n  case \"$1\" in\n";
  CaseArms(&app, &s);
  s += "  esac\n}\n";
  s += f + "() {\n  local cur=${COMP_WORDS[COMP_CWORD]} path=\"\" w i\n";
  s += "  for ((i = 1; i < COMP_CWORD; i++)); do\n    w=${COMP_WORDS[i]}\n";
  s += "    [[ $w == -* ]] && continue\n";
  s +=
      "    case \" $(" + f + "_words \"$path\") \" in *\" $w \"*) path=${path:+$path }$w ;; esac\n";
  s += "  done\n";
  s += "  mapfile -t COMPREPLY < <(compgen -W \"$(" + f + "_words \"$path\")\" -- \"$cur\")\n";
  s += "  [[ ${#COMPREPLY[@]} -eq 0 ]] && mapfile -t COMPREPLY < <(compgen -f -- \"$cur\")\n";
  s += "  return 0\n}\ncomplete -F " + f + " " + binary + "\n";
  return s;
}

void AddCliConventions(CLI::App* app, const std::string& version_line) {
  app->set_version_flag("--version", version_line, "print the version and exit");
  CLI::App* help = app->add_subcommand(kHelpCommand, "show the help of a command: help COMMAND...");
  help->add_option("command", "the command (and subcommand)")
      ->expected(0, CLI::detail::expected_max_vector_size);
  CLI::App* completion = app->add_subcommand(
      kCompletionCommand, "print a bash completion script: completion bash (docs/cli.md)");
  completion->add_option("shell", "the shell (bash)")->check(CLI::IsMember({"bash"}))->required();
}

std::optional<int> ParseCommandLine(CLI::App* app, const std::string& binary, int argc,
                                    char** argv) {
  // `help WORD...` before parsing: CLI11 would take a WORD that names a
  // command as that command, not as the help's argument.
  if (argc >= 2 && std::string(argv[1]) == kHelpCommand)
    return PrintHelpOf(binary, app, std::vector<std::string>(argv + 2, argv + argc));
  try {
    app->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app->exit(e);  // --help, --version
    if (auto unknown = FirstUnknown(app))
      return UnknownArgument(binary, unknown->first, unknown->second);
    return UsageError(binary, ParsedChain(app).back(), e.what());
  }
  if (auto unknown = FirstUnknown(app))
    return UnknownArgument(binary, unknown->first, unknown->second);
  CLI::App* completion = app->get_subcommand(kCompletionCommand);
  if (completion->parsed()) {
    std::cout << BashCompletion(*app, binary);
    return 0;
  }
  CLI::App* help = app->get_subcommand(kHelpCommand);
  if (help->parsed()) {
    std::vector<std::string> words;
    if (help->count("command") > 0)
      words = help->get_option("command")->as<std::vector<std::string>>();
    return PrintHelpOf(binary, app, words);
  }
  return std::nullopt;
}

}  // namespace screener
