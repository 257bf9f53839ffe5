// Tests of the SQLite store on real database files: migrations, schema
// constraints, every operation, and failures (locked, read-only, full file,
// corrupt file, SIGKILL mid-write).
#include "server/store/store.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pwd.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "common/hash.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using screener::testing::SourcePath;
using screener::testing::TempDir;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A direct connection to the file, to look at and tamper with it behind the
// store's back.
class RawDb {
 public:
  explicit RawDb(const std::string& path) {
    EXPECT_EQ(sqlite3_open(path.c_str(), &db_), SQLITE_OK);
    sqlite3_extended_result_codes(db_, 1);
    Exec("PRAGMA foreign_keys = ON");
  }
  ~RawDb() { sqlite3_close(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  // The (extended) result code of running `sql`.
  int Exec(const std::string& sql) {
    int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
    return rc == SQLITE_OK ? rc : sqlite3_extended_errcode(db_);
  }
  std::string Error() const { return sqlite3_errmsg(db_); }
  // The first column of the first row as text ("" when there is none).
  std::string Query(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << Error();
    std::string out;
    if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    }
    sqlite3_finalize(stmt);
    return out;
  }
  std::string QueryBlob(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << Error();
    std::string out;
    if (sqlite3_step(stmt) == SQLITE_ROW) {
      out.assign(static_cast<const char*>(sqlite3_column_blob(stmt, 0)),
                 sqlite3_column_bytes(stmt, 0));
    }
    sqlite3_finalize(stmt);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

struct FakeClock {
  std::atomic<std::int64_t> now{1'700'000'000'000};
};

StoreOptions OptionsWith(FakeClock* clock) {
  StoreOptions o;
  o.clock_ms = [clock] { return clock->now.load(); };
  return o;
}

std::unique_ptr<Store> MustOpen(const std::string& path, const StoreOptions& options = {}) {
  Result<std::unique_ptr<Store>> r = Store::Open(path, options);
  if (!r.ok()) {
    ADD_FAILURE() << "Store::Open(" << path << "): " << r.status().ToString();
    return nullptr;
  }
  return std::move(r).value();
}

SessionRecord MakeSession(std::string id, std::int64_t token_id, int max_turns = 10) {
  SessionRecord s;
  s.id = std::move(id);
  s.token_id = token_id;
  s.participant_ref = "P-0042";
  s.mode = "simulated";
  s.simulator = "lstm-v1";
  s.max_turns = max_turns;
  s.bundle_id = "bundle-2024-01";
  return s;
}

TurnRecord MakeTurn(std::string session_id, int turn) {
  TurnRecord t;
  t.session_id = std::move(session_id);
  t.turn = turn;
  t.question_id = "q" + std::to_string(turn);
  t.response_text = "answer " + std::to_string(turn);
  t.response_vector = {0.25f * static_cast<float>(turn), -1.5f, 3.0f};
  t.p_mci = 0.3;
  t.p_nl = 0.7;
  t.tau = turn % 3;
  t.bundle_id = "bundle-2024-01";
  return t;
}

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("screener.db");
    store_ = MustOpen(path_, OptionsWith(&clock_));
    ASSERT_NE(store_, nullptr);
  }

  std::int64_t NewToken(std::string_view role = "clinician") {
    Result<std::string> plaintext = store_->CreateToken(role, "test token");
    EXPECT_TRUE(plaintext.ok()) << plaintext.status().ToString();
    Result<std::optional<TokenRecord>> found = store_->FindToken(*plaintext);
    EXPECT_TRUE(found.ok() && found->has_value());
    return (*found)->id;
  }

  // A session with `n` turns appended.
  void NewSessionWithTurns(const std::string& id, std::int64_t token_id, int n,
                           int max_turns = 10) {
    ASSERT_TRUE(store_->CreateSession(MakeSession(id, token_id, max_turns)).ok());
    for (int i = 1; i <= n; ++i) {
      Result<AppendOutcome> r = store_->AppendTurn(MakeTurn(id, i));
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      ASSERT_EQ(r->kind, AppendOutcome::kInserted);
    }
  }

  TempDir dir_;
  std::string path_;
  FakeClock clock_;
  std::unique_ptr<Store> store_;
};

// --- Migrations ---------------------------------------------------------------

TEST(StoreMigrationsTest, CompiledMigrationsMatchTheSourceFiles) {
  std::span<const Migration> migrations = CompiledMigrations();
  ASSERT_FALSE(migrations.empty());
  for (std::size_t i = 0; i < migrations.size(); ++i) {
    const Migration& m = migrations[i];
    EXPECT_EQ(m.version, static_cast<int>(i + 1));
    char prefix[8];
    std::snprintf(prefix, sizeof prefix, "%04d_", m.version);
    EXPECT_TRUE(m.name.starts_with(prefix)) << m.name;
    // Embedded byte for byte (the generator must not alter the SQL).
    EXPECT_EQ(m.sql, ReadBytes(SourcePath("schema/migrations/" + std::string(m.name)))) << m.name;
  }
}

TEST_F(StoreTest, OpenAppliesAllMigrationsAndRecordsThem) {
  const int latest = static_cast<int>(CompiledMigrations().size());
  Result<int> version = store_->SchemaVersion();
  ASSERT_TRUE(version.ok());
  EXPECT_EQ(*version, latest);
  RawDb raw(path_);
  EXPECT_EQ(raw.Query("PRAGMA user_version"), std::to_string(latest));
  EXPECT_EQ(raw.Query("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.Query("SELECT count(*) FROM schema_migrations"), std::to_string(latest));
  for (const Migration& m : CompiledMigrations()) {
    EXPECT_EQ(raw.Query("SELECT sql_sha256 FROM schema_migrations WHERE version = " +
                        std::to_string(m.version)),
              Sha256Hex(m.sql));
  }
  for (const char* table : {"tokens", "sessions", "turns", "episodes", "audit_log"}) {
    EXPECT_EQ(
        raw.Query(std::string("SELECT count(*) FROM sqlite_schema WHERE name = '") + table + "'"),
        "1")
        << table;
  }
}

TEST_F(StoreTest, ReopenDoesNotReapplyMigrations) {
  const std::int64_t first_open = clock_.now;
  Result<std::string> token = store_->CreateToken("admin", "ops");
  ASSERT_TRUE(token.ok());
  store_.reset();
  clock_.now += 60'000;
  store_ = MustOpen(path_, OptionsWith(&clock_));
  ASSERT_NE(store_, nullptr);
  RawDb raw(path_);
  EXPECT_EQ(raw.Query("SELECT count(*) FROM schema_migrations"),
            std::to_string(CompiledMigrations().size()));
  EXPECT_EQ(raw.Query("SELECT max(applied_at) FROM schema_migrations"), std::to_string(first_open));
  Result<std::optional<TokenRecord>> found = store_->FindToken(*token);
  ASSERT_TRUE(found.ok());
  EXPECT_TRUE(found->has_value());  // data survived: no table was re-created
}

TEST_F(StoreTest, RefusesDatabaseWithNewerSchema) {
  store_.reset();
  const int latest = static_cast<int>(CompiledMigrations().size());
  const int newer = latest + 5;
  {
    RawDb raw(path_);
    ASSERT_EQ(raw.Exec("PRAGMA user_version = " + std::to_string(newer)), SQLITE_OK);
  }
  Result<std::unique_ptr<Store>> r = Store::Open(path_, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find(std::to_string(newer)), std::string::npos)
      << r.status().message();
  EXPECT_NE(r.status().message().find("(" + std::to_string(latest) + ")"), std::string::npos)
      << r.status().message();
  RawDb raw(path_);  // and left untouched
  EXPECT_EQ(raw.Query("PRAGMA user_version"), std::to_string(newer));
}

TEST(StoreOpenTest, FileThatIsNotADatabaseIsCorruption) {
  TempDir dir;
  const std::string path = dir.File("junk.db");
  {
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 8192; ++i) out.put(static_cast<char>((i * 131 + 7) & 0xff));
  }
  Result<std::unique_ptr<Store>> r = Store::Open(path, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorruption) << r.status().ToString();
}

TEST(StoreOpenTest, MissingDirectoryIsUnavailable) {
  TempDir dir;
  Result<std::unique_ptr<Store>> r = Store::Open(dir.File("no/such/dir/screener.db"), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnavailable) << r.status().ToString();
}

// --- Schema constraints ---------------------------------------------------------

// The schema holds even for a client that bypasses the store.
TEST_F(StoreTest, SchemaRejectsInvalidRowsFromAnyClient) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s1", token, 1);
  RawDb raw(path_);
  const std::string t = std::to_string(token);
  const std::string kTurnInsert =
      "INSERT INTO turns (session_id, turn, question_id, response_text, response_vector, p_mci, "
      "p_nl, tau, bundle_id, created_at) VALUES ";
  const std::string good_session = "INSERT INTO sessions VALUES ('s2', " + t +
                                   ", 'p', 'live', NULL, 5, 'b', 'open', 1, 1, "
                                   "NULL, NULL)";
  struct Case {
    const char* name;
    std::string sql;
    int rc;
  };
  const Case cases[] = {
      {"bad role",
       "INSERT INTO tokens (token_sha256, role, label, created_at) VALUES (printf('%064d', 1), "
       "'root', '', 1)",
       SQLITE_CONSTRAINT_CHECK},
      {"short hash",
       "INSERT INTO tokens (token_sha256, role, label, created_at) VALUES ('abc', 'admin', '', 1)",
       SQLITE_CONSTRAINT_CHECK},
      {"bad mode",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'batch', NULL, 5, 'b', 'open', 1, 1, NULL, NULL)",
       SQLITE_CONSTRAINT_CHECK},
      {"live with simulator",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'live', 'sim', 5, 'b', 'open', 1, 1, NULL, NULL)",
       SQLITE_CONSTRAINT_CHECK},
      {"simulated without simulator",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'simulated', NULL, 5, 'b', 'open', 1, 1, NULL, NULL)",
       SQLITE_CONSTRAINT_CHECK},
      {"bad status",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'live', NULL, 5, 'b', 'paused', 1, 1, NULL, NULL)",
       SQLITE_CONSTRAINT_CHECK},
      {"ended without time",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'live', NULL, 5, 'b', 'ended', 1, 1, NULL, 'done')",
       SQLITE_CONSTRAINT_CHECK},
      {"max_turns 0",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'live', NULL, 0, 'b', 'open', 1, 1, NULL, NULL)",
       SQLITE_CONSTRAINT_CHECK},
      {"unknown token",
       "INSERT INTO sessions VALUES ('s3', 999, 'p', 'live', NULL, 5, 'b', 'open', 1, 1, NULL, "
       "NULL)",
       SQLITE_CONSTRAINT_FOREIGNKEY},
      {"text in integer column (STRICT)",
       "INSERT INTO sessions VALUES ('s3', " + t +
           ", 'p', 'live', NULL, 'many', 'b', 'open', 1, 1, NULL, NULL)",
       SQLITE_CONSTRAINT_DATATYPE},
      {"turn 0", kTurnInsert + "('s1', 0, 'q', 'r', x'', 0.5, 0.5, 0, 'b', 1)",
       SQLITE_CONSTRAINT_CHECK},
      {"vector not float32", kTurnInsert + "('s1', 2, 'q', 'r', x'010203', 0.5, 0.5, 0, 'b', 1)",
       SQLITE_CONSTRAINT_CHECK},
      {"p out of range", kTurnInsert + "('s1', 2, 'q', 'r', x'', 1.5, 0.5, 0, 'b', 1)",
       SQLITE_CONSTRAINT_CHECK},
      {"turn of unknown session", kTurnInsert + "('nope', 1, 'q', 'r', x'', 0.5, 0.5, 0, 'b', 1)",
       SQLITE_CONSTRAINT_FOREIGNKEY},
      {"duplicate turn", kTurnInsert + "('s1', 1, 'q', 'r', x'', 0.5, 0.5, 0, 'b', 1)",
       SQLITE_CONSTRAINT_PRIMARYKEY},
      {"unknown chooser",
       "INSERT INTO turns (session_id, turn, question_id, response_text, response_vector, p_mci, "
       "p_nl, tau, bundle_id, created_at, chosen_by) VALUES ('s1', 2, 'q', 'r', x'', 0.5, 0.5, 0, "
       "'b', 1, 'nurse')",
       SQLITE_CONSTRAINT_CHECK},
      {"empty asked text",
       "INSERT INTO turns (session_id, turn, question_id, response_text, response_vector, p_mci, "
       "p_nl, tau, bundle_id, created_at, question_text) VALUES ('s1', 2, 'q', 'r', x'', 0.5, 0.5, "
       "0, 'b', 1, '')",
       SQLITE_CONSTRAINT_CHECK},
      {"turns immutable", "UPDATE turns SET response_text = 'edited'", SQLITE_CONSTRAINT_TRIGGER},
      {"invalid episode json", "INSERT INTO episodes VALUES ('s1', 'b', '{\"a\":', 1)",
       SQLITE_CONSTRAINT_CHECK},
      {"empty audit action", "INSERT INTO audit_log (at, action, detail) VALUES (1, '', '')",
       SQLITE_CONSTRAINT_CHECK},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(raw.Exec(c.sql), c.rc) << c.name << ": " << raw.Error();
  }
  ASSERT_EQ(raw.Exec(good_session), SQLITE_OK) << raw.Error();  // the template itself is valid
  ASSERT_EQ(raw.Exec("INSERT INTO audit_log (at, action, detail) VALUES (1, 'x', '')"), SQLITE_OK);
  EXPECT_EQ(raw.Exec("UPDATE audit_log SET detail = 'edited'"), SQLITE_CONSTRAINT_TRIGGER);
  EXPECT_EQ(raw.Exec("DELETE FROM audit_log"), SQLITE_CONSTRAINT_TRIGGER);
}

