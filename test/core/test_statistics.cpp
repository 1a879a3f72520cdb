#include <gtest/gtest.h>

#include <cmath>

#include "listereo/core/statistics.h"

using listereo::percentile;

TEST(Percentile, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> v{40, 10, 30, 20};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 10);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 40);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 25);       // between 20 and 30
  EXPECT_DOUBLE_EQ(percentile(v, 0.9), 37);       // position 2.7
  EXPECT_DOUBLE_EQ(percentile({7}, 0.95), 7);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}
