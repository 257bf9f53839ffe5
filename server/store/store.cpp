// SQLite implementation of Store (see store.h and docs/store.md).
//
// One connection, one mutex: every public method takes `mu_` for its whole
// duration, so a transaction's statements never interleave with another
// thread's. All values reach SQL through bound parameters; the only SQL built
// from numbers is `PRAGMA user_version = N` (PRAGMA takes no parameters), and
// N comes from the compiled migration list, never from input.
#include "server/store/store.h"

#include <openssl/rand.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "common/hash.h"
#include "common/mutex.h"
#include "server/store/checkpointer.h"

namespace screener {
namespace {

// PRAGMA journal_size_limit: after a checkpoint the WAL is truncated to this
// size, so one burst of writes does not keep a large file around forever.
constexpr std::int64_t kJournalSizeLimitBytes = std::int64_t{64} << 20;
// Random bytes in a token: 256 bits, so a plain (unsalted, fast) SHA-256 is
// the right way to store it (nothing to brute-force, unlike a password).
constexpr int kTokenRandomBytes = 32;
// base64url without padding of kTokenRandomBytes bytes.
constexpr std::size_t kTokenRandomChars = (kTokenRandomBytes * 4 + 2) / 3;

std::int64_t SystemClockMs() {
  using std::chrono::duration_cast;
  using std::chrono::milliseconds;
  using std::chrono::system_clock;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

std::string_view PrimaryCodeName(int rc) {
  switch (rc & 0xff) {
    case SQLITE_ERROR:
      return "SQLITE_ERROR";
    case SQLITE_INTERNAL:
      return "SQLITE_INTERNAL";
    case SQLITE_PERM:
      return "SQLITE_PERM";
    case SQLITE_ABORT:
      return "SQLITE_ABORT";
    case SQLITE_BUSY:
      return "SQLITE_BUSY";
    case SQLITE_LOCKED:
      return "SQLITE_LOCKED";
    case SQLITE_NOMEM:
      return "SQLITE_NOMEM";
    case SQLITE_READONLY:
      return "SQLITE_READONLY";
    case SQLITE_INTERRUPT:
      return "SQLITE_INTERRUPT";
    case SQLITE_IOERR:
      return "SQLITE_IOERR";
    case SQLITE_CORRUPT:
      return "SQLITE_CORRUPT";
    case SQLITE_FULL:
      return "SQLITE_FULL";
    case SQLITE_CANTOPEN:
      return "SQLITE_CANTOPEN";
    case SQLITE_PROTOCOL:
      return "SQLITE_PROTOCOL";
    case SQLITE_SCHEMA:
      return "SQLITE_SCHEMA";
    case SQLITE_TOOBIG:
      return "SQLITE_TOOBIG";
    case SQLITE_CONSTRAINT:
      return "SQLITE_CONSTRAINT";
    case SQLITE_MISMATCH:
      return "SQLITE_MISMATCH";
    case SQLITE_MISUSE:
      return "SQLITE_MISUSE";
    case SQLITE_NOTADB:
      return "SQLITE_NOTADB";
    default:
      return "SQLITE_?";
  }
}

// The one place SQLite result codes become Status codes (docs/store.md,
// "Error mapping"). `what` names the operation, `detail` is SQLite's message.
Status SqliteStatus(int rc, std::string_view what, std::string_view detail) {
  std::string msg = std::string(what) + ": " + std::string(detail) + " (" +
                    std::string(PrimaryCodeName(rc)) + ", code " + std::to_string(rc) + ")";
  switch (rc & 0xff) {
    case SQLITE_FULL:
    case SQLITE_READONLY:
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_NOMEM:
    case SQLITE_INTERRUPT:
    case SQLITE_PROTOCOL:
    case SQLITE_PERM:
      return Status::Unavailable(std::move(msg));
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return Status::Corruption(std::move(msg));
    case SQLITE_CONSTRAINT:
      if (rc == SQLITE_CONSTRAINT_PRIMARYKEY || rc == SQLITE_CONSTRAINT_UNIQUE) {
        return Status::AlreadyExists(std::move(msg));
      }
      return Status::InvalidArgument(std::move(msg));
    case SQLITE_TOOBIG:
    case SQLITE_MISMATCH:
      return Status::InvalidArgument(std::move(msg));
    default:
      return Status::Internal(std::move(msg));
  }
}

Status SqliteStatus(sqlite3* db, int rc, std::string_view what) {
  return SqliteStatus(rc, what, db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
}

// Runs SQL without parameters or result rows (transaction control, PRAGMAs,
// migration scripts; several statements allowed).
Status Exec(sqlite3* db, const char* sql, std::string_view what) {
  char* err = nullptr;
  int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
  if (rc == SQLITE_OK) return Status::Ok();
  std::string detail = err != nullptr ? err : sqlite3_errstr(rc);
  sqlite3_free(err);
  // sqlite3_exec reports the primary code; the extended one is more precise.
  int ext = sqlite3_extended_errcode(db);
  return SqliteStatus((ext & 0xff) == (rc & 0xff) ? ext : rc, what, detail);
}

// float32 little-endian, independent of the host's byte order; bit_cast keeps
// every bit (signed zeros, NaN payloads).
std::string EncodeFloats(const std::vector<float>& v) {
  std::string out(v.size() * 4, '\0');
  for (std::size_t i = 0; i < v.size(); ++i) {
    auto bits = std::bit_cast<std::uint32_t>(v[i]);
    for (int k = 0; k < 4; ++k) out[4 * i + k] = static_cast<char>((bits >> (8 * k)) & 0xff);
  }
  return out;
}

std::vector<float> DecodeFloats(std::string_view bytes) {
  std::vector<float> v(bytes.size() / 4);
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      bits |= std::uint32_t{static_cast<unsigned char>(bytes[4 * i + k])} << (8 * k);
    }
    v[i] = std::bit_cast<float>(bits);
  }
  return v;
}

std::string Base64Url(const unsigned char* data, std::size_t n) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out;
  out.reserve((n * 4 + 2) / 3);
  for (std::size_t i = 0; i < n; i += 3) {
    std::uint32_t chunk = std::uint32_t{data[i]} << 16;
    if (i + 1 < n) chunk |= std::uint32_t{data[i + 1]} << 8;
    if (i + 2 < n) chunk |= data[i + 2];
    const std::size_t remaining = n - i;
    const std::size_t chars = remaining >= 3 ? 4 : remaining + 1;  // no padding
    for (std::size_t k = 0; k < chars; ++k) out.push_back(kAlphabet[(chunk >> (18 - 6 * k)) & 63]);
  }
  return out;
}

// A prepared statement in use: binds, steps, reads columns, and on
// destruction resets (cached statements) or finalizes (one-off ones), so no
// statement keeps a read transaction open. The first bind error is reported
// by Step().
class Stmt {
 public:
  Stmt(sqlite3* db, sqlite3_stmt* stmt, bool owned, std::string_view what)
      : db_(db), stmt_(stmt), owned_(owned), what_(what) {}
  Stmt(Stmt&& other) noexcept
      : db_(other.db_),
        stmt_(std::exchange(other.stmt_, nullptr)),
        owned_(other.owned_),
        what_(other.what_),
        bind_rc_(other.bind_rc_) {}
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& operator=(Stmt&&) = delete;
  ~Stmt() {
    if (stmt_ == nullptr) return;
    if (owned_) {
      sqlite3_finalize(stmt_);
    } else {
      sqlite3_reset(stmt_);
      sqlite3_clear_bindings(stmt_);
    }
  }

