// Same seed, same bytes (in any frame order, with any thread count, in memory and on disk);
// another seed, another street.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "listereo/core/kitti/raw_drive_writer.h"
#include "listereo/sim/generator.h"

using namespace listereo;
using namespace listereo::sim;
namespace fs = std::filesystem;

namespace {

SimConfig smallConfig(std::uint64_t seed, int threads = 0) {
  SimConfig c;
  c.seed = seed;
  c.frames = 4;
  c.camera = CameraOptions::kitti({414, 125});  // a third of KITTI: same field of view, 9x fewer rays
  c.lidar = LidarModel::hdl32();
  c.threads = threads;
  return c;
}

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  if (a.empty()) return true;
  return cv::norm(a.reshape(1), b.reshape(1), cv::NORM_INF) == 0;
}

void expectSameFrame(const SimFrame& a, const SimFrame& b) {
  EXPECT_EQ(a.frame.stamp_ns, b.frame.stamp_ns);
  EXPECT_TRUE(sameBytes(a.frame.left, b.frame.left));
  EXPECT_TRUE(sameBytes(a.frame.right, b.frame.right));
  EXPECT_TRUE(sameBytes(a.depth_dense, b.depth_dense));
  EXPECT_TRUE(sameBytes(a.frame.depth_gt, b.frame.depth_gt));
  EXPECT_TRUE(sameBytes(a.frame.depth_sparse, b.frame.depth_sparse));
  EXPECT_TRUE(sameBytes(a.surface_class, b.surface_class));
  EXPECT_EQ(a.frame.scan.xyzi, b.frame.scan.xyzi);  // float for float
  EXPECT_EQ(a.frame.scan.ring, b.frame.scan.ring);
}

std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::map<std::string, std::string> treeBytes(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = fileBytes(e.path());
  return out;
}

}  // namespace

TEST(SimDeterminism, SameSeedGivesByteIdenticalFramesInAnyOrderAndThreadCount) {
  const Generator a(smallConfig(42, 1)), b(smallConfig(42, 2));
  EXPECT_EQ(a.scene().primitives.size(), b.scene().primitives.size());
  const SimFrame b3 = b.frame(3), b0 = b.frame(0);  // b renders out of order, on two threads
  expectSameFrame(a.frame(0), b0);
  expectSameFrame(a.frame(3), b3);
  EXPECT_GT(b3.frame.scan.size(), 1000u);
}

TEST(SimDeterminism, DifferentSeedsGiveDifferentStreets) {
  const Generator a(smallConfig(1)), b(smallConfig(2));
  const auto& pa = a.scene().primitives;
  const auto& pb = b.scene().primitives;
  // Not the same street moved a bit: layouts and counts differ.
  EXPECT_TRUE(pa.size() != pb.size() || a.scene().buildings != b.scene().buildings ||
              a.scene().parked_cars != b.scene().parked_cars);
  EXPECT_NE(a.scene().road.lane_width, b.scene().road.lane_width);
  const SimFrame fa = a.frame(0), fb = b.frame(0);
  cv::Mat diff;
  cv::absdiff(fa.frame.left, fb.frame.left, diff);
  EXPECT_GT(cv::mean(diff)[0], 10.0) << "the two streets look alike";
  EXPECT_NE(fa.frame.scan.size(), fb.frame.scan.size());
  // The drive differs too: another speed.
  EXPECT_NE(a.trajectory().speed, b.trajectory().speed);
}

TEST(SimDeterminism, KittiFoldersOfTheSameSeedAreByteIdentical) {
  const fs::path root = fs::path(::testing::TempDir()) / "listereo_sim_determinism";
  fs::remove_all(root);
  for (const char* run : {"a", "b"}) {
    const Generator g(smallConfig(9));
    KittiRawDriveWriter w((root / run).string(), "drive", g.rig());
    for (int i = 0; i < 2; ++i) w.write(g.frame(i).frame);
    w.close();
  }
  const auto a = treeBytes(root / "a"), b = treeBytes(root / "b");
  ASSERT_EQ(a.size(), 17u);  // 2 calibration files, 2 frames x 5 data files, 5 timestamp files
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs";
  }
  fs::remove_all(root);
}