TEST_F(StoreTest, CreateTokenRejectsBadRole) {
  Result<std::string> r = store_->CreateToken("root", "x");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("role"), std::string::npos) << r.status().message();
  EXPECT_EQ(store_->CreateToken("admin", std::string(201, 'x')).status().code(),
            StatusCode::kInvalidArgument);
  Result<std::vector<TokenRecord>> all = store_->ListTokens();
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->empty());
}

TEST_F(StoreTest, CreateSessionRejectsInvalidFields) {
  const std::int64_t token = NewToken();
  auto code = [&](const SessionRecord& s) { return store_->CreateSession(s).code(); };
  SessionRecord bad_mode = MakeSession("a", token);
  bad_mode.mode = "batch";
  EXPECT_EQ(code(bad_mode), StatusCode::kInvalidArgument);
  SessionRecord live_with_sim = MakeSession("a", token);
  live_with_sim.mode = "live";
  EXPECT_EQ(code(live_with_sim), StatusCode::kInvalidArgument);
  SessionRecord sim_without = MakeSession("a", token);
  sim_without.simulator = "";
  EXPECT_EQ(code(sim_without), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(MakeSession("a", token, /*max_turns=*/0)), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(MakeSession("", token)), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(MakeSession(std::string(129, 'x'), token)), StatusCode::kInvalidArgument);
  SessionRecord no_bundle = MakeSession("a", token);
  no_bundle.bundle_id = "";
  EXPECT_EQ(code(no_bundle), StatusCode::kInvalidArgument);
  Status unknown_token = store_->CreateSession(MakeSession("a", token + 100));
  EXPECT_EQ(unknown_token.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unknown_token.message().find("no token"), std::string::npos);
  Result<std::optional<SessionRecord>> got = store_->GetSession("a");
  ASSERT_TRUE(got.ok());
  EXPECT_FALSE(got->has_value());
}

// --- Tokens ---------------------------------------------------------------------

TEST_F(StoreTest, TokenCreateFindRevoke) {
  Result<std::string> plaintext = store_->CreateToken("clinician", "Dr. Example, ward 3");
  ASSERT_TRUE(plaintext.ok()) << plaintext.status().ToString();
  EXPECT_TRUE(plaintext->starts_with(kTokenPrefix));
  EXPECT_EQ(plaintext->size(), kTokenPrefix.size() + 43);
  EXPECT_EQ(
      plaintext->find_first_not_of(
          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_", kTokenPrefix.size()),
      std::string::npos);

  Result<std::optional<TokenRecord>> found = store_->FindToken(*plaintext);
  ASSERT_TRUE(found.ok());
  ASSERT_TRUE(found->has_value());
  EXPECT_EQ((*found)->role, "clinician");
  EXPECT_EQ((*found)->label, "Dr. Example, ward 3");
  EXPECT_EQ((*found)->created_ms, clock_.now);
  EXPECT_FALSE((*found)->revoked);

  // Wrong, truncated, or foreign strings find nothing.
  std::string wrong = *plaintext;
  wrong.back() = wrong.back() == 'A' ? 'B' : 'A';
  for (const std::string& s :
       {wrong, plaintext->substr(0, 20), std::string(""), std::string("Bearer ") + *plaintext}) {
    Result<std::optional<TokenRecord>> none = store_->FindToken(s);
    ASSERT_TRUE(none.ok());
    EXPECT_FALSE(none->has_value()) << s;
  }

  const std::int64_t id = (*found)->id;
  clock_.now += 5000;
  ASSERT_TRUE(store_->RevokeToken(id).ok());
  Result<std::optional<TokenRecord>> revoked = store_->FindToken(*plaintext);
  ASSERT_TRUE(revoked.ok());
  EXPECT_FALSE(revoked->has_value());
  clock_.now += 5000;
  EXPECT_TRUE(store_->RevokeToken(id).ok());  // idempotent, keeps the first time
  EXPECT_EQ(store_->RevokeToken(id + 1).code(), StatusCode::kNotFound);

  Result<std::string> second = store_->CreateToken("admin", "ops");
  ASSERT_TRUE(second.ok());
  Result<std::vector<TokenRecord>> all = store_->ListTokens();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].id, id);
  EXPECT_TRUE((*all)[0].revoked);
  EXPECT_EQ((*all)[0].revoked_ms, clock_.now - 5000);
  EXPECT_EQ((*all)[1].role, "admin");
  EXPECT_FALSE((*all)[1].revoked);
  EXPECT_GT((*all)[1].id, id);
}