  void Bind(int i, std::int64_t v) { Check(sqlite3_bind_int64(stmt_, i, v)); }
  void Bind(int i, int v) { Check(sqlite3_bind_int(stmt_, i, v)); }
  void Bind(int i, double v) { Check(sqlite3_bind_double(stmt_, i, v)); }
  // Binds TEXT, also when empty (an empty string_view may have a null data()).
  void Bind(int i, std::string_view v) {
    Check(sqlite3_bind_text64(stmt_, i, v.empty() ? "" : v.data(), v.size(), SQLITE_TRANSIENT,
                              SQLITE_UTF8));
  }
  void Bind(int i, const char* v) { Bind(i, std::string_view(v)); }
  void Bind(int i, const std::string& v) { Bind(i, std::string_view(v)); }
  // Binds NULL for "" (optional text columns).
  void BindTextOrNull(int i, std::string_view v) {
    if (v.empty()) {
      Check(sqlite3_bind_null(stmt_, i));
    } else {
      Bind(i, v);
    }
  }
  void Bind(int i, std::optional<std::int64_t> v) {
    if (v) {
      Bind(i, *v);
    } else {
      Check(sqlite3_bind_null(stmt_, i));
    }
  }
  // Binds a BLOB, never NULL (an empty vector is a zero-length blob).
  void BindBlob(int i, std::string_view bytes) {
    if (bytes.empty()) {
      Check(sqlite3_bind_zeroblob(stmt_, i, 0));
    } else {
      Check(sqlite3_bind_blob64(stmt_, i, bytes.data(), bytes.size(), SQLITE_TRANSIENT));
    }
  }

  // true: a row is available; false: done.
  Result<bool> Step() {
    if (bind_rc_ != SQLITE_OK) return SqliteStatus(db_, bind_rc_, what_);
    int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    return SqliteStatus(db_, rc, what_);
  }
  // Steps to completion, ignoring rows.
  Status Run() {
    while (true) {
      SCREENER_ASSIGN_OR_RETURN(bool row, Step());
      if (!row) return Status::Ok();
    }
  }
  int Changes() const { return sqlite3_changes(db_); }
  int ExtendedErrcode() const { return sqlite3_extended_errcode(db_); }

  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::int64_t Int64(int col) const { return sqlite3_column_int64(stmt_, col); }
  int Int(int col) const { return sqlite3_column_int(stmt_, col); }
  double Double(int col) const { return sqlite3_column_double(stmt_, col); }
  // "" for NULL.
  std::string Text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p != nullptr ? std::string(p, sqlite3_column_bytes(stmt_, col)) : std::string();
  }
  std::string_view Blob(int col) const {
    const void* p = sqlite3_column_blob(stmt_, col);
    int n = sqlite3_column_bytes(stmt_, col);
    return p != nullptr ? std::string_view(static_cast<const char*>(p), n) : std::string_view();
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK && bind_rc_ == SQLITE_OK) bind_rc_ = rc;
  }

  sqlite3* db_;
  sqlite3_stmt* stmt_;
  bool owned_;
  std::string_view what_;
  int bind_rc_ = SQLITE_OK;
};

Result<Stmt> PrepareOnce(sqlite3* db, const char* sql, std::string_view what) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  if (rc != SQLITE_OK) return SqliteStatus(db, rc, what);
  return Stmt(db, stmt, /*owned=*/true, what);
}

// RAII write transaction: BEGIN IMMEDIATE takes the write lock up front (so a
// transaction never fails half-way on lock upgrade), and the destructor rolls
// back unless Commit() succeeded. SQLite rolls some failures back by itself
// (disk full, I/O error); sqlite3_get_autocommit tells whether a transaction
// is still open, so the rollback is issued exactly when one is.
class Transaction {
 public:
  Transaction(sqlite3* db, std::string_view what) : db_(db), what_(what) {}
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() { Rollback(); }

  Status Begin() {
    SCREENER_RETURN_IF_ERROR(Exec(db_, "BEGIN IMMEDIATE", what_));
    open_ = true;
    return Status::Ok();
  }
  Status Commit() {
    Status s = Exec(db_, "COMMIT", what_);
    if (s.ok()) {
      open_ = false;
    } else {
      Rollback();
    }
    return s;
  }

 private:
  void Rollback() {
    if (!open_) return;
    open_ = false;
    if (sqlite3_get_autocommit(db_) == 0) {
      // A failed ROLLBACK leaves nothing better to do: SQLite guarantees the
      // uncommitted changes never become visible, and the next BEGIN reports
      // whatever is wrong.
      (void)Exec(db_, "ROLLBACK", what_);
    }
  }

  sqlite3* db_;
  std::string_view what_;
  bool open_ = false;
};

Result<int> UserVersion(sqlite3* db) {
  SCREENER_ASSIGN_OR_RETURN(Stmt stmt, PrepareOnce(db, "PRAGMA user_version", "read user_version"));
  SCREENER_ASSIGN_OR_RETURN(bool row, stmt.Step());
  if (!row) return Status::Internal("PRAGMA user_version returned no row");
  return stmt.Int(0);
}

// Applies one migration in its own transaction; no-op when another process
// applied it meanwhile (the version is re-read under the write lock).
Status ApplyMigration(sqlite3* db, const Migration& m, std::int64_t now_ms) {
  std::string what = "applying migration " + std::string(m.name);
  Transaction tx(db, what);
  SCREENER_RETURN_IF_ERROR(tx.Begin());
  SCREENER_ASSIGN_OR_RETURN(int current, UserVersion(db));
  if (current >= m.version) return Status::Ok();
  if (current != m.version - 1) {
    return Status::Internal(what + ": database is at version " + std::to_string(current));
  }
  std::string sql(m.sql);
  SCREENER_RETURN_IF_ERROR(Exec(db, sql.c_str(), what));
  if (sqlite3_get_autocommit(db) != 0) {
    return Status::Internal(what +
                            ": the migration ended the transaction (no BEGIN/COMMIT in "
                            "migration files)");
  }
  {
    SCREENER_ASSIGN_OR_RETURN(
        Stmt insert, PrepareOnce(db,
                                 "INSERT INTO schema_migrations (version, name, sql_sha256, "
                                 "applied_at) VALUES (?1, ?2, ?3, ?4)",
                                 what));
    insert.Bind(1, m.version);
    insert.Bind(2, m.name);
    insert.Bind(3, Sha256Hex(m.sql));
    insert.Bind(4, now_ms);
    SCREENER_RETURN_IF_ERROR(insert.Run());
  }
  // PRAGMA takes no bound parameters; m.version is compiled in, not input.
  std::string set_version = "PRAGMA user_version = " + std::to_string(m.version);
  SCREENER_RETURN_IF_ERROR(Exec(db, set_version.c_str(), what));
  {
    SCREENER_ASSIGN_OR_RETURN(Stmt fk, PrepareOnce(db, "PRAGMA foreign_key_check", what));
    SCREENER_ASSIGN_OR_RETURN(bool violation, fk.Step());
    if (violation) {
      return Status::Internal(what + ": leaves a foreign key violation in table " + fk.Text(0));
    }
  }
  return tx.Commit();
}

