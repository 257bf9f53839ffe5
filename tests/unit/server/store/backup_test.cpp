// Tests of the online backup and the restore of the store's file, on real
// database files: a backup taken while turns are being written holds every
// turn acknowledged before it started, restore is refused while a server
// holds the file, and nothing is replaced without --force.
#include "server/store/backup.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "server/store/store.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using screener::testing::TempDir;

std::unique_ptr<Store> MustOpenForBackup(const std::string& path) {
  StoreOptions o;
  o.synchronous_full = false;
  Result<std::unique_ptr<Store>> r = Store::Open(path, o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(r).value() : nullptr;
}

SessionRecord Session(const std::string& id, std::int64_t token) {
  SessionRecord s;
  s.id = id;
  s.token_id = token;
  s.participant_ref = "P-1";
  s.mode = "live";
  s.max_turns = 100000;
  s.bundle_id = "b";
  return s;
}

TurnRecord Turn(const std::string& session, int n) {
  TurnRecord t;
  t.session_id = session;
  t.turn = n;
  t.question_id = "q" + std::to_string(n);
  t.response_text = "answer " + std::to_string(n);
  t.response_vector = {1.0f, 2.0f};
  t.p_mci = 0.5;
  t.p_nl = 0.5;
  t.bundle_id = "b";
  return t;
}

std::int64_t NewToken(Store& store) {
  auto plaintext = store.CreateToken("clinician", "t");
  return (*store.FindToken(*plaintext))->id;
}

TEST(BackupTest, BackupUnderWritesHoldsEveryTurnAcknowledgedBeforeIt) {
  TempDir dir;
  const std::string db = dir.File("live.db");
  std::unique_ptr<Store> store = MustOpenForBackup(db);
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store->CreateSession(Session("s", NewToken(*store))).ok());
  std::atomic<int> acknowledged{0};
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int n = 1; !stop && n < 1'000'000; ++n) {
      auto r = store->AppendTurn(Turn("s", n));
      if (!r.ok() || r->kind != AppendOutcome::kInserted) {
        ADD_FAILURE() << "turn " << n << ": " << r.status().ToString();
        acknowledged = 1'000'000;  // lets the test go on (and fail)
        return;
      }
      acknowledged = n;
    }
  });
  while (acknowledged < 50) std::this_thread::yield();
  const int before = acknowledged;
  Result<BackupReport> r = BackupDatabase(db, dir.File("copy.db"), false);
  const int after = acknowledged;
  stop = true;
  writer.join();
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->schema_version, static_cast<int>(CompiledMigrations().size()));
  EXPECT_GT(r->pages, 0);
  // One self-contained file: nothing of it waits in a -wal beside it.
  EXPECT_FALSE(std::filesystem::exists(dir.File("copy.db-wal")));

  std::unique_ptr<Store> copy = MustOpenForBackup(dir.File("copy.db"));
  ASSERT_NE(copy, nullptr);
  auto turns = copy->GetTurns("s");
  ASSERT_TRUE(turns.ok());
  // A snapshot: every turn acknowledged before the backup began, at most
  // those acknowledged by its end, numbered without gaps.
  EXPECT_GE(static_cast<int>(turns->size()), before);
  EXPECT_LE(static_cast<int>(turns->size()), after);
  for (std::size_t i = 0; i < turns->size(); ++i) EXPECT_EQ((*turns)[i].turn, int(i) + 1);
  EXPECT_TRUE(copy->IntegrityCheck().ok());
}

TEST(BackupTest, RefusesToReplaceAFileWithoutForceAndCopiesNothingAbsent) {
  TempDir dir;
  const std::string db = dir.File("live.db");
  ASSERT_NE(MustOpenForBackup(db), nullptr);
  { std::ofstream(dir.File("taken")) << "keep me"; }
  Result<BackupReport> r = BackupDatabase(db, dir.File("taken"), false);
  EXPECT_EQ(r.status().code(), StatusCode::kAlreadyExists);
  EXPECT_NE(r.status().message().find("--force"), std::string::npos);
  std::ifstream in(dir.File("taken"));
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "keep me");
  EXPECT_TRUE(BackupDatabase(db, dir.File("taken"), true).ok());

  EXPECT_EQ(BackupDatabase(dir.File("absent.db"), dir.File("x"), false).status().code(),
            StatusCode::kNotFound);
  EXPECT_EQ(BackupDatabase(db, db, true).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x")));
}

TEST(BackupTest, RestoreReplacesTheStoreAndIsRefusedWhileServed) {
  TempDir dir;
  const std::string db = dir.File("live.db");
  const std::string backup = dir.File("backup.db");
  {
    std::unique_ptr<Store> store = MustOpenForBackup(db);
    ASSERT_TRUE(store->CreateSession(Session("kept", NewToken(*store))).ok());
    ASSERT_TRUE(store->AppendTurn(Turn("kept", 1)).ok());
    ASSERT_TRUE(BackupDatabase(db, backup, false).ok());
    ASSERT_TRUE(store->CreateSession(Session("after-backup", 1)).ok());
  }
  {
    Result<std::unique_ptr<ServeLock>> served = ServeLock::Acquire(db);
    ASSERT_TRUE(served.ok()) << served.status().ToString();
    Result<BackupReport> refused = RestoreDatabase(backup, db, true);
    EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(refused.status().message().find("stop it"), std::string::npos);
  }
  EXPECT_EQ(RestoreDatabase(backup, db, false).status().code(), StatusCode::kAlreadyExists);
  Result<BackupReport> restored = RestoreDatabase(backup, db, true);
  ASSERT_TRUE(restored.ok()) << restored.status().ToString();
  std::unique_ptr<Store> store = MustOpenForBackup(db);
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(store->GetSession("kept")->has_value());
  EXPECT_EQ(store->GetTurns("kept")->size(), 1u);
  EXPECT_FALSE(store->GetSession("after-backup")->has_value());
  EXPECT_TRUE(store->IntegrityCheck().ok());
}

TEST(BackupTest, RestoreRefusesADamagedBackupAndLeavesTheStoreAsItWas) {
  TempDir dir;
  const std::string db = dir.File("live.db");
  {
    std::unique_ptr<Store> store = MustOpenForBackup(db);
    ASSERT_TRUE(store->CreateSession(Session("s", NewToken(*store))).ok());
  }
  { std::ofstream(dir.File("junk.db")) << "this is not a database, it is long enough to read"; }
  Result<BackupReport> r = RestoreDatabase(dir.File("junk.db"), db, true);
  EXPECT_EQ(r.status().code(), StatusCode::kCorruption) << r.status().ToString();
  EXPECT_NE(r.status().message().find("junk.db"), std::string::npos);
  std::unique_ptr<Store> store = MustOpenForBackup(db);
  EXPECT_TRUE(store->GetSession("s")->has_value());
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace screener