TEST_F(StoreTest, TokensAreDistinct) {
  std::set<std::string> seen;
  for (int i = 0; i < 50; ++i) {
    Result<std::string> t = store_->CreateToken("clinician", "t");
    ASSERT_TRUE(t.ok());
    EXPECT_TRUE(seen.insert(*t).second);
  }
}

TEST_F(StoreTest, TokenPlaintextIsNotStoredInTheFile) {
  std::vector<std::string> tokens;
  for (int i = 0; i < 3; ++i) {
    Result<std::string> t = store_->CreateToken(i == 0 ? "admin" : "clinician", "t");
    ASSERT_TRUE(t.ok());
    tokens.push_back(*t);
  }
  auto all_bytes = [&] {
    return ReadBytes(path_) + ReadBytes(path_ + "-wal") + ReadBytes(path_ + "-shm");
  };
  auto check = [&](const std::string& bytes, const char* when) {
    for (const std::string& t : tokens) {
      const std::string secret = t.substr(kTokenPrefix.size());
      EXPECT_EQ(bytes.find(secret.substr(0, 16)), std::string::npos) << when;
      EXPECT_NE(bytes.find(Sha256Hex(t)), std::string::npos) << when << ": hash not found";
    }
  };
  check(all_bytes(), "while open (WAL)");
  store_.reset();  // checkpoints the WAL into the main file
  check(all_bytes(), "after close");
}

// --- Sessions -------------------------------------------------------------------

TEST_F(StoreTest, CreateAndGetSession) {
  const std::int64_t token = NewToken();
  SessionRecord in = MakeSession("sess-1", token, 8);
  in.status = "ended";  // ignored: the store sets status and times
  in.created_ms = 1;
  ASSERT_TRUE(store_->CreateSession(in).ok());
  Result<std::optional<SessionRecord>> got = store_->GetSession("sess-1");
  ASSERT_TRUE(got.ok());
  ASSERT_TRUE(got->has_value());
  const SessionRecord& s = **got;
  EXPECT_EQ(s.id, "sess-1");
  EXPECT_EQ(s.token_id, token);
  EXPECT_EQ(s.participant_ref, "P-0042");
  EXPECT_EQ(s.mode, "simulated");
  EXPECT_EQ(s.simulator, "lstm-v1");
  EXPECT_EQ(s.max_turns, 8);
  EXPECT_EQ(s.bundle_id, "bundle-2024-01");
  EXPECT_EQ(s.status, "open");
  EXPECT_EQ(s.created_ms, clock_.now);
  EXPECT_EQ(s.updated_ms, clock_.now);
  EXPECT_EQ(s.ended_ms, 0);
  EXPECT_EQ(s.end_reason, "");

  SessionRecord live = MakeSession("sess-live", token);
  live.mode = "live";
  live.simulator = "";
  ASSERT_TRUE(store_->CreateSession(live).ok());
  Result<std::optional<SessionRecord>> got_live = store_->GetSession("sess-live");
  ASSERT_TRUE(got_live.ok() && got_live->has_value());
  EXPECT_EQ((*got_live)->simulator, "");

  Result<std::optional<SessionRecord>> missing = store_->GetSession("nope");
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(missing->has_value());
}

TEST_F(StoreTest, CreateSessionWithDuplicateIdIsAlreadyExists) {
  const std::int64_t token = NewToken();
  ASSERT_TRUE(store_->CreateSession(MakeSession("dup", token)).ok());
  Status s = store_->CreateSession(MakeSession("dup", token));
  EXPECT_EQ(s.code(), StatusCode::kAlreadyExists) << s.ToString();
}

TEST_F(StoreTest, ListSessionsPaginatesInCreationOrderAndFiltersByToken) {
  const std::int64_t a = NewToken();
  const std::int64_t b = NewToken();
  // (time, id, token); equal times are ordered by id, not by insertion.
  struct Spec {
    std::int64_t at;
    const char* id;
    std::int64_t token;
  };
  const Spec specs[] = {{100, "m", a}, {100, "c", b}, {100, "k", a}, {200, "z", a},
                        {300, "b", b}, {300, "a", a}, {400, "y", a}};
  for (const Spec& s : specs) {
    clock_.now = s.at;
    ASSERT_TRUE(store_->CreateSession(MakeSession(s.id, s.token)).ok());
  }
  const std::vector<std::string> all_order = {"c", "k", "m", "z", "a", "b", "y"};
  const std::vector<std::string> a_order = {"k", "m", "z", "a", "y"};

  auto walk = [&](std::optional<std::int64_t> token, int limit) {
    std::vector<std::string> ids;
    std::string cursor;
    for (int page = 0; page < 20; ++page) {
      Result<SessionPage> p = store_->ListSessions(token, limit, cursor);
      EXPECT_TRUE(p.ok()) << p.status().ToString();
      if (!p.ok()) break;
      EXPECT_LE(p->items.size(), static_cast<std::size_t>(limit));
      for (const SessionRecord& s : p->items) ids.push_back(s.id);
      if (p->next_cursor.empty()) break;
      EXPECT_EQ(p->next_cursor, p->items.back().id);
      cursor = p->next_cursor;
    }
    return ids;
  };
  for (int limit : {1, 2, 3, 7, 100}) {
    EXPECT_EQ(walk(std::nullopt, limit), all_order) << "limit " << limit;
    EXPECT_EQ(walk(a, limit), a_order) << "limit " << limit;
  }
  // A full last page says there is nothing more (no empty extra page).
  Result<SessionPage> exact = store_->ListSessions(a, 5, "");
  ASSERT_TRUE(exact.ok());
  EXPECT_EQ(exact->items.size(), 5u);
  EXPECT_EQ(exact->next_cursor, "");
  Result<SessionPage> none = store_->ListSessions(b + 1, 10, "");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->items.empty());

  EXPECT_EQ(store_->ListSessions(std::nullopt, 0, "").status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->ListSessions(std::nullopt, kStoreMaxPageSize + 1, "").status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->ListSessions(std::nullopt, 10, "unknown").status().code(),
            StatusCode::kInvalidArgument);
  // Another token's session is not a cursor into this token's listing.
  EXPECT_EQ(store_->ListSessions(a, 10, "c").status().code(), StatusCode::kInvalidArgument);
}

TEST_F(StoreTest, OpenSessionsListsOnlyOpenOnes) {
  const std::int64_t token = NewToken();
  for (const char* id : {"s1", "s2", "s3"}) {
    clock_.now += 10;
    ASSERT_TRUE(store_->CreateSession(MakeSession(id, token)).ok());
  }
  ASSERT_TRUE(store_->EndSession("s2", "completed", "{}", "bundle-2024-01").ok());
  Result<std::vector<SessionRecord>> open = store_->OpenSessions();
  ASSERT_TRUE(open.ok());
  ASSERT_EQ(open->size(), 2u);
  EXPECT_EQ((*open)[0].id, "s1");
  EXPECT_EQ((*open)[1].id, "s3");
}

// --- Turns ----------------------------------------------------------------------

