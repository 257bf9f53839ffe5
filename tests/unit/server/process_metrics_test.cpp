#include "server/process_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace screener::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class ProcessMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        std::filesystem::temp_directory_path() /
        ("process-metrics-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(root_ / "self" / "fd");
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  void Write(const std::string& rel, const std::string& text) {
    std::ofstream(root_ / rel) << text;
  }
  ProcFiles Files() const {
    return {(root_ / "self").string(), (root_ / "stat").string(), 100, 4096};
  }
  std::filesystem::path root_;
};

// proc(5): utime (14) 250 ticks, stime (15) 50, starttime (22) 1000 ticks,
// vsize (23) 8192000 bytes, rss (24) 300 pages. The command name holds a
// space and a ')' to check that fields are counted after the last ')'.
constexpr char kStat[] =
    "4242 (screener (x) srv) S 1 4242 4242 0 -1 4194560 100 0 0 0 250 50 0 0 20 0 6 0 1000 "
    "8192000 300 18446744073709551615 1 1 0 0 0 0 0 0 0 0 0 0 17 1 0 0 0 0 0\n";

TEST_F(ProcessMetricsTest, ReadsTheProcFiles) {
  Write("self/stat", kStat);
  Write("stat", "cpu  1 2 3\nintr 5\nbtime 1700000000\nprocesses 9\n");
  Write("self/limits", "Limit Soft Limit Hard Limit Units\nMax open files 1024 4096 files\n");
  for (const char* fd : {"0", "1", "2"}) Write(std::string("self/fd/") + fd, "");
  const std::string m = ProcessMetricsText(Files());
  EXPECT_THAT(m,
              HasSubstr("# TYPE process_cpu_seconds_total counter\nprocess_cpu_seconds_total 3\n"));
  EXPECT_THAT(m, HasSubstr("\nprocess_resident_memory_bytes 1228800\n"));
  EXPECT_THAT(m, HasSubstr("\nprocess_virtual_memory_bytes 8192000\n"));
  EXPECT_THAT(m, HasSubstr("\nprocess_start_time_seconds 1700000010\n"));
  EXPECT_THAT(m, HasSubstr("\nprocess_open_fds 3\n"));
  EXPECT_THAT(m, HasSubstr("\nprocess_max_fds 1024\n"));
}

TEST_F(ProcessMetricsTest, AMissingOrDamagedFileLeavesOnlyItsMetricsOut) {
  Write("self/stat", "4242 (srv) S 1 2\n");  // too few fields
  const std::string m = ProcessMetricsText(Files());
  EXPECT_THAT(m, Not(HasSubstr("process_cpu_seconds_total")));
  EXPECT_THAT(m, Not(HasSubstr("process_start_time_seconds")));
  EXPECT_THAT(m, Not(HasSubstr("process_max_fds")));
  EXPECT_THAT(m, HasSubstr("process_open_fds 0\n"));
}

TEST_F(ProcessMetricsTest, TheRealProcHasEveryMetric) {
  const std::string m = ProcessMetricsText();
  for (const char* name : {"process_cpu_seconds_total", "process_resident_memory_bytes",
                           "process_start_time_seconds", "process_open_fds"})
    EXPECT_THAT(m, HasSubstr(std::string("\n") + name + " ")) << name;
}

}  // namespace
}  // namespace screener::server
