// screener: the command-line client of the screening service (docs/client.md).
//
//   screener simulate  --server URL --token T (--participant ID... | --all) [--turns K]
//   screener interview --server URL --token T [--participant-ref REF] [--turns K]
//   screener sessions list|show ID|export (ID... | --all) --out F  --server URL --token T
//   screener replay    --db FILE --bundle DIR [--catalogue F] (--session ID | --all)
// Every command takes --json for machine output; the server commands take
// --cacert F | --insecure (https) and --timeout-ms N; the token may come from
// $SCREENER_TOKEN instead of --token.
//
// Exit codes: 0 success; 1 failure (the server refused or failed, the token
// was refused, bad input found at run time, I/O); 2 bad command line
// (unknown flag, missing or malformed value, e.g. a --server that is not
// http(s)://HOST:PORT); 3 the server could not be reached. Errors go to
// stderr as "screener: error: <message>".
#pragma once

#include "common/status.h"

namespace screener::client {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitUnreachable = 3;
inline constexpr int kExitInterrupted = 130;  // Ctrl-C (128 + SIGINT), work ended cleanly

// The exit code for the outcome of a command: 0 for OK, 3 for kUnavailable
// (the server could not be reached, see http_client.h), 130 for kCancelled
// (Ctrl-C in interview, after ending the session), 1 otherwise.
int ExitCodeFor(const Status& status);

// Parses `argv` and runs one command; results on stdout, errors on stderr.
int RunClient(int argc, char** argv);

}  // namespace screener::client