TEST_F(StoreTest, AppendTurnInsertsInOrderAndBumpsUpdated) {
  const std::int64_t token = NewToken();
  ASSERT_TRUE(store_->CreateSession(MakeSession("s", token)).ok());
  for (int i = 1; i <= 3; ++i) {
    clock_.now += 1000;
    Result<AppendOutcome> r = store_->AppendTurn(MakeTurn("s", i));
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->kind, AppendOutcome::kInserted);
    EXPECT_EQ(r->next_turn, i + 1);
    EXPECT_EQ(r->stored.created_ms, clock_.now);
    EXPECT_EQ(r->stored.question_id, "q" + std::to_string(i));
  }
  Result<std::optional<SessionRecord>> s = store_->GetSession("s");
  ASSERT_TRUE(s.ok() && s->has_value());
  EXPECT_EQ((*s)->updated_ms, clock_.now);
  EXPECT_LT((*s)->created_ms, (*s)->updated_ms);

  Result<std::vector<TurnRecord>> turns = store_->GetTurns("s");
  ASSERT_TRUE(turns.ok());
  ASSERT_EQ(turns->size(), 3u);
  for (int i = 1; i <= 3; ++i) {
    const TurnRecord& t = (*turns)[i - 1];
    const TurnRecord want = MakeTurn("s", i);
    EXPECT_EQ(t.session_id, "s");
    EXPECT_EQ(t.turn, i);
    EXPECT_EQ(t.question_id, want.question_id);
    EXPECT_EQ(t.response_text, want.response_text);
    EXPECT_EQ(t.response_vector, want.response_vector);
    EXPECT_EQ(t.p_mci, want.p_mci);
    EXPECT_EQ(t.p_nl, want.p_nl);
    EXPECT_EQ(t.tau, want.tau);
    EXPECT_EQ(t.bundle_id, want.bundle_id);
  }
  Result<std::vector<TurnRecord>> none = store_->GetTurns("unknown");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST_F(StoreTest, AppendTurnRetryIsDuplicateAndWritesNothing) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 2);
  const std::int64_t updated = (*store_->GetSession("s"))->updated_ms;
  clock_.now += 1000;
  TurnRecord retry = MakeTurn("s", 2);
  retry.p_mci = 0.9;  // recomputed scores do not matter: same question, same answer
  Result<AppendOutcome> r = store_->AppendTurn(retry);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->kind, AppendOutcome::kDuplicate);
  EXPECT_EQ(r->stored.p_mci, 0.3);  // the stored record, not the retry
  EXPECT_EQ(r->stored.response_text, "answer 2");
  EXPECT_EQ(r->next_turn, 3);
  EXPECT_EQ(store_->GetTurns("s")->size(), 2u);
  EXPECT_EQ((*store_->GetSession("s"))->updated_ms, updated);
}

TEST_F(StoreTest, AppendTurnWithDifferentContentIsConflict) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 2);
  TurnRecord other_text = MakeTurn("s", 1);
  other_text.response_text = "something else";
  Result<AppendOutcome> r = store_->AppendTurn(other_text);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kind, AppendOutcome::kConflict);
  EXPECT_EQ(r->stored.response_text, "answer 1");
  TurnRecord other_question = MakeTurn("s", 2);
  other_question.question_id = "q-other";
  r = store_->AppendTurn(other_question);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kind, AppendOutcome::kConflict);
  EXPECT_EQ(r->stored.question_id, "q2");
  Result<std::vector<TurnRecord>> turns = store_->GetTurns("s");
  ASSERT_TRUE(turns.ok());
  EXPECT_EQ((*turns)[0].response_text, "answer 1");
}

TEST_F(StoreTest, AppendTurnOutOfOrder) {
  const std::int64_t token = NewToken();
  ASSERT_TRUE(store_->CreateSession(MakeSession("s", token)).ok());
  Result<AppendOutcome> r = store_->AppendTurn(MakeTurn("s", 2));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kind, AppendOutcome::kOutOfOrder);
  EXPECT_EQ(r->next_turn, 1);
  ASSERT_TRUE(store_->AppendTurn(MakeTurn("s", 1)).ok());
  r = store_->AppendTurn(MakeTurn("s", 5));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kind, AppendOutcome::kOutOfOrder);
  EXPECT_EQ(r->next_turn, 2);
  EXPECT_EQ(store_->GetTurns("s")->size(), 1u);
}

TEST_F(StoreTest, AppendTurnErrors) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 3, /*max_turns=*/2);
  EXPECT_EQ(store_->AppendTurn(MakeTurn("nope", 1)).status().code(), StatusCode::kNotFound);
  // Past the greeting and max_turns questions.
  EXPECT_EQ(store_->AppendTurn(MakeTurn("s", 4)).status().code(), StatusCode::kFailedPrecondition);

  ASSERT_TRUE(store_->CreateSession(MakeSession("v", token)).ok());
  TurnRecord t = MakeTurn("v", 0);
  EXPECT_EQ(store_->AppendTurn(t).status().code(), StatusCode::kInvalidArgument);
  t = MakeTurn("v", 1);
  t.p_mci = 1.5;
  EXPECT_EQ(store_->AppendTurn(t).status().code(), StatusCode::kInvalidArgument);
  t.p_mci = std::nan("");
  EXPECT_EQ(store_->AppendTurn(t).status().code(), StatusCode::kInvalidArgument);
  t = MakeTurn("v", 1);
  t.p_nl = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(store_->AppendTurn(t).status().code(), StatusCode::kInvalidArgument);
  t = MakeTurn("v", 1);
  t.question_id = "";
  EXPECT_EQ(store_->AppendTurn(t).status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(store_->GetTurns("v")->empty());
  // Still usable after all those rolled-back transactions.
  Result<AppendOutcome> ok = store_->AppendTurn(MakeTurn("v", 1));
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_EQ(ok->kind, AppendOutcome::kInserted);
}

TEST_F(StoreTest, AppendTurnToEndedSessionIsFailedPreconditionButRetryIsDuplicate) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 2);
  ASSERT_TRUE(store_->EndSession("s", "completed", "{}", "bundle-2024-01").ok());
  Status s = store_->AppendTurn(MakeTurn("s", 3)).status();
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition) << s.ToString();
  Result<AppendOutcome> retry = store_->AppendTurn(MakeTurn("s", 2));
  ASSERT_TRUE(retry.ok());
  EXPECT_EQ(retry->kind, AppendOutcome::kDuplicate);
}

// AppendTurnAsync, waiting for its `done`; `thread` (when non-null) gets
// the thread that called it.
Result<AppendOutcome> AppendAsync(Store& store, TurnRecord turn,
                                  std::thread::id* thread = nullptr) {
  std::promise<Result<AppendOutcome>> done;
  store.AppendTurnAsync(std::move(turn), [&](Result<AppendOutcome> r) {
    if (thread != nullptr) *thread = std::this_thread::get_id();
    done.set_value(std::move(r));
  });
  return done.get_future().get();
}

TEST_F(StoreTest, AsyncAppendsDecideAsAppendTurnDoesOnTheCommitThread) {
  const std::int64_t token = NewToken();
  ASSERT_TRUE(store_->CreateSession(MakeSession("s", token, /*max_turns=*/2)).ok());
  std::thread::id committer;
  Result<AppendOutcome> r = AppendAsync(*store_, MakeTurn("s", 1), &committer);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->kind, AppendOutcome::kInserted);
  EXPECT_NE(committer, std::this_thread::get_id());
  EXPECT_EQ(AppendAsync(*store_, MakeTurn("s", 1))->kind, AppendOutcome::kDuplicate);
  TurnRecord other = MakeTurn("s", 1);
  other.response_text = "something else";
  EXPECT_EQ(AppendAsync(*store_, other)->kind, AppendOutcome::kConflict);
  EXPECT_EQ(AppendAsync(*store_, MakeTurn("s", 3))->kind, AppendOutcome::kOutOfOrder);
  EXPECT_EQ(AppendAsync(*store_, MakeTurn("nope", 1)).status().code(), StatusCode::kNotFound);
  // Refused before any I/O: `done` runs on the caller's thread.
  std::thread::id caller;
  EXPECT_EQ(AppendAsync(*store_, MakeTurn("s", 0), &caller).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(caller, std::this_thread::get_id());
  ASSERT_TRUE(AppendAsync(*store_, MakeTurn("s", 2)).ok());
  ASSERT_TRUE(AppendAsync(*store_, MakeTurn("s", 3)).ok());
  EXPECT_EQ(AppendAsync(*store_, MakeTurn("s", 4)).status().code(),
            StatusCode::kFailedPrecondition);  // past max_turns
  ASSERT_EQ(store_->GetTurns("s")->size(), 3u);
  EXPECT_EQ((*store_->GetTurns("s"))[1].response_text, MakeTurn("s", 2).response_text);
}

