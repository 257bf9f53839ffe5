#include "server/store/checkpointer.h"

#include <utility>

namespace screener {

WalCheckpointer::WalCheckpointer(std::string path, int request_pages, int force_pages)
    : path_(std::move(path)), request_pages_(request_pages), force_pages_(force_pages) {}

WalCheckpointer::~WalCheckpointer() {
  std::thread thread;
  {
    MutexLock lock(&mu_);
    stopping_ = true;
    cv_.Signal();
    thread.swap(thread_);
  }
  if (thread.joinable()) thread.join();
  if (db_ != nullptr) sqlite3_close(db_);
}

void WalCheckpointer::InstallWalHook(sqlite3* db) { sqlite3_wal_hook(db, &OnCommit, this); }

// SQLite's WAL hook: runs on the committing thread after each commit, with
// the WAL's size in pages.
int WalCheckpointer::OnCommit(void* self, sqlite3* db, const char* schema, int wal_pages) {
  auto* c = static_cast<WalCheckpointer*>(self);
  if (wal_pages >= c->force_pages_) {
    const int rc =
        sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    ++(rc == SQLITE_OK ? c->forced_ : c->failures_);
  } else if (wal_pages >= c->request_pages_) {
    c->Request();
  }
  return SQLITE_OK;  // the commit itself succeeded whatever happened here
}

void WalCheckpointer::Request() {
  MutexLock lock(&mu_);
  if (stopping_) return;
  requested_ = true;
  if (!thread_.joinable()) thread_ = std::thread([this] { Loop(); });
  cv_.Signal();
}

void WalCheckpointer::Loop() {
  for (;;) {
    {
      MutexLock lock(&mu_);
      while (!requested_ && !stopping_) cv_.Wait(&mu_);
      if (stopping_) return;
      requested_ = false;
    }
    CheckpointOnce();
  }
}

// One PASSIVE checkpoint on the thread's connection (opened the first time):
// copies what it can without waiting for the writer or the readers.
void WalCheckpointer::CheckpointOnce() {
  if (db_ == nullptr) {
    const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
    if (sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
      ++failures_;
      return;
    }
    // Reads the header, so that the connection knows the file is in WAL mode.
    (void)sqlite3_exec(db_, "PRAGMA schema_version", nullptr, nullptr, nullptr);
  }
  const int rc =
      sqlite3_wal_checkpoint_v2(db_, "main", SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
  ++(rc == SQLITE_OK ? checkpoints_ : failures_);
}

}  // namespace screener