Status Migrate(sqlite3* db, std::int64_t now_ms) {
  std::span<const Migration> migrations = CompiledMigrations();
  const int latest = static_cast<int>(migrations.size());
  for (int i = 0; i < latest; ++i) {
    if (migrations[i].version != i + 1) {
      return Status::Internal("compiled migrations are not numbered 1..n");
    }
  }
  SCREENER_ASSIGN_OR_RETURN(int current, UserVersion(db));
  if (current > latest) {
    return Status::FailedPrecondition(
        "database schema version " + std::to_string(current) +
        " is newer than this build supports (" + std::to_string(latest) +
        "); run a newer screener-server or restore a matching backup");
  }
  if (current < 0) {
    return Status::Corruption("database schema version " + std::to_string(current) +
                              " is negative");
  }
  if (current == latest) return Status::Ok();
  if (sqlite3_db_readonly(db, "main") == 1) {
    return Status::Unavailable("database is read-only but needs migrating from schema version " +
                               std::to_string(current) + " to " + std::to_string(latest));
  }
  for (int v = current + 1; v <= latest; ++v) {
    SCREENER_RETURN_IF_ERROR(ApplyMigration(db, migrations[v - 1], now_ms));
  }
  return Status::Ok();
}

// Opens and configures one connection and brings the schema up to date.
// `create`: create the file when missing (Store::Open only; a reopen must not
// replace a file deleted meanwhile by an empty database).
Result<sqlite3*> OpenConnection(const std::string& path, const StoreOptions& options, bool create,
                                std::int64_t now_ms) {
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX;
  if (create) flags |= SQLITE_OPEN_CREATE;
#ifdef SQLITE_OPEN_EXRESCODE
  flags |= SQLITE_OPEN_EXRESCODE;
#endif
  sqlite3* db = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  const std::string what = "opening " + path;
  if (rc != SQLITE_OK) {
    Status s = SqliteStatus(db, rc, what);
    sqlite3_close(db);
    return s;
  }
  auto configure = [&]() -> Status {
    sqlite3_extended_result_codes(db, 1);
    int busy_rc = sqlite3_busy_timeout(db, options.busy_timeout_ms);
    if (busy_rc != SQLITE_OK) return SqliteStatus(db, busy_rc, what);
    // Refuse writes to sqlite_schema and other ways of corrupting the file by SQL.
    sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
    // The schema uses json_valid() in a CHECK; this file is our own, so its
    // schema is trusted (some builds default to trusted_schema=OFF).
    SCREENER_RETURN_IF_ERROR(Exec(db, "PRAGMA trusted_schema = ON", what));
    SCREENER_RETURN_IF_ERROR(Exec(db, "PRAGMA foreign_keys = ON", what));
    // The first statement that reads the file: a non-database fails here.
    std::string mode;
    {
      SCREENER_ASSIGN_OR_RETURN(Stmt wal, PrepareOnce(db, "PRAGMA journal_mode = WAL", what));
      SCREENER_ASSIGN_OR_RETURN(bool row, wal.Step());
      if (row) mode = wal.Text(0);
    }  // finalized: a pending statement would block the migrations' COMMIT
    if (mode != "wal") {
      if (sqlite3_db_readonly(db, "main") == 1) {
        return Status::Unavailable(what + ": read-only and not in WAL mode (" + mode + ")");
      }
      return Status::FailedPrecondition(what + ": cannot enable WAL mode (journal_mode is " + mode +
                                        ")");
    }
    SCREENER_RETURN_IF_ERROR(Exec(
        db, options.synchronous_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL",
        what));
    std::string limit = "PRAGMA journal_size_limit = " + std::to_string(kJournalSizeLimitBytes);
    SCREENER_RETURN_IF_ERROR(Exec(db, limit.c_str(), what));
    return Migrate(db, now_ms).WithContext(path);
  };
  Status s = configure();
  if (!s.ok()) {
    sqlite3_close(db);
    return s;
  }
  return db;
}

constexpr const char* kSessionColumns =
    "id, token_id, participant_ref, mode, simulator, max_turns, bundle_id, status, created_at, "
    "updated_at, ended_at, end_reason";

SessionRecord ReadSession(const Stmt& s) {
  SessionRecord r;
  r.id = s.Text(0);
  r.token_id = s.Int64(1);
  r.participant_ref = s.Text(2);
  r.mode = s.Text(3);
  r.simulator = s.Text(4);
  r.max_turns = s.Int(5);
  r.bundle_id = s.Text(6);
  r.status = s.Text(7);
  r.created_ms = s.Int64(8);
  r.updated_ms = s.Int64(9);
  r.ended_ms = s.Int64(10);
  r.end_reason = s.Text(11);
  return r;
}

constexpr const char* kTurnColumns =
    "session_id, turn, question_id, response_text, response_vector, p_mci, p_nl, tau, bundle_id, "
    "created_at, chosen_by, question_text";

Result<TurnRecord> ReadTurn(const Stmt& s) {
  TurnRecord r;
  r.session_id = s.Text(0);
  r.turn = s.Int(1);
  r.question_id = s.Text(2);
  r.response_text = s.Text(3);
  std::string_view blob = s.Blob(4);
  if (blob.size() % 4 != 0) {
    return Status::Corruption("turn " + std::to_string(r.turn) + " of session " + r.session_id +
                              ": response_vector is " + std::to_string(blob.size()) + " bytes");
  }
  r.response_vector = DecodeFloats(blob);
  r.p_mci = s.Double(5);
  r.p_nl = s.Double(6);
  r.tau = s.Int(7);
  r.bundle_id = s.Text(8);
  r.created_ms = s.Int64(9);
  r.chosen_by = s.Text(10);
  r.question_text = s.Text(11);
  return r;
}

TokenRecord ReadToken(const Stmt& s) {
  TokenRecord r;
  r.id = s.Int64(0);
  r.role = s.Text(1);
  r.label = s.Text(2);
  r.created_ms = s.Int64(3);
  r.revoked = !s.IsNull(4);
  r.revoked_ms = s.Int64(4);
  r.expires_ms = s.Int64(5);
  return r;
}

StatusCode CodeOf(const Status& s) { return s.code(); }
template <typename T>
StatusCode CodeOf(const Result<T>& r) {
  return r.ok() ? StatusCode::kOk : r.status().code();
}

Status CheckLimit(int limit, std::string_view what) {
  if (limit < 1 || limit > kStoreMaxPageSize) {
    return Status::InvalidArgument(std::string(what) + ": limit must be in 1.." +
                                   std::to_string(kStoreMaxPageSize) + ", got " +
                                   std::to_string(limit));
  }
  return Status::Ok();
}

class SqliteStore final : public Store {
  struct PendingWrite;  // the group commit's queue entries (defined below)

 public:
  SqliteStore(std::string path, StoreOptions options, sqlite3* db)
      : path_(std::move(path)),
        options_(std::move(options)),
        checkpointer_(std::make_unique<WalCheckpointer>(path_, options_.checkpoint_pages,
                                                        options_.checkpoint_force_pages)),
        db_(db) {
    checkpointer_->InstallWalHook(db);
  }
  ~SqliteStore() override {
    std::thread committer;
    {
      MutexLock q(&queue_mu_);
      closing_ = true;
      queue_cv_.Signal();
      committer.swap(committer_);
    }
    if (committer.joinable()) committer.join();  // after writing what is queued
    checkpointer_.reset();  // so that the writer's close is the last one (it checkpoints)
    MutexLock lock(&mu_);
    CloseLocked();
  }