TEST_F(StoreTest, AsyncSessionWritesDecideAsTheSynchronousOnes) {
  const std::int64_t token = NewToken();
  const auto wait = [](auto call) {
    std::promise<Status> done;
    call([&done](Status s) { done.set_value(std::move(s)); });
    return done.get_future().get();
  };
  const SessionAudit audit{token, "session.create", "live"};
  EXPECT_TRUE(wait([&](Store::WriteDone d) {
                store_->CreateSessionAsync(MakeSession("s", token), audit, std::move(d));
              }).ok());
  EXPECT_EQ(wait([&](Store::WriteDone d) {
              store_->CreateSessionAsync(MakeSession("s", token), audit, std::move(d));
            }).code(),
            StatusCode::kAlreadyExists);
  const auto end = [&](Store::WriteDone d) {
    store_->EndSessionAsync("s", "done", "{}", "b", SessionAudit{token, "session.end", ""},
                            std::move(d));
  };
  EXPECT_TRUE(wait(end).ok());
  EXPECT_EQ(wait(end).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ((*store_->GetSession("s"))->status, "ended");
  EXPECT_TRUE(store_->GetEpisode("s")->has_value());
  EXPECT_EQ(store_->AuditLog(10)->size(), 2u);  // one create, one end
}

TEST(StoreAsyncTest, EveryAsyncAnswerComesFromTheCommitThread) {
  TempDir dir;
  std::unique_ptr<Store> store = MustOpen(dir.File("screener.db"), {});
  ASSERT_NE(store, nullptr);
  Result<std::string> token = store->CreateToken("clinician", "t");
  ASSERT_TRUE(token.ok());
  const std::int64_t id = (*store->FindToken(*token))->id;
  constexpr int kTurns = 200;
  ASSERT_TRUE(store->CreateSession(MakeSession("s", id, kTurns)).ok());
  std::mutex mu;
  std::set<std::thread::id> answered_on;
  std::atomic<int> inserted{0};
  // Synchronous writes beside them lead batches that hold queued turns too.
  std::atomic<bool> queued{false};
  std::thread writer([&] {
    while (!queued) ASSERT_TRUE(store->Audit(id, "probe", "s", "").ok());
  });
  for (int n = 1; n <= kTurns; ++n) {
    store->AppendTurnAsync(MakeTurn("s", n), [&](const Result<AppendOutcome>& r) {
      std::lock_guard<std::mutex> lock(mu);
      answered_on.insert(std::this_thread::get_id());
      if (r.ok() && r->kind == AppendOutcome::kInserted) ++inserted;
    });
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  queued = true;
  writer.join();
  store.reset();  // answers everything queued
  EXPECT_EQ(inserted.load(), kTurns);
  EXPECT_EQ(answered_on.size(), 1u);
  EXPECT_EQ(answered_on.count(std::this_thread::get_id()), 0u);
  EXPECT_EQ(answered_on.count(writer.get_id()), 0u);
}

TEST(StoreAsyncTest, DestroyingTheStoreWritesWhatIsQueuedFirst) {
  TempDir dir;
  const std::string path = dir.File("screener.db");
  constexpr int kSessions = 8, kTurns = 10;
  std::atomic<int> inserted{0}, answered{0};
  {
    std::unique_ptr<Store> store = MustOpen(path, {});
    ASSERT_NE(store, nullptr);
    Result<std::string> token = store->CreateToken("clinician", "t");
    ASSERT_TRUE(token.ok());
    const std::int64_t id = (*store->FindToken(*token))->id;
    for (int s = 0; s < kSessions; ++s)
      ASSERT_TRUE(store->CreateSession(MakeSession("s" + std::to_string(s), id, kTurns)).ok());
    // Queued without waiting: each session's turns in order, the sessions
    // interleaved, so batches mix sessions.
    for (int n = 1; n <= kTurns; ++n)
      for (int s = 0; s < kSessions; ++s)
        store->AppendTurnAsync(MakeTurn("s" + std::to_string(s), n),
                               [&](const Result<AppendOutcome>& r) {
                                 ++answered;
                                 if (r.ok() && r->kind == AppendOutcome::kInserted) ++inserted;
                               });
  }  // the destructor writes the queue before it closes
  EXPECT_EQ(answered.load(), kSessions * kTurns);
  EXPECT_EQ(inserted.load(), kSessions * kTurns);
  std::unique_ptr<Store> reopened = MustOpen(path, {});
  ASSERT_NE(reopened, nullptr);
  for (int s = 0; s < kSessions; ++s)
    EXPECT_EQ(reopened->GetTurns("s" + std::to_string(s))->size(),
              static_cast<std::size_t>(kTurns));
  EXPECT_TRUE(reopened->IntegrityCheck().ok());
}

TEST_F(StoreTest, ResponseVectorRoundTripsBitExact) {
  const std::int64_t token = NewToken();
  ASSERT_TRUE(store_->CreateSession(MakeSession("s", token)).ok());
  TurnRecord t = MakeTurn("s", 1);
  t.response_vector = {
      1.0f / 3.0f,
      -0.0f,
      0.0f,
      std::numeric_limits<float>::denorm_min(),
      std::numeric_limits<float>::max(),
      std::numeric_limits<float>::lowest(),
      std::numeric_limits<float>::infinity(),
      -std::numeric_limits<float>::infinity(),
      std::bit_cast<float>(std::uint32_t{0x7fc12345}),  // NaN with a payload
      std::bit_cast<float>(std::uint32_t{0xff800001}),  // signalling NaN, sign set
  };
  ASSERT_TRUE(store_->AppendTurn(t).ok());
  TurnRecord empty = MakeTurn("s", 2);
  empty.response_vector.clear();
  ASSERT_TRUE(store_->AppendTurn(empty).ok());

  Result<std::vector<TurnRecord>> turns = store_->GetTurns("s");
  ASSERT_TRUE(turns.ok());
  ASSERT_EQ(turns->size(), 2u);
  const std::vector<float>& got = (*turns)[0].response_vector;
  ASSERT_EQ(got.size(), t.response_vector.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(got[i]),
              std::bit_cast<std::uint32_t>(t.response_vector[i]))
        << "element " << i;
  }
  EXPECT_TRUE((*turns)[1].response_vector.empty());

  // On disk: float32 little-endian, 4 bytes per element.
  RawDb raw(path_);
  const std::string blob = raw.QueryBlob("SELECT response_vector FROM turns WHERE turn = 1");
  ASSERT_EQ(blob.size(), 4 * t.response_vector.size());
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(1.0f / 3.0f);  // 0x3eaaaaab
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(static_cast<unsigned char>(blob[k]), (bits >> (8 * k)) & 0xff);
  }
  EXPECT_EQ(raw.Query("SELECT typeof(response_vector) FROM turns WHERE turn = 2"), "blob");
}

TEST_F(StoreTest, ClockGoingBackwardsDoesNotBreakWrites) {
  const std::int64_t token = NewToken();
  ASSERT_TRUE(store_->CreateSession(MakeSession("s", token)).ok());
  const std::int64_t created = clock_.now;
  clock_.now -= 3'600'000;  // NTP steps the clock back an hour
  ASSERT_TRUE(store_->AppendTurn(MakeTurn("s", 1)).ok());
  ASSERT_TRUE(store_->EndSession("s", "completed", "{}", "b").ok());
  Result<std::optional<SessionRecord>> s = store_->GetSession("s");
  ASSERT_TRUE(s.ok() && s->has_value());
  EXPECT_EQ((*s)->updated_ms, created);
  EXPECT_EQ((*s)->ended_ms, created);
}

// --- End of session -------------------------------------------------------------

TEST_F(StoreTest, EndSessionStoresEpisodeAtomically) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 2);
  Result<std::optional<EpisodeRecord>> before = store_->GetEpisode("s");
  ASSERT_TRUE(before.ok());
  EXPECT_FALSE(before->has_value());

  // Invalid input changes nothing: the session stays open.
  EXPECT_EQ(store_->EndSession("s", "completed", "{not json", "b").code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->EndSession("s", "", "{}", "b").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->EndSession("s", "completed", "{}", "").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*store_->GetSession("s"))->status, "open");
  EXPECT_FALSE(store_->GetEpisode("s")->has_value());

  clock_.now += 7000;
  const std::string episode = R"({"decision":"MCI","turns":2,"p_mci":0.81})";
  ASSERT_TRUE(store_->EndSession("s", "decision", episode, "bundle-2024-01").ok());
  Result<std::optional<SessionRecord>> s = store_->GetSession("s");
  ASSERT_TRUE(s.ok() && s->has_value());
  EXPECT_EQ((*s)->status, "ended");
  EXPECT_EQ((*s)->ended_ms, clock_.now);
  EXPECT_EQ((*s)->updated_ms, clock_.now);
  EXPECT_EQ((*s)->end_reason, "decision");
  Result<std::optional<EpisodeRecord>> e = store_->GetEpisode("s");
  ASSERT_TRUE(e.ok() && e->has_value());
  EXPECT_EQ((*e)->session_id, "s");
  EXPECT_EQ((*e)->episode_json, episode);
  EXPECT_EQ((*e)->bundle_id, "bundle-2024-01");
  EXPECT_EQ((*e)->created_ms, clock_.now);

  EXPECT_EQ(store_->EndSession("s", "again", "{}", "b").code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(store_->EndSession("nope", "x", "{}", "b").code(), StatusCode::kNotFound);
}

// --- Audit log ------------------------------------------------------------------

