// Fault injection in the store (docs/reliability.md, "Fault injection"): an
// SQLite VFS shim, registered as the process's default VFS, that passes every
// call to the real one and can fail the N-th write, sync or truncate with an
// I/O error, a full disk or a short write, until the fault is cleared. A
// scripted workload (token, session, turns, end) is run once to count its
// I/O points, then once per point with a fault starting there. After each
// failure: the call reports kUnavailable or kIOError (the server's 503);
// when the fault goes away the same call succeeds (or finds its write
// already durable: a duplicate); and reopening the file finds every
// acknowledged write, no partial one, and PRAGMA integrity_check ok. The
// sweep runs twice: with AppendTurn, and with AppendTurnAsync (the turns
// written by the store's commit thread, as the server writes them).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <future>
#include <string>
#include <vector>

#include "server/store/store.h"
#include "tests/unit/server/store/fault_vfs.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using screener::testing::TempDir;
using screener::testing::fault_vfs::Fault;
using screener::testing::fault_vfs::g_faults;
using screener::testing::fault_vfs::InstallShim;

// --- The workload ----------------------------------------------------------------

constexpr int kTurns = 6;

TurnRecord Turn(int n) {
  TurnRecord t;
  t.session_id = "s";
  t.turn = n;
  t.question_id = "q" + std::to_string(n);
  t.response_text = "answer number " + std::to_string(n) + std::string(200, 'x');
  t.response_vector.assign(64, 0.5f * static_cast<float>(n));
  t.p_mci = 0.25;
  t.p_nl = 0.75;
  t.bundle_id = "b";
  return t;
}

// What the workload had acknowledged when it stopped.
struct Acknowledged {
  bool token = false, session = false, ended = false;
  int turns = 0;
  int failures = 0;       // calls that failed under the fault
  bool recovered = true;  // every failed call succeeded once the fault went away
  std::string first_error;
};

bool Transient(StatusCode c) { return c == StatusCode::kUnavailable || c == StatusCode::kIOError; }

// Runs `op` (returns a Status); on a failure checks it is transient, clears
// the fault and runs it again. False when the retry failed too.
template <typename Op>
bool Step(Acknowledged* ack, Op op) {
  Status st = op();
  if (st.ok()) return true;
  ++ack->failures;
  if (ack->first_error.empty()) ack->first_error = st.ToString();
  if (!Transient(st.code())) {
    ack->recovered = false;
    return false;
  }
  g_faults.fail_from = 0;  // the fault goes away
  st = op();
  if (!st.ok()) ack->recovered = false;
  return st.ok();
}

// One append, through AppendTurnAsync when `async` (waiting for its `done`).
Result<AppendOutcome> Append(Store& store, const TurnRecord& turn, bool async) {
  if (!async) return store.AppendTurn(turn);
  std::promise<Result<AppendOutcome>> done;
  store.AppendTurnAsync(turn, [&done](Result<AppendOutcome> r) { done.set_value(std::move(r)); });
  return done.get_future().get();
}

Acknowledged RunWorkload(Store& store, bool async) {
  Acknowledged ack;
  std::int64_t token_id = 0;
  ack.token = Step(&ack, [&]() -> Status {
    auto t = store.CreateToken("clinician", "fault test");
    if (!t.ok()) return t.status();
    auto found = store.FindToken(*t);
    if (!found.ok()) return found.status();
    token_id = (*found)->id;
    return Status::Ok();
  });
  if (!ack.token) return ack;
  SessionRecord s;
  s.id = "s";
  s.token_id = token_id;
  s.participant_ref = "P-1";
  s.mode = "live";
  s.max_turns = 50;
  s.bundle_id = "b";
  ack.session = Step(&ack, [&]() -> Status {
    Status st = store.CreateSession(s);
    return st.code() == StatusCode::kAlreadyExists ? Status::Ok() : st;  // durable before it failed
  });
  if (!ack.session) return ack;
  for (int n = 1; n <= kTurns; ++n) {
    const bool ok = Step(&ack, [&]() -> Status {
      auto r = Append(store, Turn(n), async);
      return r.ok() ? Status::Ok() : r.status();
    });
    if (!ok) return ack;
    ack.turns = n;
  }
  ack.ended = Step(&ack, [&]() -> Status {
    Status st = store.EndSession("s", "done", "{}", "b");
    return st.code() == StatusCode::kFailedPrecondition ? Status::Ok() : st;  // ended already
  });
  return ack;
}

