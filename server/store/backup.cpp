#include "server/store/backup.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string_view>

#include "server/store/store.h"

namespace screener {
namespace {

Status ErrnoStatus(std::string_view what, const std::string& path) {
  const int e = errno;
  std::string msg = std::string(what) + " " + path + ": " + std::strerror(e);
  if (e == EIO) return Status::IOError(msg);
  return Status::Unavailable(msg);
}

// Closes a connection when it goes out of scope.
struct Db {
  sqlite3* db = nullptr;
  ~Db() {
    if (db != nullptr) sqlite3_close(db);
  }
};

Status SqliteError(sqlite3* db, int rc, std::string_view what, const std::string& path) {
  std::string msg = std::string(what) + " " + path + ": " +
                    (db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  const int primary = rc & 0xff;
  if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT) return Status::Corruption(msg);
  if (primary == SQLITE_IOERR) return Status::IOError(msg);
  return Status::Unavailable(msg);
}

Status Open(Db* out, const std::string& path, int flags, std::string_view what) {
  const int rc = sqlite3_open_v2(path.c_str(), &out->db, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) return SqliteError(out->db, rc, what, path);
  sqlite3_busy_timeout(out->db, 5000);
  return Status::Ok();
}

// One integer or text result of a pragma on `db`.
Result<std::string> Pragma(sqlite3* db, const char* sql, std::string_view what,
                           const std::string& path) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  if (rc != SQLITE_OK) return SqliteError(db, rc, what, path);
  std::string out;
  rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  const int final_rc = sqlite3_finalize(stmt);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) return SqliteError(db, final_rc, what, path);
  return out;
}

// The copy at `path` is a sound database of a schema this build reads.
Result<int> CheckDatabase(const std::string& path) {
  Db d;
  SCREENER_RETURN_IF_ERROR(Open(&d, path, SQLITE_OPEN_READONLY, "opening"));
  SCREENER_ASSIGN_OR_RETURN(std::string check,
                            Pragma(d.db, "PRAGMA integrity_check", "checking", path));
  if (check != "ok") return Status::Corruption("integrity check of " + path + ": " + check);
  SCREENER_ASSIGN_OR_RETURN(std::string version,
                            Pragma(d.db, "PRAGMA user_version", "reading", path));
  const int v = std::stoi(version);
  const int mine = static_cast<int>(CompiledMigrations().size());
  if (v > mine) {
    return Status::FailedPrecondition(path + " has schema version " + std::to_string(v) +
                                      "; this build reads up to " + std::to_string(mine));
  }
  if (v < 1) return Status::Corruption(path + " is not a screener store (schema version 0)");
  return v;
}

Status FsyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return ErrnoStatus("opening", path);
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) return ErrnoStatus("fsync of", path);
  return Status::Ok();
}

std::string DirectoryOf(const std::string& path) {
  std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

// Copies every page of `from` into a new file `tmp` with the backup API, in
// one read transaction of the source (one consistent snapshot).
Result<long long> CopyPages(const std::string& from, const std::string& tmp) {
  Db src;
  Db dst;
  SCREENER_RETURN_IF_ERROR(Open(&src, from, SQLITE_OPEN_READWRITE, "opening"));
  SCREENER_RETURN_IF_ERROR(Open(&dst, tmp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "creating"));
  sqlite3_backup* b = sqlite3_backup_init(dst.db, "main", src.db, "main");
  if (b == nullptr) return SqliteError(dst.db, sqlite3_errcode(dst.db), "copying to", tmp);
  int rc = SQLITE_OK;
  do {
    rc = sqlite3_backup_step(b, -1);
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) sqlite3_sleep(20);
  } while (rc == SQLITE_OK || rc == SQLITE_BUSY || rc == SQLITE_LOCKED);
  const long long pages = sqlite3_backup_pagecount(b);
  sqlite3_backup_finish(b);
  if (rc != SQLITE_DONE) return SqliteError(dst.db, rc, "copying", from);
  // A rollback-journal file: it is read and renamed with no -wal beside it
  // (Store::Open turns WAL mode back on).
  SCREENER_RETURN_IF_ERROR(Pragma(dst.db, "PRAGMA journal_mode=DELETE", "finishing", tmp).status());
  return pages;
}