TEST_F(StoreTest, AuditLogIsNewestFirst) {
  const std::int64_t token = NewToken("admin");
  clock_.now = 1000;
  ASSERT_TRUE(store_->Audit(std::nullopt, "auth.failed", "", "bad token").ok());
  clock_.now = 2000;
  ASSERT_TRUE(store_->Audit(token, "session.create", "s-1", R"({"mode":"live"})").ok());
  clock_.now = 3000;
  ASSERT_TRUE(store_->Audit(token, "session.get", "missing", "").ok());

  Result<std::vector<AuditRecord>> log = store_->AuditLog(2);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[0].action, "session.get");
  EXPECT_EQ((*log)[0].session_id, "missing");  // need not exist
  EXPECT_EQ((*log)[0].at_ms, 3000);
  EXPECT_EQ((*log)[1].action, "session.create");
  EXPECT_EQ((*log)[1].token_id, token);
  EXPECT_EQ((*log)[1].detail, R"({"mode":"live"})");
  EXPECT_GT((*log)[0].id, (*log)[1].id);

  log = store_->AuditLog(100);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 3u);
  EXPECT_EQ((*log)[2].token_id, std::nullopt);
  EXPECT_EQ((*log)[2].session_id, "");

  EXPECT_EQ(store_->AuditLog(0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->Audit(std::nullopt, "", "", "").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->Audit(token + 100, "x", "", "").code(), StatusCode::kInvalidArgument);
}

TEST_F(StoreTest, SessionWritesAndTheirAuditEntriesAreAtomic) {
  const std::int64_t token = NewToken();
  auto entries = [&] { return store_->AuditLog(kStoreMaxPageSize)->size(); };
  ASSERT_TRUE(
      store_->CreateSession(MakeSession("a", token), SessionAudit{token, "session.create", "sim"})
          .ok());
  Result<std::vector<AuditRecord>> log = store_->AuditLog(1);
  ASSERT_TRUE(log.ok() && log->size() == 1u);
  EXPECT_EQ((*log)[0].action, "session.create");
  EXPECT_EQ((*log)[0].session_id, "a");
  EXPECT_EQ((*log)[0].token_id, token);
  EXPECT_EQ((*log)[0].detail, "sim");

  // A refused session writes no entry; a refused entry stores no session.
  EXPECT_EQ(
      store_->CreateSession(MakeSession("a", token), SessionAudit{token, "session.create", ""})
          .code(),
      StatusCode::kAlreadyExists);
  EXPECT_EQ(entries(), 1u);
  EXPECT_EQ(store_->CreateSession(MakeSession("b", token), SessionAudit{token, "", ""}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_FALSE(store_->GetSession("b")->has_value());
  EXPECT_EQ(entries(), 1u);

  // The same for ending: a refused entry leaves the session open, no episode.
  EXPECT_EQ(store_->EndSession("a", "done", "{}", "b", SessionAudit{token + 100, "session.end", ""})
                .code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ((*store_->GetSession("a"))->status, "open");
  EXPECT_FALSE(store_->GetEpisode("a")->has_value());
  ASSERT_TRUE(
      store_->EndSession("a", "done", "{}", "b", SessionAudit{token, "session.end", "done"}).ok());
  log = store_->AuditLog(1);
  ASSERT_TRUE(log.ok() && log->size() == 1u);
  EXPECT_EQ((*log)[0].action, "session.end");
  EXPECT_EQ((*log)[0].session_id, "a");
  EXPECT_EQ(
      store_->EndSession("a", "done", "{}", "b", SessionAudit{token, "session.end", ""}).code(),
      StatusCode::kFailedPrecondition);
  EXPECT_EQ(entries(), 2u);
}

// --- Health ---------------------------------------------------------------------

TEST_F(StoreTest, IntegrityCheckAndProbeWritablePassOnAHealthyFile) {
  EXPECT_TRUE(store_->IntegrityCheck().ok());
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 3);
  ASSERT_TRUE(store_->EndSession("s", "completed", "{}", "b").ok());
  Status integrity = store_->IntegrityCheck();
  EXPECT_TRUE(integrity.ok()) << integrity.ToString();
  Status probe = store_->ProbeWritable();
  EXPECT_TRUE(probe.ok()) << probe.ToString();
  EXPECT_TRUE(store_->ProbeWritable().ok());
}

TEST(StoreCorruptionTest, DamagedFileIsReportedAsCorruption) {
  TempDir dir;
  const std::string path = dir.File("screener.db");
  {
    StoreOptions fast;
    fast.synchronous_full = false;
    std::unique_ptr<Store> store = MustOpen(path, fast);
    ASSERT_NE(store, nullptr);
    Result<std::string> token = store->CreateToken("admin", "t");
    ASSERT_TRUE(token.ok());
    const std::int64_t id = (*store->FindToken(*token))->id;
    ASSERT_TRUE(store->CreateSession(MakeSession("s", id, 1000)).ok());
    for (int i = 1; i <= 300; ++i) {
      TurnRecord t = MakeTurn("s", i);
      t.response_text = std::string(200, 'a' + i % 26);
      ASSERT_TRUE(store->AppendTurn(t).ok());
    }
  }  // closing checkpoints everything into the main file
  const auto size = std::filesystem::file_size(path);
  ASSERT_GT(size, 20u * 4096);
  {
    // Overwrite three pages in the middle (b-tree pages of turns) with junk.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>((size / 4096 / 2) * 4096));
    for (int i = 0; i < 3 * 4096; ++i) f.put(static_cast<char>(0x5a));
  }
  Result<std::unique_ptr<Store>> r = Store::Open(path, {});
  if (!r.ok()) {
    EXPECT_EQ(r.status().code(), StatusCode::kCorruption) << r.status().ToString();
    return;
  }
  Status integrity = (*r)->IntegrityCheck();
  EXPECT_EQ(integrity.code(), StatusCode::kCorruption) << integrity.ToString();
  Result<std::vector<TurnRecord>> turns = (*r)->GetTurns("s");
  if (!turns.ok()) {
    EXPECT_EQ(turns.status().code(), StatusCode::kCorruption);
  }
}

// --- Transient failures: kUnavailable, then recovery ----------------------------

TEST_F(StoreTest, LockedDatabaseIsUnavailableAndStoreRecovers) {
  store_.reset();
  StoreOptions options = OptionsWith(&clock_);
  options.busy_timeout_ms = 50;
  store_ = MustOpen(path_, options);
  ASSERT_NE(store_, nullptr);
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s", token, 1);

  RawDb other(path_);  // another process holding the write lock
  ASSERT_EQ(other.Exec("BEGIN IMMEDIATE"), SQLITE_OK);
  Result<AppendOutcome> blocked = store_->AppendTurn(MakeTurn("s", 2));
  ASSERT_FALSE(blocked.ok());
  EXPECT_EQ(blocked.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(blocked.status().message().find("AppendTurn"), std::string::npos)
      << blocked.status().message();
  EXPECT_EQ(store_->ProbeWritable().code(), StatusCode::kUnavailable);
  EXPECT_EQ(store_->EndSession("s", "x", "{}", "b").code(), StatusCode::kUnavailable);
  EXPECT_EQ(store_->GetTurns("s")->size(), 1u);  // reads still work (WAL)

  ASSERT_EQ(other.Exec("ROLLBACK"), SQLITE_OK);
  Result<AppendOutcome> after = store_->AppendTurn(MakeTurn("s", 2));
  ASSERT_TRUE(after.ok()) << after.status().ToString();
  EXPECT_EQ(after->kind, AppendOutcome::kInserted);
  EXPECT_TRUE(store_->ProbeWritable().ok());
}

// Runs `body` in a forked child (optionally as user nobody) and returns its
// verdict: "" when it passed, else what failed. Used where the scenario
// changes process-wide state (credentials, resource limits). The child never
// returns into the test framework.
std::string RunInChild(const std::function<std::string()>& body, bool as_nobody,
                       const std::string& chown_dir) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    close(fds[0]);
    std::string verdict;
    if (as_nobody && geteuid() == 0) {
      const passwd* nobody = getpwnam("nobody");
      if (nobody == nullptr || chown(chown_dir.c_str(), nobody->pw_uid, nobody->pw_gid) != 0 ||
          setgid(nobody->pw_gid) != 0 || setuid(nobody->pw_uid) != 0) {
        verdict = "SKIP: cannot drop privileges to nobody";
      }
    }
    if (verdict.empty()) verdict = body();
    if (write(fds[1], verdict.data(), verdict.size()) < 0) _exit(3);
    _exit(verdict.empty() ? 0 : 1);
  }
  close(fds[1]);
  std::string verdict;
  char buf[512];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) verdict.append(buf, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) return "child died: status " + std::to_string(status);
  if (WEXITSTATUS(status) != 0 && verdict.empty()) {
    return "child exit " + std::to_string(WEXITSTATUS(status));
  }
  return verdict;
}

