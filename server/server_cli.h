// The screener-server command line (docs/server.md):
//   screener-server --bundle DIR --db FILE [--listen HOST:PORT] [--threads N]
//                   [--tls-cert F --tls-key F] [--catalogue F] [limits...]
//   screener-server token create|list|revoke ..., backup ..., restore ...
//                   (store administration: server/admin_cli.h)
// While serving it holds the store's ServeLock (server/store/backup.h), so
// that `restore` refuses to replace the file under it.
// Exit codes: 0 success (and clean shutdown on SIGTERM/SIGINT); 1 failure
// (message on stderr); 2 bad command line.
#pragma once

namespace screener::server {

int RunServerCli(int argc, char** argv);

}  // namespace screener::server
