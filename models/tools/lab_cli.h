// screener-lab: the offline tool (import, synth, summary, mapping-eval).
//
// Exit codes (docs/cli.md): 0 success; 1 bad input or a failed operation (the
// message names file:line where there is one); 2 bad command line.
#pragma once

namespace screener {

// Parses `argv` and runs one screener-lab command. Writes results to stdout
// and errors to stderr.
int RunLab(int argc, char** argv);

}  // namespace screener
