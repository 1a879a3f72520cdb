// The KITTI folder the generator writes reads back through the core loaders (and the KITTI
// importer's drive reader) as the frames that were in memory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/raw_drive.h"
#include "listereo/core/kitti/raw_drive_writer.h"
#include "listereo/core/kitti/timestamps.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/sim/generator.h"
#include "listereo/sim/sim_command_line.h"

using namespace listereo;
using namespace listereo::sim;
namespace fs = std::filesystem;

namespace {

struct Written {
  fs::path date;
  std::string drive;
  StereoLidarRig rig;
  Eigen::Vector3d left_offset;
  std::vector<SimFrame> frames;
};

Written writeDrive(const std::string& name, GroundTruth gt) {
  SimConfig c;
  c.seed = 21;
  c.frames = 3;
  c.camera = CameraOptions::kitti({621, 188});
  c.lidar = LidarModel::vlp16();
  c.ground_truth = gt;
  const Generator g(c);
  Written w;
  w.date = fs::path(::testing::TempDir()) / ("listereo_sim_" + name);
  fs::remove_all(w.date);
  w.drive = kittiDriveName(c);
  w.rig = g.rig();
  KittiRawDriveWriter writer(w.date.string(), w.drive, g.rig(), c.rate_hz, kittiLikeLeftOffset(c.camera));
  w.left_offset = kittiLikeLeftOffset(c.camera);
  for (int i = 0; i < c.frames; ++i) {
    w.frames.push_back(g.frame(i));
    writer.write(w.frames.back().frame);
  }
  writer.close();
  return w;
}

double maxDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

}  // namespace

TEST(SimKittiFolder, ReadsBackWithTheCoreLoaders) {
  const Written w = writeDrive("readback", GroundTruth::SemiDense);
  EXPECT_EQ(w.drive, "2011_09_26_drive_0021_sync");
  Eigen::Vector3d left_offset;
  const StereoLidarRig c = loadKittiRawCalib((w.date / "calib_cam_to_cam.txt").string(),
                                             (w.date / "calib_velo_to_cam.txt").string(), &left_offset);
  EXPECT_EQ(c.camera.size, w.rig.camera.size);
  EXPECT_DOUBLE_EQ(c.camera.fx, w.rig.camera.fx);
  EXPECT_DOUBLE_EQ(c.camera.cx, w.rig.camera.cx);
  EXPECT_DOUBLE_EQ(c.camera.cy, w.rig.camera.cy);
  EXPECT_NEAR(c.camera.baseline, w.rig.camera.baseline, 1e-12);
  EXPECT_NEAR((left_offset - w.left_offset).norm(), 0, 1e-12);
  EXPECT_NEAR(left_offset.x(), kKittiCam2Offset, 1e-12);
  EXPECT_LT((c.T_cam_lidar.matrix() - w.rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-12);

  const fs::path drive = w.date / w.drive;
  for (std::size_t i = 0; i < w.frames.size(); ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%010zu", i);
    const StereoLidarFrame& f = w.frames[i].frame;
    EXPECT_EQ(maxDiff(cv::imread((drive / "image_02/data" / (std::string(name) + ".png")).string()), f.left), 0);
    EXPECT_EQ(maxDiff(cv::imread((drive / "image_03/data" / (std::string(name) + ".png")).string()), f.right), 0);
    EXPECT_EQ(readVelodyneBin((drive / "velodyne_points/data" / (std::string(name) + ".bin")).string()).xyzi,
              f.scan.xyzi);
    // 16-bit PNGs hold depth * 256: within half a step, and empty stays empty.
    for (const auto& [folder, depth] : {std::pair{"proj_depth/groundtruth/image_02", &f.depth_gt},
                                        std::pair{"proj_depth/velodyne_raw/image_02", &f.depth_sparse}}) {
      const cv::Mat back = readDepthPng((drive / folder / (std::string(name) + ".png")).string());
      EXPECT_LE(maxDiff(back, *depth), 0.5 / 256 + 1e-6) << folder;
      EXPECT_EQ(cv::countNonZero(back), cv::countNonZero(*depth)) << folder;
    }
  }
  const auto stamps = readKittiTimestamps((drive / "image_02/timestamps.txt").string());
  ASSERT_EQ(stamps.size(), w.frames.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) EXPECT_EQ(stamps[i], w.frames[i].frame.stamp_ns);
  EXPECT_EQ(stamps[1] - stamps[0], 100000000);  // 10 Hz
  EXPECT_EQ(readKittiTimestamps((drive / "velodyne_points/timestamps_start.txt").string())[0], stamps[0] - 50000000);
  EXPECT_EQ(readKittiTimestamps((drive / "image_03/timestamps.txt").string()), stamps);
}

TEST(SimKittiFolder, OpensAsARawDriveForTheImporter) {
  const Written w = writeDrive("importer", GroundTruth::Dense);
  const KittiRawDrive d = openKittiRawDrive((w.date / w.drive).string());
  EXPECT_EQ(d.frames, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(d.has_scans);
  EXPECT_FALSE(d.groundtruth_dir.empty());
  EXPECT_FALSE(d.velodyne_raw_dir.empty());
  const StereoLidarFrame f = loadKittiRawFrame(d, 2);
  EXPECT_EQ(f.stamp_ns, w.frames[2].frame.stamp_ns);
  EXPECT_EQ(maxDiff(f.left, w.frames[2].frame.left), 0);
  EXPECT_EQ(f.scan.xyzi, w.frames[2].frame.scan.xyzi);
  // --gt dense put the dense depth into proj_depth/groundtruth.
  EXPECT_LE(maxDiff(f.depth_gt, w.frames[2].depth_dense), 0.5 / 256 + 1e-6);
}

TEST(SimKittiFolder, ClearErrors) {
  SimConfig c;
  c.frames = 1;
  c.camera = CameraOptions::kitti({64, 32});
  const Generator g(c);
  const fs::path dir = fs::path(::testing::TempDir()) / "listereo_sim_errors";
  fs::remove_all(dir);
  KittiRawDriveWriter w(dir.string(), "drive", g.rig());
  StereoLidarFrame f = g.frame(0).frame;
  f.left = cv::Mat::zeros(10, 10, CV_8UC3);
  try {
    w.write(f);
    FAIL() << "a wrong image size must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left image is 10x10"), std::string::npos) << e.what();
  }
  EXPECT_THROW(KittiRawDriveWriter(dir.string(), "a/b", g.rig()), std::invalid_argument);
  // A date folder that is a file cannot hold a drive.
  std::ofstream((dir / "file").string()) << "x";
  EXPECT_THROW(KittiRawDriveWriter((dir / "file").string(), "drive", g.rig()), std::runtime_error);
  fs::remove_all(dir);
}
