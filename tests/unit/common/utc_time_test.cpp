#include "common/utc_time.h"

#include <gtest/gtest.h>

namespace screener {
namespace {

TEST(UtcTime, FormatsMillisecondsAsUtcToTheSecond) {
  EXPECT_EQ(FormatUtcMs(0), "1970-01-01T00:00:00Z");
  EXPECT_EQ(FormatUtcMs(1'766'014'827'999), "2025-12-17T23:40:27Z");  // rounded down
  EXPECT_EQ(FormatUtcMs(1'766'014'827'000, ' '), "2025-12-17 23:40:27Z");
}

}  // namespace
}  // namespace screener
