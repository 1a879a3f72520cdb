// Frame lists of KITTI raw drives and the paper's random split (core/kitti/split.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/split.h"
#include "common/error_of.h"
#include "common/temp_dir.h"

using namespace listereo;
namespace fs = std::filesystem;

TEST(KittiSplit, ListsAndThePapersRandomSplit) {
  test::TempDir dir;
  std::ofstream(dir / "r.txt") << "2011_09_26_drive_0001_sync 3 r\n";
  EXPECT_NE(test::errorOf([&] { readKittiFrameList(dir / "r.txt"); }).find("r.txt:1: names the right camera"),
            std::string::npos);
  std::ofstream(dir / "bad.txt") << "\n2011_09_26_drive_0001_sync\n";
  EXPECT_NE(test::errorOf([&] { readKittiFrameList(dir / "bad.txt"); }).find("bad.txt:2: expected"), std::string::npos);

  // A val folder of the depth benchmark: 2 drives, 10 annotated frames.
  for (const auto& [drive, n] : {std::pair{"2011_09_26_drive_0002_sync", 6}, std::pair{"2011_10_03_drive_0047_sync", 4}}) {
    const fs::path gt = dir.path() / "val" / drive / "proj_depth/groundtruth/image_02";
    fs::create_directories(gt);
    for (int i = 0; i < n; ++i) writeDepthPng((gt / ("000000000" + std::to_string(i) + ".png")).string(), cv::Mat::zeros(4, 4, CV_32FC1));
  }
  const auto all = listAnnotatedFrames(dir / "val");
  ASSERT_EQ(all.size(), 10u);
  const auto a = randomSplit(all, {6, 3}, 0), b = randomSplit(all, {6, 3}, 0), c = randomSplit(all, {6, 3}, 1);
  EXPECT_EQ(a, b);  // deterministic
  EXPECT_NE(a, c);
  ASSERT_EQ(a[0].size(), 6u);
  for (const auto& f : a[1]) EXPECT_EQ(std::count(a[0].begin(), a[0].end(), f), 0);  // disjoint
  writeKittiFrameList(dir / "test.txt", a[0]);
  EXPECT_EQ(readKittiFrameList(dir / "test.txt"), a[0]);
  EXPECT_NE(test::errorOf([&] { randomSplit(all, {8, 3}, 0); }).find("parts of 11 frames from only 10"),
            std::string::npos);
}
