// Moves the store's WAL checkpoints off the commit path (docs/store.md,
// "Checkpoints"). SQLite's automatic checkpoint runs inside the commit that
// takes the WAL past 1,000 pages, so one write in about every 500 waited
// for pages to be copied into the database file and that file's fsync (the
// p99 of paced durable turns went from 5 ms to 12 ms with it). Instead the
// writer connection's WAL hook (InstallWalHook) asks this thread for a
// PASSIVE checkpoint, which it runs on a connection of its own while writes
// go on; the next write after a complete checkpoint restarts the WAL from
// its beginning. When the WAL still grows past `force_pages` (a checkpoint
// that cannot keep up, or keeps failing), the commit that finds it so runs
// the checkpoint itself, as SQLite would have: the WAL stays bounded.
//
// Errors: a failed checkpoint (disk full, I/O error, a busy checkpoint lock)
// changes nothing that was committed; it is counted (failures()) and retried
// at the next request. The database stays correct either way; a checkpoint
// only decides when WAL pages are copied.
//
// Ownership: the checkpointer owns its thread and its connection (opened on
// the first request, closed by the destructor after the thread has joined).
// Threading: Request() and the WAL hook may be called from any thread and do
// not block on I/O (the hook's forced checkpoint excepted); the destructor
// waits for a checkpoint in progress.
#pragma once

#include <sqlite3.h>

#include <atomic>
#include <string>
#include <thread>

#include "common/mutex.h"

namespace screener {

class WalCheckpointer {
 public:
  // `request_pages`: a commit that leaves this many pages in the WAL asks
  // for a checkpoint (SQLite's own default is 1,000). `force_pages`: one
  // that leaves this many runs it on the committing thread.
  WalCheckpointer(std::string path, int request_pages, int force_pages);
  ~WalCheckpointer();
  WalCheckpointer(const WalCheckpointer&) = delete;
  WalCheckpointer& operator=(const WalCheckpointer&) = delete;

  // Replaces `db`'s automatic checkpoint with this checkpointer (a WAL hook;
  // call once per writer connection; the checkpointer must outlive `db`).
  void InstallWalHook(sqlite3* db);
  // Asks for a checkpoint; returns at once.
  void Request();

  long checkpoints() const { return checkpoints_.load(); }  // completed, by this thread
  long forced() const { return forced_.load(); }            // run by a committing thread
  long failures() const { return failures_.load(); }

 private:
  static int OnCommit(void* self, sqlite3* db, const char* schema, int wal_pages);
  void Loop();
  void CheckpointOnce();

  const std::string path_;
  const int request_pages_, force_pages_;
  Mutex mu_;
  CondVar cv_;
  bool requested_ GUARDED_BY(mu_) = false;
  bool stopping_ GUARDED_BY(mu_) = false;
  std::thread thread_ GUARDED_BY(mu_);
  sqlite3* db_ = nullptr;  // the thread's own connection; used by it alone
  std::atomic<long> checkpoints_{0}, forced_{0}, failures_{0};
};

}  // namespace screener
