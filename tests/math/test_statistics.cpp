// The reports' order statistics (math/statistics.hpp).
#include <gtest/gtest.h>

#include "poegrasp/math/statistics.hpp"

using namespace poegrasp;

TEST(Statistics, MedianOfOddEvenAndNoValues) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({}), 0.0);
}

TEST(Statistics, NearestRankPercentile) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);  // unsorted on purpose
  EXPECT_EQ(nearestRankPercentile(v, 0.95), 19.0);  // ceil(0.95 * 20) = 19th smallest
  EXPECT_EQ(nearestRankPercentile(v, 1.0), 20.0);
  EXPECT_EQ(nearestRankPercentile(v, 0.01), 1.0);
  EXPECT_EQ(nearestRankPercentile({7.0}, 0.95), 7.0);
  EXPECT_EQ(nearestRankPercentile({}, 0.95), 0.0);
}
