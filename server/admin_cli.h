// screener-server's store administration commands (docs/server.md,
// "Tokens" and "Backup and restore"):
//   screener-server token create --db FILE --role clinician|admin [--label L]
//                                [--expires 90d] [--json]
//   screener-server token list --db FILE [--json]
//   screener-server token revoke --db FILE --id N
//   screener-server backup --db FILE --out BACKUP [--force] [--json]
//   screener-server restore --from BACKUP --db FILE [--force] [--json]
// Each opens the store itself; none needs the bundle. Errors are printed as
// "screener-server: error: ..." and exit 1.
//
// Ownership: AdminCommands keeps pointers to the subcommands it adds to the
// app, which must outlive it. Not thread-safe (a command line).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "common/status.h"
#include "server/store/backup.h"

namespace screener::server {

class AdminCommands {
 public:
  // Adds the subcommands to `app`.
  explicit AdminCommands(CLI::App& app);
  // After parsing: runs the chosen command and returns its exit code;
  // nullopt when none of these was chosen.
  std::optional<int> Run() const;

 private:
  std::optional<int> RunToken() const;
  int CreateToken() const;
  int ListTokens() const;
  int Backup() const;
  int Restore() const;
  // Prints what a backup or restore did (`done`, or JSON of `r` for `file`);
  // exit code 1 with "COMMAND: error" when it failed.
  int Report(const std::string& command, const Result<BackupReport>& r, const std::string& file,
             const std::string& done) const;

  std::string db_, role_, label_, expires_, out_, from_;
  std::int64_t id_ = 0;
  bool json_ = false;
  bool force_ = false;
  CLI::App* token_ = nullptr;
  CLI::App* create_ = nullptr;
  CLI::App* list_ = nullptr;
  CLI::App* revoke_ = nullptr;
  CLI::App* backup_ = nullptr;
  CLI::App* restore_ = nullptr;
};

// Prints "screener-server: error: WHAT" on stderr and returns 1, the exit
// code of a failed command (shared by serving and the admin commands).
int FailWithError(const std::string& what);

}  // namespace screener::server