#define CHILD_CHECK(cond, what)                             \
  do {                                                      \
    if (!(cond)) return std::string(what) + " (" #cond ")"; \
  } while (false)

// The file loses write permission between two runs of the server: it starts,
// serves reads, answers writes with kUnavailable, and recovers without a
// restart once the permission is back. Root ignores file permissions, so when
// the test runs as root the scenario runs in a child that has become nobody.
TEST(StoreFailureTest, ReadOnlyFileIsUnavailableAndStoreRecovers) {
  TempDir dir;
  const std::string path = dir.File("screener.db");
  std::string verdict = RunInChild(
      [&]() -> std::string {
        {
          Result<std::unique_ptr<Store>> store = Store::Open(path, {});
          CHILD_CHECK(store.ok(), "first open: " + store.status().ToString());
          Result<std::string> token = (*store)->CreateToken("clinician", "t");
          CHILD_CHECK(token.ok(), "CreateToken");
          const std::int64_t id = (*(*store)->FindToken(*token))->id;
          CHILD_CHECK((*store)->CreateSession(MakeSession("s", id)).ok(), "CreateSession");
          CHILD_CHECK((*store)->AppendTurn(MakeTurn("s", 1)).ok(), "AppendTurn 1");
        }
        CHILD_CHECK(chmod(path.c_str(), 0444) == 0, "chmod 0444");
        Result<std::unique_ptr<Store>> store = Store::Open(path, {});
        CHILD_CHECK(store.ok(), "read-only open: " + store.status().ToString());
        Store& s = **store;
        Result<std::vector<TurnRecord>> turns = s.GetTurns("s");
        CHILD_CHECK(turns.ok() && turns->size() == 1, "reads work while read-only");
        Result<AppendOutcome> blocked = s.AppendTurn(MakeTurn("s", 2));
        CHILD_CHECK(!blocked.ok() && blocked.status().code() == StatusCode::kUnavailable,
                    "AppendTurn on read-only file: " + blocked.status().ToString());
        CHILD_CHECK(s.ProbeWritable().code() == StatusCode::kUnavailable, "ProbeWritable");
        CHILD_CHECK(s.Audit(std::nullopt, "x", "", "").code() == StatusCode::kUnavailable, "Audit");

        // Write permission back on the database only: the -wal and -shm files
        // SQLite created meanwhile are read-only as well, so writes still fail
        // (transiently) until the operator fixes them too (chmod u+w screener.db*).
        CHILD_CHECK(chmod(path.c_str(), 0644) == 0, "chmod 0644");
        Status partial = s.ProbeWritable();
        CHILD_CHECK(partial.ok() || partial.code() == StatusCode::kUnavailable,
                    "ProbeWritable with only the database writable: " + partial.ToString());
        for (const char* suffix : {"-wal", "-shm"}) {
          const std::string file = path + suffix;
          CHILD_CHECK(access(file.c_str(), F_OK) != 0 || chmod(file.c_str(), 0644) == 0,
                      "chmod " + file);
        }
        Status probe = s.ProbeWritable();
        CHILD_CHECK(probe.ok(), "ProbeWritable after chmod: " + probe.ToString());
        Result<AppendOutcome> after = s.AppendTurn(MakeTurn("s", 2));
        CHILD_CHECK(after.ok() && after->kind == AppendOutcome::kInserted,
                    "AppendTurn after chmod: " + after.status().ToString());
        CHILD_CHECK(s.GetTurns("s")->size() == 2, "2 turns");
        CHILD_CHECK(s.IntegrityCheck().ok(), "IntegrityCheck");
        return "";
      },
      /*as_nobody=*/true, dir.path());
  if (verdict.starts_with("SKIP")) GTEST_SKIP() << verdict;
  EXPECT_EQ(verdict, "");
}

// A full disk, simulated with RLIMIT_FSIZE (which binds root too): a write
// that needs the files to grow fails with kUnavailable, is rolled back, and
// succeeds once space is back. In a child, as the limit is process-wide.
TEST(StoreFailureTest, FullDiskIsUnavailableAndStoreRecovers) {
  TempDir dir;
  const std::string path = dir.File("screener.db");
  std::string verdict = RunInChild(
      [&]() -> std::string {
        Result<std::unique_ptr<Store>> opened = Store::Open(path, {});
        CHILD_CHECK(opened.ok(), "open: " + opened.status().ToString());
        Store& s = **opened;
        Result<std::string> token = s.CreateToken("clinician", "t");
        CHILD_CHECK(token.ok(), "CreateToken");
        const std::int64_t id = (*s.FindToken(*token))->id;
        CHILD_CHECK(s.CreateSession(MakeSession("s", id)).ok(), "CreateSession");
        CHILD_CHECK(s.AppendTurn(MakeTurn("s", 1)).ok(), "AppendTurn 1");

        std::uintmax_t largest = 0;
        for (const char* suffix : {"", "-wal", "-shm"}) {
          std::error_code ec;
          auto size = std::filesystem::file_size(path + suffix, ec);
          if (!ec) largest = std::max(largest, size);
        }
        signal(SIGXFSZ, SIG_IGN);  // get EFBIG instead of being killed
        rlimit old{};
        getrlimit(RLIMIT_FSIZE, &old);
        rlimit tight = old;
        tight.rlim_cur = largest + rlim_t{16} * 1024;
        CHILD_CHECK(setrlimit(RLIMIT_FSIZE, &tight) == 0, "setrlimit");

        TurnRecord big = MakeTurn("s", 2);
        big.response_text = std::string(1 << 20, 'x');  // needs ~1 MiB more file
        Result<AppendOutcome> full = s.AppendTurn(big);
        CHILD_CHECK(!full.ok() && full.status().code() == StatusCode::kUnavailable,
                    "AppendTurn on full disk: " + full.status().ToString());
        Result<std::vector<TurnRecord>> turns = s.GetTurns("s");
        CHILD_CHECK(turns.ok() && turns->size() == 1, "rolled back");

        CHILD_CHECK(setrlimit(RLIMIT_FSIZE, &old) == 0, "restore rlimit");
        Result<AppendOutcome> after = s.AppendTurn(big);
        CHILD_CHECK(after.ok() && after->kind == AppendOutcome::kInserted,
                    "AppendTurn with space back: " + after.status().ToString());
        CHILD_CHECK(s.IntegrityCheck().ok(), "IntegrityCheck");
        opened->reset();
        Result<std::unique_ptr<Store>> reopened = Store::Open(path, {});
        CHILD_CHECK(reopened.ok(), "reopen");
        Result<std::vector<TurnRecord>> final_turns = (*reopened)->GetTurns("s");
        CHILD_CHECK(final_turns.ok() && final_turns->size() == 2 &&
                        (*final_turns)[1].response_text.size() == (1u << 20),
                    "both turns after reopen");
        CHILD_CHECK((*reopened)->IntegrityCheck().ok(), "IntegrityCheck after reopen");
        return "";
      },
      /*as_nobody=*/false, "");
  EXPECT_EQ(verdict, "");
}

// --- Crash durability -------------------------------------------------------------