// Copies `from` to `to` through a temporary file (see the header).
Result<BackupReport> CopyDatabase(const std::string& from, const std::string& to, bool overwrite,
                                  const std::function<Status()>& before_rename) {
  if (from.empty() || to.empty()) return Status::InvalidArgument("a path is empty");
  std::error_code ec;
  if (!std::filesystem::exists(from, ec)) return Status::NotFound("no database at " + from);
  if (std::filesystem::exists(to, ec)) {
    if (std::filesystem::equivalent(from, to, ec)) {
      return Status::InvalidArgument(from + " and " + to + " are the same file");
    }
    if (!overwrite) {
      return Status::AlreadyExists(to + " exists; pass --force to replace it");
    }
  }
  const std::string tmp = to + ".tmp-" + std::to_string(::getpid());
  std::filesystem::remove(tmp, ec);
  auto cleanup = [&tmp] {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
  };
  Result<long long> pages = CopyPages(from, tmp);
  Status st = pages.ok() ? FsyncPath(tmp, false) : pages.status();
  Result<int> version = st.ok() ? CheckDatabase(tmp) : Result<int>(st);
  if (version.ok() && before_rename) st = before_rename();
  if (!version.ok() || !st.ok()) {
    cleanup();
    return version.ok() ? st : version.status();
  }
  if (std::rename(tmp.c_str(), to.c_str()) != 0) {
    Status renamed = ErrnoStatus("renaming into place", to);
    cleanup();
    return renamed;
  }
  SCREENER_RETURN_IF_ERROR(FsyncPath(DirectoryOf(to), true));
  return BackupReport{*version, *pages, static_cast<long long>(std::filesystem::file_size(to, ec))};
}

// Empties the WAL of the database being replaced (so that no frame of it can
// be read against the restored file), then removes its -wal and -shm.
Status RetireOldDatabase(const std::string& db_path) {
  std::error_code ec;
  if (std::filesystem::exists(db_path, ec)) {
    Db old;
    if (Open(&old, db_path, SQLITE_OPEN_READWRITE, "opening").ok()) {
      (void)Pragma(old.db, "PRAGMA wal_checkpoint(TRUNCATE)", "checkpointing", db_path);
    }
  }
  std::filesystem::remove(db_path + "-wal", ec);
  if (ec) return Status::Unavailable("removing " + db_path + "-wal: " + ec.message());
  std::filesystem::remove(db_path + "-shm", ec);
  if (ec) return Status::Unavailable("removing " + db_path + "-shm: " + ec.message());
  return Status::Ok();
}

}  // namespace

Result<BackupReport> BackupDatabase(const std::string& db_path, const std::string& out_path,
                                    bool overwrite) {
  return CopyDatabase(db_path, out_path, overwrite, {});
}

Result<BackupReport> RestoreDatabase(const std::string& backup_path, const std::string& db_path,
                                     bool overwrite) {
  if (db_path.empty()) return Status::InvalidArgument("a path is empty");
  const std::string lock_path = db_path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) return ErrnoStatus("opening", lock_path);
  struct CloseFd {
    int fd;
    ~CloseFd() { ::close(fd); }
  } close_lock{fd};
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      return Status::FailedPrecondition("a screener-server is serving " + db_path +
                                        "; stop it before restoring");
    }
    return ErrnoStatus("locking", lock_path);
  }
  SCREENER_RETURN_IF_ERROR(CheckDatabase(backup_path).status());
  return CopyDatabase(backup_path, db_path, overwrite,
                      [&db_path] { return RetireOldDatabase(db_path); });
}

Result<std::unique_ptr<ServeLock>> ServeLock::Acquire(const std::string& db_path) {
  const std::string lock_path = db_path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) return ErrnoStatus("opening", lock_path);
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {
    Status st = errno == EWOULDBLOCK
                    ? Status::Unavailable(db_path + " is being restored; try again when it ends")
                    : ErrnoStatus("locking", lock_path);
    ::close(fd);
    return st;
  }
  return std::unique_ptr<ServeLock>(new ServeLock(fd));
}

ServeLock::~ServeLock() { ::close(fd_); }

}  // namespace screener
