#include "server/log_sink.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spdlog/logger.h>
#include <unistd.h>

#include <memory>
#include <string>

namespace screener::server {
namespace {

// A pipe whose read end never blocks: Drain() returns what the sink wrote.
class LogSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::pipe(fds_), 0);
    ASSERT_EQ(::fcntl(fds_[0], F_SETFL, O_NONBLOCK), 0);
  }
  void TearDown() override {
    ::close(fds_[0]);
    if (fds_[1] >= 0) ::close(fds_[1]);
  }
  std::string Drain() {
    std::string out;
    char buf[4096];
    for (ssize_t n; (n = ::read(fds_[0], buf, sizeof buf)) > 0;) out.append(buf, n);
    return out;
  }
  std::shared_ptr<spdlog::logger> Logger(std::size_t batch) {
    sink_ = std::make_shared<BatchedFdSink>(fds_[1], batch);
    auto log = std::make_shared<spdlog::logger>("test", sink_);
    log->set_pattern("%v");
    return log;
  }
  int fds_[2] = {-1, -1};
  std::shared_ptr<BatchedFdSink> sink_;
};

TEST_F(LogSinkTest, HoldsLinesUntilFlushedThenWritesThemInOrder) {
  auto log = Logger(4096);
  log->info("first");
  log->info("second");
  EXPECT_EQ(Drain(), "");
  log->flush();
  EXPECT_EQ(Drain(), "first\nsecond\n");
  log->flush();  // nothing left
  EXPECT_EQ(Drain(), "");
}

TEST_F(LogSinkTest, AFullBatchIsWrittenAsWholeLines) {
  auto log = Logger(25);
  log->info("line one, short");  // 16 bytes with its newline
  EXPECT_EQ(Drain(), "");
  log->info("line two, longer");  // 17 more would pass 25: the first goes out alone
  EXPECT_EQ(Drain(), "line one, short\n");
  log->info("a line longer than the whole batch");  // flushes the second, then itself
  EXPECT_EQ(Drain(), "line two, longer\na line longer than the whole batch\n");
}

TEST_F(LogSinkTest, WarningsAreWrittenAtOnceWhenTheLoggerFlushesOnThem) {
  auto log = Logger(4096);
  log->flush_on(spdlog::level::warn);
  log->info("request");
  EXPECT_EQ(Drain(), "");
  log->warn("transport");
  EXPECT_EQ(Drain(), "request\ntransport\n");
}

TEST_F(LogSinkTest, DestructionWritesWhatIsLeft) {
  auto log = Logger(4096);
  log->info("last words");
  log.reset();
  sink_.reset();
  EXPECT_EQ(Drain(), "last words\n");
}

TEST_F(LogSinkTest, AFailedWriteDropsTheBatchAndCountsIt) {
  auto log = Logger(4096);
  ::close(fds_[1]);
  fds_[1] = -1;  // the sink's descriptor is now closed: write(2) answers EBADF
  log->info("lost");
  log->flush();
  EXPECT_EQ(sink_->dropped_bytes(), 5u);
  log->info("also lost");
  log->flush();
  EXPECT_EQ(sink_->dropped_bytes(), 15u);
}

}  // namespace
}  // namespace screener::server
