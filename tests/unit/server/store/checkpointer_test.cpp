// The store's WAL checkpoints (server/store/checkpointer.h): run by a
// background thread when a commit asks, by the committing thread past the
// force limit, and often enough that the WAL restarts under steady writes.
#include "server/store/checkpointer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <string>
#include <thread>

#include "server/store/store.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using screener::testing::TempDir;
namespace fs = std::filesystem;

constexpr int kNever = 1 << 30;

TurnRecord BigTurn(int n) {
  TurnRecord t;
  t.session_id = "s";
  t.turn = n;
  t.question_id = "q" + std::to_string(n);
  t.response_text = std::string(600, 'a' + n % 26);  // a few pages of WAL per turn
  t.response_vector.assign(256, 0.25f * static_cast<float>(n));
  t.bundle_id = "b";
  return t;
}

class CheckpointTest : public ::testing::Test {
 protected:
  std::unique_ptr<Store> Open(int request_pages, int force_pages) {
    StoreOptions o;
    o.checkpoint_pages = request_pages;
    o.checkpoint_force_pages = force_pages;
    auto store = Store::Open(path_, o);
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    auto token = (*store)->CreateToken("clinician", "t");
    SessionRecord s;
    s.id = "s";
    s.token_id = (*(*store)->FindToken(*token))->id;
    s.participant_ref = "P";
    s.mode = "live";
    s.max_turns = 100000;
    s.bundle_id = "b";
    EXPECT_TRUE((*store)->CreateSession(s).ok());
    return std::move(store).value();
  }
  // Appends turns from..to through the commit thread, waiting for each.
  static void Append(Store& store, int from, int to) {
    for (int n = from; n <= to; ++n) {
      std::promise<bool> done;
      store.AppendTurnAsync(BigTurn(n),
                            [&](const Result<AppendOutcome>& r) { done.set_value(r.ok()); });
      ASSERT_TRUE(done.get_future().get()) << "turn " << n;
    }
  }
  // Waits up to 10 s for the database file (not the WAL) to grow past `size`.
  bool DbGrowsPast(std::uintmax_t size) const {
    for (int i = 0; i < 1000; ++i) {
      if (fs::file_size(path_) > size) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  TempDir dir_;
  const std::string path_ = dir_.File("db");
};

// Below SQLite's own 1,000-page threshold, so only a checkpoint asked of the
// background thread copies pages into the file while the store is open.
TEST_F(CheckpointTest, ACommitPastTheThresholdGetsABackgroundCheckpoint) {
  auto store = Open(/*request_pages=*/20, /*force_pages=*/kNever);
  const auto before = fs::file_size(path_);
  Append(*store, 1, 60);
  EXPECT_TRUE(DbGrowsPast(before)) << "no checkpoint copied the WAL into the file";
  auto turns = store->GetTurns("s");
  ASSERT_TRUE(turns.ok());
  EXPECT_EQ(turns->size(), 60u);
  EXPECT_TRUE(store->IntegrityCheck().ok());
}

TEST_F(CheckpointTest, NoCheckpointRunsBelowTheThreshold) {
  auto store = Open(kNever, kNever);
  const auto before = fs::file_size(path_);
  Append(*store, 1, 60);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(fs::file_size(path_), before);  // everything is still in the WAL
}

TEST_F(CheckpointTest, PastTheForceLimitTheCommitCheckpointsItself) {
  auto store = Open(kNever, /*force_pages=*/20);
  const auto before = fs::file_size(path_);
  Append(*store, 1, 60);
  EXPECT_GT(fs::file_size(path_), before);  // at once: on the committing thread
}

// Under steady writes a background checkpoint never finds the WAL without
// new frames, so the WAL could not restart; the commit past the force limit
// copies the few frames the background left (cheap) and the next write
// restarts the WAL: it does not grow with everything ever written.
TEST_F(CheckpointTest, TheWalStaysBoundedUnderSteadyWrites) {
  auto store = Open(/*request_pages=*/50, /*force_pages=*/100);
  Append(*store, 1, 600);
  const auto wal = fs::file_size(path_ + "-wal");
  const auto db = fs::file_size(path_);
  EXPECT_LT(wal, db / 4) << "WAL " << wal << " bytes beside a " << db << "-byte file";
  auto turns = store->GetTurns("s");
  ASSERT_TRUE(turns.ok());
  EXPECT_EQ(turns->size(), 600u);
}

TEST_F(CheckpointTest, CloseLeavesEverythingInTheFileAndNoWal) {
  {
    auto store = Open(/*request_pages=*/20, kNever);
    Append(*store, 1, 100);
  }
  EXPECT_FALSE(fs::exists(path_ + "-wal"));
  auto store = Store::Open(path_);
  ASSERT_TRUE(store.ok());
  EXPECT_EQ((*store)->GetTurns("s")->size(), 100u);
  EXPECT_TRUE((*store)->IntegrityCheck().ok());
}

}  // namespace
}  // namespace screener