  Result<int> SchemaVersion() override {
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("SchemaVersion", /*write=*/false));
    return UserVersion(db_);
  }

  // --- Tokens ---------------------------------------------------------------

  Result<std::string> CreateToken(std::string_view role, std::string_view label,
                                  std::int64_t expires_ms) override {
    constexpr std::string_view kWhat = "CreateToken";
    if (expires_ms != 0 && expires_ms <= Now()) {
      return Status::InvalidArgument("CreateToken: the expiry time must be in the future");
    }
    std::array<unsigned char, kTokenRandomBytes> random{};
    if (RAND_bytes(random.data(), static_cast<int>(random.size())) != 1) {
      return Status::Internal("CreateToken: OpenSSL RAND_bytes failed");
    }
    std::string plaintext = std::string(kTokenPrefix) + Base64Url(random.data(), random.size());
    MutexLock lock(&mu_);
    return WriteLocked(kWhat, [&]() REQUIRES(mu_) -> Result<std::string> {
      SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("INSERT INTO tokens (token_sha256, role, label, "
                                                "created_at, expires_at) VALUES (?1, ?2, ?3, ?4, "
                                                "nullif(?5, 0))",
                                                kWhat));
      s.Bind(1, Sha256Hex(plaintext));
      s.Bind(2, role);
      s.Bind(3, label);
      s.Bind(4, Now());
      s.Bind(5, expires_ms);
      SCREENER_RETURN_IF_ERROR(s.Run());
      return plaintext;
    });
  }

  Result<std::optional<TokenRecord>> FindToken(std::string_view plaintext) override {
    if (plaintext.size() != kTokenPrefix.size() + kTokenRandomChars ||
        !plaintext.starts_with(kTokenPrefix)) {
      return std::optional<TokenRecord>();
    }
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("FindToken", /*write=*/false));
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("SELECT id, role, label, created_at, revoked_at, "
                                              "expires_at FROM tokens WHERE token_sha256 = ?1",
                                              "FindToken"));
    s.Bind(1, Sha256Hex(plaintext));
    SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
    if (!row) return std::optional<TokenRecord>();
    TokenRecord r = ReadToken(s);
    if (r.revoked || (r.expires_ms != 0 && Now() >= r.expires_ms)) {
      return std::optional<TokenRecord>();
    }
    return std::optional<TokenRecord>(std::move(r));
  }

  Status RevokeToken(std::int64_t id) override {
    constexpr std::string_view kWhat = "RevokeToken";
    MutexLock lock(&mu_);
    return WriteLocked(kWhat, [&]() REQUIRES(mu_) -> Status {
      Transaction tx(db_, kWhat);
      SCREENER_RETURN_IF_ERROR(tx.Begin());
      {
        SCREENER_ASSIGN_OR_RETURN(Stmt exists,
                                  Prepare("SELECT 1 FROM tokens WHERE id = ?1", kWhat));
        exists.Bind(1, id);
        SCREENER_ASSIGN_OR_RETURN(bool row, exists.Step());
        if (!row) return Status::NotFound("RevokeToken: no token " + std::to_string(id));
      }
      {
        SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("UPDATE tokens SET revoked_at = max(created_at, "
                                                  "?1) WHERE id = ?2 AND revoked_at IS NULL",
                                                  kWhat));
        s.Bind(1, Now());
        s.Bind(2, id);
        SCREENER_RETURN_IF_ERROR(s.Run());
      }
      return tx.Commit();
    });
  }

  Result<std::vector<TokenRecord>> ListTokens() override {
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("ListTokens", /*write=*/false));
    SCREENER_ASSIGN_OR_RETURN(
        Stmt s, Prepare("SELECT id, role, label, created_at, revoked_at, expires_at FROM tokens "
                        "ORDER BY id",
                        "ListTokens"));
    std::vector<TokenRecord> out;
    while (true) {
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      if (!row) break;
      out.push_back(ReadToken(s));
    }
    return out;
  }

  // --- Sessions -------------------------------------------------------------

  Status CreateSession(const SessionRecord& session,
                       const std::optional<SessionAudit>& audit) override {
    // Joins the group commit (see AppendTurn); the session and its audit
    // entry share one savepoint.
    return InGroupCommit<Status>(
        "CreateSession", [&]() REQUIRES(mu_) { return CreateWithAuditLocked(session, audit); });
  }

  void CreateSessionAsync(SessionRecord session, std::optional<SessionAudit> audit,
                          WriteDone done) override {
    auto out = std::make_shared<Status>(Status::Internal("CreateSession: not written"));
    QueueAsync(
        [this, out, session = std::move(session), audit = std::move(audit)]()
            NO_THREAD_SAFETY_ANALYSIS {  // runs in WriteQueuedLocked, under mu_
              *out = CreateWithAuditLocked(session, audit);
              return out->ok();
            },
        [out, done = std::move(done)](const Status& batch) { done(batch.ok() ? *out : batch); });
  }

  // The session and its audit entry (see CreateSession).
  Status CreateWithAuditLocked(const SessionRecord& session,
                               const std::optional<SessionAudit>& audit) REQUIRES(mu_) {
    SCREENER_RETURN_IF_ERROR(CreateOneLocked(session));
    if (!audit) return Status::Ok();
    return AuditOneLocked(audit->token_id, audit->action, session.id, audit->detail);
  }

  // One session insert inside the caller's transaction (see CreateSession).
  Status CreateOneLocked(const SessionRecord& session) REQUIRES(mu_) {
    constexpr std::string_view kWhat = "CreateSession";
    SCREENER_ASSIGN_OR_RETURN(
        Stmt s, Prepare("INSERT INTO sessions (id, token_id, participant_ref, mode, simulator, "
                        "max_turns, bundle_id, status, created_at, updated_at) "
                        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, 'open', ?8, ?8)",
                        kWhat));
    s.Bind(1, session.id);
    s.Bind(2, session.token_id);
    s.Bind(3, session.participant_ref);
    s.Bind(4, session.mode);
    s.BindTextOrNull(5, session.simulator);
    s.Bind(6, session.max_turns);
    s.Bind(7, session.bundle_id);
    s.Bind(8, Now());
    Status st = s.Run();
    if (st.code() == StatusCode::kAlreadyExists) {
      return Status::AlreadyExists("CreateSession: session " + session.id + " already exists");
    }
    if (!st.ok() && s.ExtendedErrcode() == SQLITE_CONSTRAINT_FOREIGNKEY) {
      return Status::InvalidArgument("CreateSession: no token " + std::to_string(session.token_id));
    }
    return st;
  }

  Result<std::optional<SessionRecord>> GetSession(std::string_view id) override {
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("GetSession", /*write=*/false));
    return LoadSessionLocked(id, "GetSession");
  }

  Result<SessionPage> ListSessions(std::optional<std::int64_t> token_id, int limit,
                                   std::string_view after_id) override {
    constexpr std::string_view kWhat = "ListSessions";
    SCREENER_RETURN_IF_ERROR(CheckLimit(limit, kWhat));
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked(kWhat, /*write=*/false));
    // A read transaction, so the cursor lookup and the page see one snapshot.
    SCREENER_RETURN_IF_ERROR(Exec(db_, "BEGIN", kWhat));
    struct EndRead {
      sqlite3* db;
      ~EndRead() {
        if (sqlite3_get_autocommit(db) == 0) (void)Exec(db, "ROLLBACK", "ListSessions");
      }
    } end_read{db_};

    // Start strictly after (created_at, id) of the cursor; before everything
    // when there is none (ids are non-empty, so "" sorts first).
    std::int64_t after_created = INT64_MIN;
    std::string after = "";
    if (!after_id.empty()) {
      SCREENER_ASSIGN_OR_RETURN(std::optional<SessionRecord> cursor,
                                LoadSessionLocked(after_id, kWhat));
      if (!cursor || (token_id && cursor->token_id != *token_id)) {
        return Status::InvalidArgument("ListSessions: unknown cursor " + std::string(after_id));
      }
      after_created = cursor->created_ms;
      after = cursor->id;
    }
    static const std::string kAll = std::string("SELECT ") + kSessionColumns +
                                    " FROM sessions WHERE (created_at, id) > (?1, ?2) "
                                    "ORDER BY created_at, id LIMIT ?3";
    static const std::string kByToken = std::string("SELECT ") + kSessionColumns +
                                        " FROM sessions WHERE token_id = ?4 AND "
                                        "(created_at, id) > (?1, ?2) "
                                        "ORDER BY created_at, id LIMIT ?3";
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare(token_id ? kByToken.c_str() : kAll.c_str(), kWhat));
    s.Bind(1, after_created);
    s.Bind(2, after);
    s.Bind(3, limit + 1);  // one more than asked: is there a next page?
    if (token_id) s.Bind(4, *token_id);
    SessionPage page;
    while (true) {
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      if (!row) break;
      page.items.push_back(ReadSession(s));
    }
    if (page.items.size() > static_cast<std::size_t>(limit)) {
      page.items.pop_back();
      page.next_cursor = page.items.back().id;
    }
    return page;
  }

  Result<std::vector<SessionRecord>> OpenSessions() override {
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("OpenSessions", /*write=*/false));
    static const std::string kSql = std::string("SELECT ") + kSessionColumns +
                                    " FROM sessions WHERE status = 'open' ORDER BY created_at, id";
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare(kSql.c_str(), "OpenSessions"));
    std::vector<SessionRecord> out;
    while (true) {
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      if (!row) break;
      out.push_back(ReadSession(s));
    }
    return out;
  }

  Status EndSession(std::string_view id, std::string_view reason, std::string_view episode_json,
                    std::string_view bundle_id, const std::optional<SessionAudit>& audit) override {
    // Joins the group commit (see AppendTurn); the status change, the episode
    // and the audit entry share one savepoint, so they are written together
    // or not at all.
    return InGroupCommit<Status>("EndSession", [&]() REQUIRES(mu_) {
      return EndWithAuditLocked(id, reason, episode_json, bundle_id, audit);
    });
  }

  void EndSessionAsync(std::string id, std::string reason, std::string episode_json,
                       std::string bundle_id, std::optional<SessionAudit> audit,
                       WriteDone done) override {
    auto out = std::make_shared<Status>(Status::Internal("EndSession: not written"));
    QueueAsync(
        [this, out, id = std::move(id), reason = std::move(reason),
         episode_json = std::move(episode_json), bundle_id = std::move(bundle_id),
         audit = std::move(audit)]() NO_THREAD_SAFETY_ANALYSIS {  // under mu_, as above
          *out = EndWithAuditLocked(id, reason, episode_json, bundle_id, audit);
          return out->ok();
        },
        [out, done = std::move(done)](const Status& batch) { done(batch.ok() ? *out : batch); });
  }

  // The end, the episode and the audit entry (see EndSession).
  Status EndWithAuditLocked(std::string_view id, std::string_view reason,
                            std::string_view episode_json, std::string_view bundle_id,
                            const std::optional<SessionAudit>& audit) REQUIRES(mu_) {
    SCREENER_RETURN_IF_ERROR(EndOneLocked(id, reason, episode_json, bundle_id));
    if (!audit) return Status::Ok();
    return AuditOneLocked(audit->token_id, audit->action, id, audit->detail);
  }

  // One session end inside the caller's transaction (see EndSession).
  Status EndOneLocked(std::string_view id, std::string_view reason, std::string_view episode_json,
                      std::string_view bundle_id) REQUIRES(mu_) {
    constexpr std::string_view kWhat = "EndSession";
    SCREENER_ASSIGN_OR_RETURN(std::optional<SessionRecord> session, LoadSessionLocked(id, kWhat));
    if (!session) return Status::NotFound("EndSession: no session " + std::string(id));
    if (session->status == "ended") {
      return Status::FailedPrecondition("EndSession: session " + std::string(id) +
                                        " has already ended");
    }
    const std::int64_t now = Now();
    {
      SCREENER_ASSIGN_OR_RETURN(
          Stmt s, Prepare("UPDATE sessions SET status = 'ended', ended_at = max(created_at, ?1), "
                          "end_reason = ?2, updated_at = max(updated_at, ?1) WHERE id = ?3",
                          kWhat));
      s.Bind(1, now);
      s.Bind(2, reason);
      s.Bind(3, id);
      SCREENER_RETURN_IF_ERROR(s.Run());
    }
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("INSERT INTO episodes (session_id, bundle_id, "
                                              "episode_json, created_at) VALUES (?1, ?2, ?3, ?4)",
                                              kWhat));
    s.Bind(1, id);
    s.Bind(2, bundle_id);
    s.Bind(3, episode_json);
    s.Bind(4, now);
    return s.Run();
  }

  Result<std::optional<EpisodeRecord>> GetEpisode(std::string_view session_id) override {
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("GetEpisode", /*write=*/false));
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("SELECT session_id, bundle_id, episode_json, "
                                              "created_at FROM episodes WHERE session_id = ?1",
                                              "GetEpisode"));
    s.Bind(1, session_id);
    SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
    if (!row) return std::optional<EpisodeRecord>();
    EpisodeRecord r;
    r.session_id = s.Text(0);
    r.bundle_id = s.Text(1);
    r.episode_json = s.Text(2);
    r.created_ms = s.Int64(3);
    return std::optional<EpisodeRecord>(std::move(r));
  }

  // --- Turns ----------------------------------------------------------------

  Result<AppendOutcome> AppendTurn(const TurnRecord& turn) override {
    SCREENER_RETURN_IF_ERROR(CheckTurn(turn));
    // Group commit: concurrent appends (and audit entries) queue up; whoever
    // holds the lock next writes every queued write in one transaction (a
    // savepoint each, so one refusal does not undo the others) and one fsync,
    // then hands each caller its own outcome. A write is acknowledged only
    // after that commit.
    return InGroupCommit<Result<AppendOutcome>>(
        "AppendTurn", [&]() REQUIRES(mu_) { return AppendOneLocked(turn, "AppendTurn"); },
        Inserted);
  }

  // The same group commit, written by the commit thread: the caller only
  // queues the turn (see Store::AppendTurnAsync).
  void AppendTurnAsync(TurnRecord turn, AppendDone done) override {
    if (Status bad = CheckTurn(turn); !bad.ok()) return done(bad);
    auto out = std::make_shared<Result<AppendOutcome>>(Status::Internal("AppendTurn: not written"));
    QueueAsync(
        [this, out, turn = std::move(turn)]() NO_THREAD_SAFETY_ANALYSIS {
          // Runs inside WriteQueuedLocked, which holds mu_ (the analysis
          // cannot follow the call through std::function).
          *out = AppendOneLocked(turn, "AppendTurn");
          return Inserted(*out);
        },
        [out, done = std::move(done)](const Status& batch) {
          done(batch.ok() ? std::move(*out) : Result<AppendOutcome>(batch));
        });
  }

  // Queues an asynchronous write for the commit thread (started here the
  // first time); `on_done` gets the batch's status there.
  void QueueAsync(std::function<bool()> write, std::function<void(const Status&)> on_done) {
    auto* p = new PendingWrite;
    p->write = std::move(write);
    p->on_done = std::move(on_done);
    MutexLock q(&queue_mu_);
    queue_.push_back(p);
    if (!committer_.joinable()) committer_ = std::thread([this] { CommitLoop(); });
    queue_cv_.Signal();
  }

  // Whether an append's outcome changed the database (its savepoint stays).
  static bool Inserted(const Result<AppendOutcome>& r) {
    return r.ok() && r->kind == AppendOutcome::kInserted;
  }

  // AppendTurn's checks before any I/O.
  static Status CheckTurn(const TurnRecord& turn) {
    if (turn.turn < 1)
      return Status::InvalidArgument("AppendTurn: turn must be >= 1, got " +
                                     std::to_string(turn.turn));
    // NaN would be stored as NULL and reported as a NOT NULL violation.
    if (std::isnan(turn.p_mci) || std::isnan(turn.p_nl))
      return Status::InvalidArgument("AppendTurn: p_mci and p_nl must be numbers, got NaN");
    return Status::Ok();
  }

  // Runs `write` inside the next group commit (see AppendTurn) and returns its
  // outcome, or the batch's failure. `changed(outcome)`: whether the write
  // must be kept (default: the outcome is OK); otherwise its savepoint is
  // rolled back.
  template <typename R>
  R InGroupCommit(
      std::string_view what, const std::function<R()>& write,
      const std::function<bool(const R&)>& changed = [](const R& r) { return r.ok(); }) {
    R out = Status::Internal(std::string(what) + ": not written");
    PendingWrite me;
    me.write = [&] {
      out = write();
      return changed(out);
    };
    if (Status batch = RunGroupCommit(&me, what); !batch.ok()) return batch;
    return out;
  }

  // Queues `me`, then either finds it written by another caller's commit or
  // writes the whole queue (see AppendTurn). Returns the batch's status: OK
  // when its transaction committed (or had nothing to commit); then each
  // write's own outcome is what its `write` recorded.
  Status RunGroupCommit(PendingWrite* me, std::string_view what) {
    {
      MutexLock q(&queue_mu_);
      queue_.push_back(me);
    }
    std::vector<PendingWrite*> finished;
    Status status = Status::Ok();
    {
      MutexLock lock(&mu_);
      {
        MutexLock q(&queue_mu_);
        if (me->done) return me->batch_status;
      }
      status = WriteQueuedLocked(what, &finished);
    }
    HandOver(finished);
    return status;
  }

  // Asynchronous writes that a synchronous caller's batch wrote go to the
  // commit thread to be answered: `done` callbacks run there only, never on
  // a caller's thread, which may hold locks of its own that they take.
  void HandOver(const std::vector<PendingWrite*>& finished) {
    if (finished.empty()) return;
    MutexLock q(&queue_mu_);
    answers_.insert(answers_.end(), finished.begin(), finished.end());
    queue_cv_.Signal();  // the thread exists: it was started by their queueing
  }

  // The commit thread (started by the first AppendTurnAsync): writes what is
  // queued, one batch at a time, until the store closes with the queue empty.
  void CommitLoop() {
    for (;;) {
      std::vector<PendingWrite*> finished;
      bool write = false;
      {
        MutexLock q(&queue_mu_);
        while (queue_.empty() && answers_.empty() && !closing_) queue_cv_.Wait(&queue_mu_);
        if (queue_.empty() && answers_.empty()) return;  // closing, nothing left
        finished.swap(answers_);
        write = !queue_.empty();
      }
      if (write) {
        MutexLock lock(&mu_);
        // Each write's outcome (the batch's failure included) goes to its
        // own caller through Complete.
        const Status batch = WriteQueuedLocked("commit thread", &finished);
        static_cast<void>(batch);
      }
      Complete(finished);
    }
  }

  // Writes every queued write in one transaction and one fsync, and marks
  // each done with the batch's status; the asynchronous ones of the batch
  // are added to `finished` for Complete (called without the locks).
  Status WriteQueuedLocked(std::string_view what, std::vector<PendingWrite*>* finished)
      REQUIRES(mu_) {
    std::vector<PendingWrite*> batch;
    {
      MutexLock q(&queue_mu_);
      batch.swap(queue_);
    }
    if (batch.empty()) return Status::Ok();
    Status batch_status = WriteLocked(what, [&]() REQUIRES(mu_) -> Status {
      Transaction tx(db_, what);
      SCREENER_RETURN_IF_ERROR(tx.Begin());
      bool any_written = false;
      for (PendingWrite* p : batch) {
        SCREENER_RETURN_IF_ERROR(Exec(db_, "SAVEPOINT write_one", what));
        const bool written = p->write();
        if (!written) SCREENER_RETURN_IF_ERROR(Exec(db_, "ROLLBACK TO write_one", what));
        SCREENER_RETURN_IF_ERROR(Exec(db_, "RELEASE write_one", what));
        any_written = any_written || written;
      }
      if (!any_written) return Status::Ok();  // nothing to make durable; rolls back
      return tx.Commit();
    });
    for (PendingWrite* p : batch)
      if (p->on_done) finished->push_back(p);
    MutexLock q(&queue_mu_);
    for (PendingWrite* p : batch) {
      // A failed transaction undoes the whole batch, and outcomes read
      // inside it (a duplicate of a turn inserted earlier in the batch) are
      // void too: every caller gets the failure and may retry.
      p->batch_status = batch_status;
      p->done = true;
    }
    return batch_status;
  }

  // Hands each asynchronous write its outcome, and frees it.
  static void Complete(const std::vector<PendingWrite*>& finished) {
    for (PendingWrite* p : finished) {
      p->on_done(p->batch_status);
      delete p;
    }
  }

  // One append inside the caller's transaction (see AppendTurn).
  Result<AppendOutcome> AppendOneLocked(const TurnRecord& turn, std::string_view kWhat)
      REQUIRES(mu_) {
    SCREENER_ASSIGN_OR_RETURN(std::optional<SessionRecord> session,
                              LoadSessionLocked(turn.session_id, kWhat));
    if (!session) return Status::NotFound("AppendTurn: no session " + turn.session_id);

    AppendOutcome out;
    int stored_turns = 0;
    {
      SCREENER_ASSIGN_OR_RETURN(Stmt s,
                                Prepare("SELECT count(*) FROM turns WHERE session_id = ?1", kWhat));
      s.Bind(1, turn.session_id);
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      stored_turns = row ? s.Int(0) : 0;
    }
    out.next_turn = stored_turns + 1;
    if (turn.turn <= stored_turns) {
      static const std::string kSql =
          std::string("SELECT ") + kTurnColumns + " FROM turns WHERE session_id = ?1 AND turn = ?2";
      SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare(kSql.c_str(), kWhat));
      s.Bind(1, turn.session_id);
      s.Bind(2, turn.turn);
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      if (!row) {
        return Status::Corruption("AppendTurn: session " + turn.session_id + " has " +
                                  std::to_string(stored_turns) + " turns but no turn " +
                                  std::to_string(turn.turn));
      }
      SCREENER_ASSIGN_OR_RETURN(out.stored, ReadTurn(s));
    }
    out.kind = ClassifyAppend(stored_turns, &out.stored, turn);
    if (out.kind != AppendOutcome::kInserted && out.kind != AppendOutcome::kOutOfOrder) {
      return out;  // nothing written; the transaction rolls back
    }
    if (session->status == "ended") {
      return Status::FailedPrecondition("AppendTurn: session " + turn.session_id + " has ended");
    }
    if (out.kind == AppendOutcome::kOutOfOrder) return out;
    if (turn.turn > session->max_turns + 1) {  // the greeting, then max_turns questions
      return Status::FailedPrecondition(
          "AppendTurn: session " + turn.session_id + " allows at most " +
          std::to_string(session->max_turns + 1) + " turns (the greeting and " +
          std::to_string(session->max_turns) + " questions)");
    }
    const std::int64_t now = Now();
    {
      SCREENER_ASSIGN_OR_RETURN(
          Stmt s, Prepare("INSERT INTO turns (session_id, turn, question_id, response_text, "
                          "response_vector, p_mci, p_nl, tau, bundle_id, created_at, "
                          "chosen_by, question_text) "
                          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
                          kWhat));
      s.Bind(1, turn.session_id);
      s.Bind(2, turn.turn);
      s.Bind(3, turn.question_id);
      s.Bind(4, turn.response_text);
      s.BindBlob(5, EncodeFloats(turn.response_vector));
      s.Bind(6, turn.p_mci);
      s.Bind(7, turn.p_nl);
      s.Bind(8, turn.tau);
      s.Bind(9, turn.bundle_id);
      s.Bind(10, now);
      s.Bind(11, turn.chosen_by);
      s.BindTextOrNull(12, turn.question_text);
      SCREENER_RETURN_IF_ERROR(s.Run());
    }
    {
      SCREENER_ASSIGN_OR_RETURN(
          Stmt s,
          Prepare("UPDATE sessions SET updated_at = max(updated_at, ?1) WHERE id = ?2", kWhat));
      s.Bind(1, now);
      s.Bind(2, turn.session_id);
      SCREENER_RETURN_IF_ERROR(s.Run());
    }
    out.kind = AppendOutcome::kInserted;
    out.stored = turn;
    out.stored.created_ms = now;
    out.next_turn = turn.turn + 1;
    return out;
  }

  Result<std::vector<TurnRecord>> GetTurns(std::string_view session_id) override {
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("GetTurns", /*write=*/false));
    static const std::string kSql =
        std::string("SELECT ") + kTurnColumns + " FROM turns WHERE session_id = ?1 ORDER BY turn";
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare(kSql.c_str(), "GetTurns"));
    s.Bind(1, session_id);
    std::vector<TurnRecord> out;
    while (true) {
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      if (!row) break;
      SCREENER_ASSIGN_OR_RETURN(TurnRecord t, ReadTurn(s));
      out.push_back(std::move(t));
    }
    return out;
  }

  // --- Audit log ------------------------------------------------------------

  Status Audit(std::optional<std::int64_t> token_id, std::string_view action,
               std::string_view session_id, std::string_view detail) override {
    // Joins the group commit of turns (see AppendTurn): the entry is durable
    // when this returns OK, usually in the same fsync as concurrent turns.
    return InGroupCommit<Status>("Audit", [&]() REQUIRES(mu_) {
      return AuditOneLocked(token_id, action, session_id, detail);
    });
  }

  // One audit entry inside the caller's transaction.
  Result<ParticipantDeletion> DeleteParticipant(std::string_view participant_ref,
                                                const SessionAudit& audit) override {
    constexpr std::string_view kWhat = "DeleteParticipant";
    if (participant_ref.empty()) {
      return Status::InvalidArgument("DeleteParticipant: participant_ref must not be empty");
    }
    MutexLock lock(&mu_);
    return WriteLocked(kWhat, [&]() REQUIRES(mu_) -> Result<ParticipantDeletion> {
      Transaction tx(db_, kWhat);
      SCREENER_RETURN_IF_ERROR(tx.Begin());
      SCREENER_ASSIGN_OR_RETURN(ParticipantDeletion d, DeleteSessionsLocked(participant_ref));
      const nlohmann::json detail = {
          {"sessions", d.session_ids}, {"turns", d.turns}, {"episodes", d.episodes}};
      SCREENER_RETURN_IF_ERROR(AuditOneLocked(audit.token_id, audit.action, "", detail.dump()));
      SCREENER_RETURN_IF_ERROR(tx.Commit());
      return d;
    });
  }

  // The deletions of DeleteParticipant, inside its transaction.
  Result<ParticipantDeletion> DeleteSessionsLocked(std::string_view participant_ref) REQUIRES(mu_) {
    constexpr std::string_view kWhat = "DeleteParticipant";
    ParticipantDeletion d;
    {
      SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("SELECT id FROM sessions WHERE participant_ref "
                                                "= ?1 ORDER BY created_at, id",
                                                kWhat));
      s.Bind(1, participant_ref);
      while (true) {
        SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
        if (!row) break;
        d.session_ids.push_back(s.Text(0));
      }
    }
    static const char* const kDeletes[] = {
        "DELETE FROM turns WHERE session_id IN (SELECT id FROM sessions WHERE participant_ref = "
        "?1)",
        "DELETE FROM episodes WHERE session_id IN "
        "(SELECT id FROM sessions WHERE participant_ref = ?1)",
        "DELETE FROM sessions WHERE participant_ref = ?1"};
    std::int64_t* counts[] = {&d.turns, &d.episodes, nullptr};
    for (int i = 0; i < 3; ++i) {
      SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare(kDeletes[i], kWhat));
      s.Bind(1, participant_ref);
      SCREENER_RETURN_IF_ERROR(s.Run());
      if (counts[i] != nullptr) *counts[i] = sqlite3_changes(db_);
    }
    return d;
  }

  Status AuditOneLocked(std::optional<std::int64_t> token_id, std::string_view action,
                        std::string_view session_id, std::string_view detail) REQUIRES(mu_) {
    constexpr std::string_view kWhat = "Audit";
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("INSERT INTO audit_log (at, token_id, action, "
                                              "session_id, detail) VALUES (?1, ?2, ?3, ?4, ?5)",
                                              kWhat));
    s.Bind(1, Now());
    s.Bind(2, token_id);
    s.Bind(3, action);
    s.BindTextOrNull(4, session_id);
    s.Bind(5, detail);
    return s.Run();
  }

  Result<std::vector<AuditRecord>> AuditLog(int limit) override {
    SCREENER_RETURN_IF_ERROR(CheckLimit(limit, "AuditLog"));
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked("AuditLog", /*write=*/false));
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("SELECT id, at, token_id, action, session_id, "
                                              "detail FROM audit_log ORDER BY id DESC LIMIT ?1",
                                              "AuditLog"));
    s.Bind(1, limit);
    std::vector<AuditRecord> out;
    while (true) {
      SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
      if (!row) break;
      AuditRecord r;
      r.id = s.Int64(0);
      r.at_ms = s.Int64(1);
      if (!s.IsNull(2)) r.token_id = s.Int64(2);
      r.action = s.Text(3);
      r.session_id = s.Text(4);
      r.detail = s.Text(5);
      out.push_back(std::move(r));
    }
    return out;
  }

  // --- Health ---------------------------------------------------------------

  Status IntegrityCheck() override {
    constexpr std::string_view kWhat = "IntegrityCheck";
    MutexLock lock(&mu_);
    SCREENER_RETURN_IF_ERROR(ConnectLocked(kWhat, /*write=*/false));
    std::string report;
    {
      SCREENER_ASSIGN_OR_RETURN(Stmt s, PrepareOnce(db_, "PRAGMA integrity_check", kWhat));
      while (true) {
        SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
        if (!row) break;
        std::string line = s.Text(0);
        if (line == "ok") continue;
        if (!report.empty()) report += "; ";
        report += line;
      }
    }
    {
      SCREENER_ASSIGN_OR_RETURN(Stmt s, PrepareOnce(db_, "PRAGMA foreign_key_check", kWhat));
      while (true) {
        SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
        if (!row) break;
        if (!report.empty()) report += "; ";
        report +=
            "foreign key violation: " + s.Text(0) + " rowid " + s.Text(1) + " -> " + s.Text(2);
      }
    }
    if (!report.empty()) return Status::Corruption("IntegrityCheck: " + path_ + ": " + report);
    return Status::Ok();
  }

  Status ProbeWritable() override {
    constexpr std::string_view kWhat = "ProbeWritable";
    MutexLock lock(&mu_);
    return WriteLocked(kWhat, [&]() REQUIRES(mu_) -> Status {
      SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare("INSERT INTO write_probe (id, at) VALUES (1, ?1) "
                                                "ON CONFLICT (id) DO UPDATE SET at = excluded.at",
                                                kWhat));
      s.Bind(1, Now());
      return s.Run();
    });
  }

 private:
  std::int64_t Now() const { return options_.clock_ms ? options_.clock_ms() : SystemClockMs(); }

  // A cached prepared statement for `sql` (a string that lives as long as the
  // program: a literal or a function-static).
  Result<Stmt> Prepare(const char* sql, std::string_view what) REQUIRES(mu_) {
    auto it = cache_.find(sql);
    if (it == cache_.end()) {
      sqlite3_stmt* stmt = nullptr;
      int rc = sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
      if (rc != SQLITE_OK) return SqliteStatus(db_, rc, what);
      it = cache_.emplace(sql, stmt).first;
    }
    return Stmt(db_, it->second, /*owned=*/false, what);
  }

  Result<std::optional<SessionRecord>> LoadSessionLocked(std::string_view id, std::string_view what)
      REQUIRES(mu_) {
    static const std::string kSql =
        std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = ?1";
    SCREENER_ASSIGN_OR_RETURN(Stmt s, Prepare(kSql.c_str(), what));
    s.Bind(1, id);
    SCREENER_ASSIGN_OR_RETURN(bool row, s.Step());
    if (!row) return std::optional<SessionRecord>();
    return std::optional<SessionRecord>(ReadSession(s));
  }

  // Runs the body of a write operation `what` (mu_ held) on a writable
  // connection. After a transient failure (kUnavailable) the next write
  // reopens the connection first: files SQLite opened read-only (the -wal and
  // -shm it created while the database was read-only, a file on a file system
  // remounted read-only) stay so for the life of a connection.
  template <typename Body>
  std::invoke_result_t<Body&> WriteLocked(std::string_view what, Body&& body) REQUIRES(mu_) {
    SCREENER_RETURN_IF_ERROR(ConnectLocked(what, /*write=*/true));
    auto result = body();
    if (CodeOf(result) == StatusCode::kUnavailable) reopen_before_write_ = true;
    return result;
  }

  // Makes db_ a usable connection for an operation named `what` (a write when
  // `write`). A connection opened while the file or its file system was
  // read-only stays read-only, so before a write such a connection is closed
  // and the file reopened; closing first matters, because SQLite shares the
  // WAL index (-shm) among a process's connections to a file, and a read-only
  // one would keep the new connection read-only too. When reopening fails the
  // store has no connection, and every call retries until one succeeds.
  Status ConnectLocked(std::string_view what, bool write) REQUIRES(mu_) {
    if (db_ != nullptr &&
        (!write || (!reopen_before_write_ && sqlite3_db_readonly(db_, "main") != 1))) {
      return Status::Ok();
    }
    CloseLocked();
    reopen_before_write_ = false;
    // create = false: a file deleted meanwhile is not silently replaced by an empty one.
    Result<sqlite3*> fresh = OpenConnection(path_, options_, /*create=*/false, Now());
    if (!fresh.ok()) return fresh.status().WithContext(std::string(what) + ": reopening");
    db_ = *fresh;
    if (checkpointer_) checkpointer_->InstallWalHook(db_);
    if (write && sqlite3_db_readonly(db_, "main") == 1) {
      return Status::Unavailable(std::string(what) + ": database " + path_ +
                                 " is read-only (file or file system not writable)");
    }
    return Status::Ok();
  }

  void CloseLocked() REQUIRES(mu_) {
    for (auto& [sql, stmt] : cache_) sqlite3_finalize(stmt);
    cache_.clear();
    if (db_ != nullptr) sqlite3_close(db_);
    db_ = nullptr;
  }

  const std::string path_;
  const StoreOptions options_;
  Mutex mu_;
  // Writes waiting for the next group commit (see AppendTurn): a turn, or
  // an audit entry when `turn` is null.
  // One queued write of the group commit. `write` runs inside the batch's
  // transaction, under its own savepoint, on whichever thread commits the
  // batch; it records its outcome in its caller's variables and returns
  // whether it changed anything (false: its savepoint is rolled back).
  // An asynchronous write (AppendTurnAsync) is owned by the queue and
  // has `on_done`, called with the batch's status once the batch is
  // written; a synchronous one lives on its caller's stack.
  struct PendingWrite {
    std::function<bool()> write;
    std::function<void(const Status&)> on_done;
    // Written under the queue's mutex; read by their owner after `done`.
    // (Not GUARDED_BY: the analysis cannot name another object's mutex.)
    Status batch_status = Status::Ok();
    bool done = false;
  };
  Mutex queue_mu_;
  std::vector<PendingWrite*> queue_ GUARDED_BY(queue_mu_);
  // Asynchronous writes already written by a synchronous caller's batch,
  // for the commit thread to answer (HandOver).
  std::vector<PendingWrite*> answers_ GUARDED_BY(queue_mu_);
  CondVar queue_cv_;  // signalled when a write or answer is queued, and at close
  bool closing_ GUARDED_BY(queue_mu_) = false;
  std::thread committer_ GUARDED_BY(queue_mu_);  // see CommitLoop
  // Null only while the store closes; outlives every hook installed on db_
  // (reset after the commit thread has joined, before db_ closes).
  std::unique_ptr<WalCheckpointer> checkpointer_;
  sqlite3* db_ GUARDED_BY(mu_);  // null after a failed reopen (see ConnectLocked)
  bool reopen_before_write_ GUARDED_BY(mu_) = false;  // see WriteLocked
  // Keyed by SQL address.
  std::unordered_map<const char*, sqlite3_stmt*> cache_ GUARDED_BY(mu_);
};

}  // namespace

AppendOutcome::Kind ClassifyAppend(int stored_turns, const TurnRecord* stored,
                                   const TurnRecord& turn) {
  if (turn.turn <= stored_turns) {
    const bool same =
        stored->question_id == turn.question_id && stored->response_text == turn.response_text &&
        stored->chosen_by == turn.chosen_by && stored->question_text == turn.question_text;
    return same ? AppendOutcome::kDuplicate : AppendOutcome::kConflict;
  }
  return turn.turn == stored_turns + 1 ? AppendOutcome::kInserted : AppendOutcome::kOutOfOrder;
}

Result<std::unique_ptr<Store>> Store::Open(const std::string& path, const StoreOptions& options) {
  const std::int64_t now = options.clock_ms ? options.clock_ms() : SystemClockMs();
  SCREENER_ASSIGN_OR_RETURN(sqlite3 * db, OpenConnection(path, options, /*create=*/true, now));
  return std::unique_ptr<Store>(std::make_unique<SqliteStore>(path, options, db));
}

}  // namespace screener
