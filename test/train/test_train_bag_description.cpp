#include <gtest/gtest.h>

#include "listereo/train/bag_samples.h"

using listereo::train::describeBags;

// The shipped model's list names its two real bags 40 times each: the report's "trained on" line
// lists each bag once, with its frames and the repetition.
TEST(BagDescription, EachBagOnceWithItsCount) {
  std::vector<std::pair<std::string, std::size_t>> listed;
  for (int i = 0; i < 40; ++i) {
    listed.emplace_back("kitti_object.bag", 1);
    listed.emplace_back("kitti_0023.bag", 7);
  }
  listed.emplace_back("street_0.bag", 120);
  EXPECT_EQ(describeBags(listed), "kitti_object.bag (1 frame, x40), kitti_0023.bag (7 frames, x40), street_0.bag (120 frames)");
  EXPECT_EQ(describeBags({}), "");
}
