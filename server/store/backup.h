// Online backup and restore of the store's SQLite file (docs/store.md,
// "Backup and restore"), with SQLite's backup API: pages are copied from a
// read transaction, so a backup taken while the server writes is one
// consistent snapshot (every turn committed before it started, none half).
//
// Both write the target under a temporary name next to it, fsync it, check it
// (PRAGMA integrity_check, and a schema this build can read), and only then
// rename it into place and fsync the directory: a crash or an error at any
// point leaves the target as it was (absent, or the old file).
//
// Errors: kInvalidArgument when a path is empty or source and target are the
// same file; kAlreadyExists when the target exists and `overwrite` is false;
// kNotFound when the source does not exist; kCorruption when the source is not
// a database or fails its integrity check; kFailedPrecondition when its schema
// is newer than this build (both versions named) or, for RestoreDatabase, when
// a server holds the target (see ServeLock); kUnavailable / kIOError for I/O.
// Every message names the file.
//
// Thread-safety: each call opens its own connections; callers need no lock.
#pragma once

#include <memory>
#include <string>

#include "common/status.h"

namespace screener {

struct BackupReport {
  int schema_version = 0;  // PRAGMA user_version of the copy
  long long pages = 0;     // database pages copied
  long long bytes = 0;     // size of the copy
};

// Copies the live database at `db_path` (its WAL included) to `out_path`.
// Safe while a server writes to it: writers wait for at most the copy of one
// batch of pages at a time.
Result<BackupReport> BackupDatabase(const std::string& db_path, const std::string& out_path,
                                    bool overwrite);

// Replaces the database at `db_path` by the backup at `backup_path` (its -wal
// and -shm files are removed with it). Refused while a server serves
// `db_path`; with `overwrite` false, refused when `db_path` exists.
Result<BackupReport> RestoreDatabase(const std::string& backup_path, const std::string& db_path,
                                     bool overwrite);

// A shared advisory lock (flock) on "<db_path>.lock", held by a serving
// screener-server for its lifetime so that RestoreDatabase does not replace a
// file under it. Several servers may hold it at once. Released on destruction
// (and by the kernel when the process dies, kill -9 included).
class ServeLock {
 public:
  // kUnavailable when the lock file cannot be created or locked.
  static Result<std::unique_ptr<ServeLock>> Acquire(const std::string& db_path);
  ~ServeLock();
  ServeLock(const ServeLock&) = delete;
  ServeLock& operator=(const ServeLock&) = delete;

 private:
  explicit ServeLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace screener
