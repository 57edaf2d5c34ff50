// The one percentile every timing figure uses: interpolated between ranks, the extremes at 0 and 100.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/stats.hpp"

namespace neuroloco {
namespace {

TEST(Percentile, InterpolatesBetweenRanksWhateverTheOrder) {
  const std::vector<double> v{40, 10, 30, 20, 50};  // sorted: 10 20 30 40 50
  EXPECT_DOUBLE_EQ(percentile(v, 0), 10);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 30);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 50);
  EXPECT_DOUBLE_EQ(percentile(v, 25), 20);
  EXPECT_DOUBLE_EQ(percentile(v, 90), 46);  // rank 3.6: 40 + 0.6 * 10
  EXPECT_DOUBLE_EQ(percentile({7}, 99), 7);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
  EXPECT_DOUBLE_EQ(percentile(v, 150), 50);  // clamped
}

}  // namespace
}  // namespace neuroloco