// Reopens the file with no fault and checks it holds what was acknowledged.
void CheckFile(const std::string& path, const Acknowledged& ack, const std::string& where) {
  g_faults.fail_from = 0;
  auto store = Store::Open(path);
  ASSERT_TRUE(store.ok()) << where << store.status().ToString();
  EXPECT_TRUE((*store)->IntegrityCheck().ok()) << where;
  if (!ack.session) return;
  auto session = (*store)->GetSession("s");
  ASSERT_TRUE(session.ok() && session->has_value()) << where << "acknowledged session lost";
  auto turns = (*store)->GetTurns("s");
  ASSERT_TRUE(turns.ok()) << where;
  ASSERT_GE(static_cast<int>(turns->size()), ack.turns) << where << "acknowledged turn lost";
  for (std::size_t i = 0; i < turns->size(); ++i) {
    const TurnRecord want = Turn(static_cast<int>(i) + 1);
    const TurnRecord& got = (*turns)[i];
    EXPECT_EQ(got.turn, want.turn) << where;
    EXPECT_EQ(got.response_text, want.response_text) << where << "a partial turn";
    EXPECT_EQ(got.response_vector, want.response_vector) << where << "a partial turn";
  }
  if (ack.ended) {
    EXPECT_EQ((*session)->status, "ended") << where;
  }
}

class StoreFaultTest : public ::testing::TestWithParam<Fault> {
 protected:
  void SetUp() override { ASSERT_TRUE(InstallShim()); }
  void TearDown() override {
    g_faults.fail_from = 0;
    g_faults.fail_opens_from = 0;
  }
  void Sweep(bool async);
};

TEST_P(StoreFaultTest, EveryIoPointFailsCleanlyAndRecovers) { Sweep(/*async=*/false); }

TEST_P(StoreFaultTest, EveryIoPointFailsCleanlyAndRecoversWithAsyncAppends) {
  Sweep(/*async=*/true);
}

void StoreFaultTest::Sweep(bool async) {
  g_faults.fault = GetParam();
  long total = 0;
  {
    TempDir dir;
    auto store = Store::Open(dir.File("db"));
    ASSERT_TRUE(store.ok());
    const long before = g_faults.points;
    const Acknowledged clean = RunWorkload(**store, async);
    total = g_faults.points - before;
    ASSERT_TRUE(clean.ended && clean.failures == 0) << clean.first_error;
  }
  ASSERT_GT(total, 10);
  int failed_points = 0;
  for (long k = 1; k <= total; ++k) {
    TempDir dir;
    const std::string path = dir.File("db");
    const std::string where = "fault from I/O point " + std::to_string(k) + ": ";
    Acknowledged ack;
    {
      auto store = Store::Open(path);
      ASSERT_TRUE(store.ok()) << where << store.status().ToString();
      g_faults.fail_from = g_faults.points + k;
      ack = RunWorkload(**store, async);
      g_faults.fail_from = 0;
    }
    failed_points += ack.failures > 0 ? 1 : 0;
    EXPECT_TRUE(ack.recovered) << where << ack.first_error;
    EXPECT_TRUE(ack.ended) << where << "the workload did not finish after the fault went away";
    CheckFile(path, ack, where);
  }
  // Most points make a call fail (a few, such as a checkpoint's, fail silently
  // and are retried by SQLite later).
  EXPECT_GT(failed_points, total / 2) << failed_points << " of " << total;
  std::printf("fault sweep: %ld I/O points, %d made a call fail\n", total, failed_points);
}

// Opening a new file and reopening one with data, with the N-th open of
// either failing: Store::Open reports kUnavailable (the server does not
// start) or, when SQLite absorbed the failure, opens; once the fault goes
// away the file opens, holds what the workload wrote and is intact.
TEST_P(StoreFaultTest, EveryOpenFailsCleanlyAndTheFileStaysWhole) {
  g_faults.fault = GetParam();
  for (const bool existing : {false, true}) {
    long total = 0;
    {
      TempDir dir;
      if (existing) (void)RunWorkload(**Store::Open(dir.File("db")), /*async=*/false);
      const long before = g_faults.opens;
      ASSERT_TRUE(Store::Open(dir.File("db")).ok());
      total = g_faults.opens - before;
    }
    ASSERT_GE(total, 1);
    int refused = 0;
    for (long k = 1; k <= total; ++k) {
      const std::string where = std::string(existing ? "reopen" : "create") + ", open " +
                                std::to_string(k) + " failing: ";
      TempDir dir;
      Acknowledged ack;
      if (existing) ack = RunWorkload(**Store::Open(dir.File("db")), /*async=*/false);
      g_faults.fail_opens_from = g_faults.opens + k;
      {
        auto store = Store::Open(dir.File("db"));
        refused += store.ok() ? 0 : 1;
        if (!store.ok()) {
          EXPECT_TRUE(Transient(store.status().code())) << where << store.status().ToString();
        }
      }
      g_faults.fail_opens_from = 0;
      CheckFile(dir.File("db"), ack, where);
    }
    EXPECT_GE(refused, 1) << "no failed open reached Store::Open";
    std::printf("open faults, %s file: %ld opens, %d refused the open\n",
                existing ? "existing" : "new", total, refused);
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, StoreFaultTest,
                         ::testing::Values(Fault::kIoError, Fault::kDiskFull, Fault::kShortWrite),
                         [](const auto& info) {
                           return testing::fault_vfs::FaultName(info.param);
                         });

}  // namespace
}  // namespace screener