// A child appends turns as fast as it can and reports each acknowledged turn
// on a pipe; the parent SIGKILLs it at a different point each round, then
// checks that every acknowledged turn is in the file and the file is intact.
// (SIGKILL tests the process crash; power-loss durability additionally rests
// on synchronous=FULL's fsync, which a test cannot observe.)
TEST(StoreCrashTest, AcknowledgedTurnsSurviveSigkill) {
  TempDir dir;
  const std::string path = dir.File("screener.db");
  {
    std::unique_ptr<Store> store = MustOpen(path);
    ASSERT_NE(store, nullptr);
    Result<std::string> token = store->CreateToken("clinician", "crash");
    ASSERT_TRUE(token.ok());
    ASSERT_TRUE(
        store->CreateSession(MakeSession("crash", (*store->FindToken(*token))->id, 1'000'000))
            .ok());
  }  // no connection is open across fork()

  int last_acked = 0;
  for (int kill_after : {150, 230, 310}) {
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(fds[0]);
      Result<std::unique_ptr<Store>> store = Store::Open(path, {});
      if (!store.ok()) _exit(2);
      Result<std::vector<TurnRecord>> turns = (*store)->GetTurns("crash");
      if (!turns.ok()) _exit(3);
      for (int n = static_cast<int>(turns->size()) + 1;; ++n) {
        Result<AppendOutcome> r = (*store)->AppendTurn(MakeTurn("crash", n));
        if (!r.ok() || r->kind != AppendOutcome::kInserted) _exit(4);
        if (write(fds[1], &n, sizeof n) != sizeof n) _exit(5);
      }
    }
    close(fds[1]);
    int acks = 0;
    int acked = 0;
    while (acks < kill_after) {
      int n = 0;
      ssize_t got = read(fds[0], &n, sizeof n);  // sizeof n < PIPE_BUF: never split
      if (got != sizeof n) break;
      EXPECT_EQ(n, acked == 0 ? last_acked + 1 : acked + 1);
      acked = n;
      ++acks;
    }
    // Vary the point inside the child's next transaction a little more.
    std::this_thread::sleep_for(std::chrono::microseconds(300 * (kill_after % 7)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    close(fds[0]);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "child ended early, status " << status << " after " << acks << " acks";
    ASSERT_EQ(acks, kill_after);

    std::unique_ptr<Store> store = MustOpen(path);
    ASSERT_NE(store, nullptr);
    Status integrity = store->IntegrityCheck();
    EXPECT_TRUE(integrity.ok()) << integrity.ToString();
    Result<std::vector<TurnRecord>> turns = store->GetTurns("crash");
    ASSERT_TRUE(turns.ok()) << turns.status().ToString();
    ASSERT_GE(static_cast<int>(turns->size()), acked) << "acknowledged turns lost";
    for (std::size_t i = 0; i < turns->size(); ++i) {
      ASSERT_EQ((*turns)[i].turn, static_cast<int>(i + 1));
      ASSERT_EQ((*turns)[i].response_text,
                MakeTurn("crash", static_cast<int>(i + 1)).response_text);
    }
    last_acked = static_cast<int>(turns->size());  // the next child continues from here
  }
}

// --- Concurrency ----------------------------------------------------------------

TEST(StoreConcurrencyTest, ThreadsShareOneStore) {
  TempDir dir;
  StoreOptions fast;
  fast.synchronous_full = false;
  std::unique_ptr<Store> store = MustOpen(dir.File("screener.db"), fast);
  ASSERT_NE(store, nullptr);
  Result<std::string> token = store->CreateToken("clinician", "t");
  ASSERT_TRUE(token.ok());
  const std::int64_t id = (*store->FindToken(*token))->id;
  constexpr int kThreads = 4;
  constexpr int kTurns = 25;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const std::string sid = "s" + std::to_string(t);
      if (!store->CreateSession(MakeSession(sid, id, kTurns)).ok()) ++failures;
      for (int n = 1; n <= kTurns; ++n) {
        Result<AppendOutcome> r = store->AppendTurn(MakeTurn(sid, n));
        if (!r.ok() || r->kind != AppendOutcome::kInserted) ++failures;
        if (!store->Audit(id, "turn.append", sid, "").ok()) ++failures;
        if (!store->ListSessions(std::nullopt, 10, "").ok()) ++failures;
      }
      if (!store->EndSession(sid, "done", "{}", "b", SessionAudit{id, "session.end", ""}).ok())
        ++failures;
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(store->GetTurns("s" + std::to_string(t))->size(), static_cast<std::size_t>(kTurns));
    EXPECT_TRUE(store->GetEpisode("s" + std::to_string(t))->has_value());
  }
  EXPECT_EQ(store->AuditLog(kStoreMaxPageSize)->size(),
            static_cast<std::size_t>(kThreads * (kTurns + 1)));
  EXPECT_TRUE(store->IntegrityCheck().ok());
}

}  // namespace
}  // namespace screener

namespace screener {
namespace {

TEST_F(StoreTest, KeepsWhoChoseEachQuestionAndTheTextAsked) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("s1", token, 1);
  TurnRecord picked = MakeTurn("s1", 2);
  picked.chosen_by = "clinician";
  picked.question_text = "how long have you had your dog?";
  ASSERT_EQ(store_->AppendTurn(picked)->kind, AppendOutcome::kInserted);
  auto turns = store_->GetTurns("s1");
  ASSERT_TRUE(turns.ok());
  ASSERT_EQ(turns->size(), 2u);
  EXPECT_EQ((*turns)[0].chosen_by, "agent");
  EXPECT_EQ((*turns)[0].question_text, "");  // stored as NULL: the catalogue's text
  EXPECT_EQ((*turns)[1].chosen_by, "clinician");
  EXPECT_EQ((*turns)[1].question_text, "how long have you had your dog?");
  // The chooser and the text asked are part of a turn's content.
  EXPECT_EQ(store_->AppendTurn(picked)->kind, AppendOutcome::kDuplicate);
  TurnRecord as_agent = picked;
  as_agent.chosen_by = "agent";
  EXPECT_EQ(store_->AppendTurn(as_agent)->kind, AppendOutcome::kConflict);
  TurnRecord reworded = picked;
  reworded.question_text = "do you still have the dog?";
  EXPECT_EQ(store_->AppendTurn(reworded)->kind, AppendOutcome::kConflict);
}

TEST_F(StoreTest, ExpiredTokensNoLongerAuthenticateButStayListed) {
  const std::int64_t in_an_hour = clock_.now + 3'600'000;
  Result<std::string> expiring = store_->CreateToken("clinician", "locum", in_an_hour);
  ASSERT_TRUE(expiring.ok()) << expiring.status().ToString();
  Result<std::string> forever = store_->CreateToken("clinician", "staff");
  ASSERT_TRUE(forever.ok());
  auto found = store_->FindToken(*expiring);
  ASSERT_TRUE(found.ok() && found->has_value());
  EXPECT_EQ((*found)->expires_ms, in_an_hour);

  clock_.now = in_an_hour - 1;
  EXPECT_TRUE(store_->FindToken(*expiring)->has_value());
  clock_.now = in_an_hour;  // expiry is the first instant it no longer works
  EXPECT_FALSE(store_->FindToken(*expiring)->has_value());
  EXPECT_TRUE(store_->FindToken(*forever)->has_value());

  auto all = store_->ListTokens();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].expires_ms, in_an_hour);
  EXPECT_EQ((*all)[1].expires_ms, 0);
  // An expiry that is not in the future is refused, and nothing is stored.
  EXPECT_EQ(store_->CreateToken("admin", "x", clock_.now).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->ListTokens()->size(), 2u);
}

TEST_F(StoreTest, DeleteParticipantRemovesTheirSessionsTurnsAndEpisodesOnly) {
  const std::int64_t token = NewToken();
  NewSessionWithTurns("a1", token, 3);
  NewSessionWithTurns("a2", token, 2);
  ASSERT_TRUE(store_->EndSession("a2", "done", "{}", "bundle-2024-01").ok());
  SessionRecord other = MakeSession("b1", token);
  other.participant_ref = "P-0043";
  ASSERT_TRUE(store_->CreateSession(other).ok());
  ASSERT_EQ(store_->AppendTurn(MakeTurn("b1", 1))->kind, AppendOutcome::kInserted);

  Result<ParticipantDeletion> d =
      store_->DeleteParticipant("P-0042", SessionAudit{token, "participant.delete", "ignored"});
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->session_ids, (std::vector<std::string>{"a1", "a2"}));
  EXPECT_EQ(d->turns, 5);
  EXPECT_EQ(d->episodes, 1);
  EXPECT_FALSE(store_->GetSession("a1")->has_value());
  EXPECT_FALSE(store_->GetSession("a2")->has_value());
  EXPECT_TRUE(store_->GetTurns("a1")->empty());
  EXPECT_FALSE(store_->GetEpisode("a2")->has_value());
  EXPECT_TRUE(store_->GetSession("b1")->has_value());
  EXPECT_EQ(store_->GetTurns("b1")->size(), 1u);
  EXPECT_TRUE(store_->IntegrityCheck().ok());

  // The audit entry says what went, not whose it was or what they said.
  auto log = store_->AuditLog(1);
  ASSERT_TRUE(log.ok() && log->size() == 1u);
  EXPECT_EQ((*log)[0].action, "participant.delete");
  EXPECT_EQ((*log)[0].token_id, token);
  EXPECT_EQ((*log)[0].detail, R"({"episodes":1,"sessions":["a1","a2"],"turns":5})");
  EXPECT_EQ((*log)[0].detail.find("P-0042"), std::string::npos);

  // Again: nothing left to delete, still audited; an empty reference is refused.
  Result<ParticipantDeletion> again =
      store_->DeleteParticipant("P-0042", SessionAudit{token, "participant.delete", ""});
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->session_ids.empty());
  auto newest = store_->AuditLog(1);
  ASSERT_TRUE(newest.ok() && newest->size() == 1u);
  EXPECT_GT((*newest)[0].id, (*log)[0].id);
  EXPECT_EQ((*newest)[0].detail, R"({"episodes":0,"sessions":[],"turns":0})");
  EXPECT_EQ(
      store_->DeleteParticipant("", SessionAudit{token, "participant.delete", ""}).status().code(),
      StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
