// The KITTI importer and the kitti_to_bag tool: the real drive 0023 and object frame, synthetic
// drives with scans and ground truth, split lists, and bad input that must leave no bag behind.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/object.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/raw_drive.h"
#include "listereo/core/kitti/raw_drive_writer.h"
#include "listereo/core/kitti/timestamps.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/projection.h"
#include "listereo/rosio/bag_frame_reader.h"
#include "listereo/rosio/conversions.h"
#include "listereo/rosio/kitti_import.h"
#include "common/test_util.h"

using namespace listereo;
using namespace listereo::rosio;
const listereo::rosio::BagNames& names = listereo::rosio::kKitti2BagNames;
namespace fs = std::filesystem;

namespace {

const std::string kData = LISTEREO_TEST_DATA;
const std::string kDrive = kData + "/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync";

std::map<std::string, std::vector<std::int64_t>> stampsPerTopic(const std::string& bag_path) {
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<std::string, std::vector<std::int64_t>> out;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) out[m.getTopic()].push_back(nsFromRosTime(m.getTime()));
  return out;
}

/// A synthetic raw drive with scans; ground truth on the frames >= 1 (KITTI leaves some out).
StereoLidarSequence syntheticDrive(const std::string& date_dir, const std::string& drive, int n, std::int64_t t0) {
  StereoLidarSequence seq;
  seq.rig = test::smallRig();
  for (int k = 0; k < n; ++k) {
    seq.frames.push_back(test::smallFrame(seq.rig, k, t0 + k * 100000000, /*rings=*/false));
    if (k == 0) seq.frames.back().depth_gt.release();
  }
  KittiRawDriveWriter writer(date_dir, drive, seq.rig);
  for (const StereoLidarFrame& f : seq.frames) writer.write(f);
  writer.close();
  return seq;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// kitti_to_bag's exit code with `args`, its stdout and stderr in `log`.
int runKittiToBag(const std::string& args, const std::string& log) {
  const int status = std::system((std::string(KITTI_TO_BAG) + " " + args + " >" + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool folderHasNoBag(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".bag") != std::string::npos) return false;
  }
  return true;
}

}  // namespace

TEST(KittiImport, Drive0023HoldsSevenSyncedFramesWithTheOriginalStamps) {
  test::TempDir dir;
  const ImportReport r = importKittiRawDrive(openKittiRawDrive(kDrive), dir / "0023.bag");
  EXPECT_EQ(r.frames, 7u);
  EXPECT_EQ(r.with_scan, 0u);
  EXPECT_EQ(r.with_sparse_depth, 7u);
  EXPECT_EQ(r.with_ground_truth, 0u);

  const std::vector<std::int64_t> original = readKittiTimestamps(kDrive + "/image_02/timestamps.txt");
  const std::vector<std::int64_t> first7(original.begin(), original.begin() + 7);
  const auto stamps = stampsPerTopic(dir / "0023.bag");
  for (const char* topic : {names.left_image, names.left_info, names.right_image, names.right_info,
                            names.depth_sparse})
    EXPECT_EQ(stamps.at(topic), first7) << topic;
  EXPECT_EQ(stamps.count(names.cloud), 0u);  // the bundled drive has no .bin scans
  EXPECT_EQ(stamps.at(names.tf_static).size(), 1u);

  // The project's reader syncs all 7, with the sparse depth image as the LiDAR input.
  std::vector<std::int64_t> read_stamps;
  BagFrameReader().read(dir / "0023.bag", [&](const StereoLidarFrame& f, const StereoLidarRig& c) {
    const int i = static_cast<int>(read_stamps.size());
    read_stamps.push_back(f.stamp_ns);
    char name[32];
    std::snprintf(name, sizeof(name), "/%010d.png", i);
    const cv::Mat png = readDepthPng(kDrive + "/proj_depth/velodyne_raw/image_02" + name);
    EXPECT_EQ(cv::norm(f.depth_sparse, png, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(f.left, cv::imread(kDrive + "/image_02/data" + name), cv::NORM_INF), 0.0);
    EXPECT_NEAR(c.camera.baseline, 0.5327, 1e-4);
  });
  EXPECT_EQ(read_stamps, first7);
}

TEST(KittiImport, ObjectFrameCloudProjectsThroughTheBagsTfAndCameraInfo) {
  test::TempDir dir;
  const auto files = listKittiObjectFrames(kData + "/kitti_object");
  importKittiObjectFrames(files, dir / "object.bag");

  // Straight from calib.txt.
  const cv::Mat left = cv::imread(kData + "/kitti_object/left.png");
  const StereoLidarRig rig = loadKittiObjectCalib(kData + "/kitti_object/calib.txt", left.size());
  const LidarScan scan = readVelodyneBin(kData + "/kitti_object/lidar.bin");
  const SparseDepth expected =
      projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar, rig.camera);

  // From the bag alone: the cloud, tf_static through tf2, and the camera_info pair.
  rosbag::Bag bag(dir / "object.bag", rosbag::bagmode::Read);
  tf2::BufferCore tf;
  sensor_msgs::CameraInfoConstPtr left_info, right_info;
  sensor_msgs::PointCloud2ConstPtr cloud;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (auto t = m.instantiate<tf2_msgs::TFMessage>())
      for (const auto& x : t->transforms) tf.setTransform(x, "test", true);
    if (m.getTopic() == names.left_info) left_info = m.instantiate<sensor_msgs::CameraInfo>();
    if (m.getTopic() == names.right_info) right_info = m.instantiate<sensor_msgs::CameraInfo>();
    if (m.getTopic() == names.cloud) cloud = m.instantiate<sensor_msgs::PointCloud2>();
  }
  ASSERT_TRUE(left_info && right_info && cloud);
  EXPECT_EQ(nsFromRosTime(cloud->header.stamp), kObjectStamp0);
  const Eigen::Isometry3d T = tf2::transformToEigen(
      tf.lookupTransform(left_info->header.frame_id, cloud->header.frame_id, ros::Time(0)));
  const SparseDepth from_bag =
      projectToSparseDepth(pointBufferFromCloud(*cloud), T, stereoCameraFromInfos(*left_info, *right_info));

  // Every point lands at the same depth and pixel position, in double precision.
  const StereoCamera bag_camera = stereoCameraFromInfos(*left_info, *right_info);
  std::size_t in_front = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p(scan.xyzi[4 * i], scan.xyzi[4 * i + 1], scan.xyzi[4 * i + 2]);
    const Eigen::Vector3d a = rig.T_cam_lidar * p, b = T * p;
    if (a.z() < 1.0) continue;
    ++in_front;
    ASSERT_NEAR(b.z(), a.z(), 1e-4) << "point " << i;
    ASSERT_NEAR(bag_camera.fx * b.x() / b.z() + bag_camera.cx, rig.camera.fx * a.x() / a.z() + rig.camera.cx, 1e-3);
    ASSERT_NEAR(bag_camera.fy * b.y() / b.z() + bag_camera.cy, rig.camera.fy * a.y() / a.z() + rig.camera.cy, 1e-3);
  }
  EXPECT_GT(in_front, 40000u);
  // So the sparse depth maps agree within 1e-4 m, except where a point lies within rounding of a
  // pixel border (the bag's rotation is a unit quaternion; calib.txt's R0_rect * Tr_velo_to_cam is
  // orthonormal to 1e-7 only): 2 of 17,781 pixels here.
  EXPECT_GT(expected.counts.in_image, 15000u);
  const int differing = cv::countNonZero(cv::abs(from_bag.depth - expected.depth) > 1e-4);
  EXPECT_LE(differing, 5) << "of " << expected.counts.in_image;
  EXPECT_LE(std::abs(static_cast<long>(from_bag.counts.in_image) - static_cast<long>(expected.counts.in_image)), 2);

  // The reader agrees (T_cam_lidar and camera) for the tool's bag.
  const StereoLidarSequence seq = BagFrameReader().readSequence(dir / "object.bag");
  ASSERT_EQ(seq.frames.size(), 1u);
  EXPECT_EQ(seq.frames[0].scan.xyzi, scan.xyzi);
  EXPECT_LT((seq.rig.T_cam_lidar.matrix() - rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(KittiImport, DriveWithScansAndGroundTruth) {
  test::TempDir dir;
  const StereoLidarSequence seq = syntheticDrive(dir / "2011_09_26", "2011_09_26_drive_0001_sync", 4, 1317043079287203584);
  const KittiRawDrive d = openKittiRawDrive(dir / "2011_09_26/2011_09_26_drive_0001_sync");
  std::vector<ImportProgress> progress;
  KittiImportOptions o;
  o.progress = [&](const ImportProgress& p) { progress.push_back(p); };
  const ImportReport r = importKittiRawDrive(d, dir / "d1.bag", {3, 1, 2}, o);  // a subset, any order
  EXPECT_EQ(r.frames, 3u);
  EXPECT_EQ(r.with_scan, 3u);
  EXPECT_EQ(r.with_ground_truth, 3u);
  ASSERT_EQ(progress.size(), 3u);
  EXPECT_EQ(progress.back().done, 3u);
  EXPECT_EQ(progress.back().total, 3u);

  const StereoLidarSequence back = BagFrameReader().readSequence(dir / "d1.bag");
  ASSERT_EQ(back.frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(back.frames[k].stamp_ns, seq.frames[k + 1].stamp_ns);
    EXPECT_EQ(back.frames[k].scan.xyzi, seq.frames[k + 1].scan.xyzi);
    EXPECT_FALSE(back.frames[k].depth_gt.empty());
  }
  EXPECT_LT((back.rig.T_cam_lidar.matrix() - seq.rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NE(test::errorOf([&] { importKittiRawDrive(d, dir / "x.bag", {9}); }).find("has no frame 9"),
            std::string::npos);
}

TEST(KittiImport, FailuresLeaveNoBag) {
  test::TempDir dir;
  fs::copy(kData + "/kitti_raw/2011_09_26", dir / "2011_09_26", fs::copy_options::recursive);
  const std::string drive = dir / "2011_09_26/2011_09_26_drive_0023_sync";
  fs::create_directories(dir / "out");
  // A frame that cannot be read half way through the drive.
  std::ofstream(drive + "/image_03/data/0000000003.png") << "not a png";
  std::string msg = test::errorOf([&] { importKittiRawDrive(openKittiRawDrive(drive), dir / "out/0023.bag"); });
  EXPECT_NE(msg.find("cannot read image"), std::string::npos) << msg;
  EXPECT_NE(msg.find("image_03/data/0000000003.png"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_empty(dir / "out"));

  // An interrupted import (the tool's Ctrl-C handler throws from the progress callback).
  fs::copy(kData + "/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync/image_03/data/0000000003.png",
           drive + "/image_03/data/0000000003.png", fs::copy_options::overwrite_existing);
  KittiImportOptions stop;
  stop.progress = [](const ImportProgress& p) {
    if (p.done == 2) throw std::runtime_error("interrupted");
  };
  EXPECT_EQ(test::errorOf([&] { importKittiRawDrive(openKittiRawDrive(drive), dir / "out/0023.bag", {}, stop); }),
            "interrupted");
  EXPECT_TRUE(fs::is_empty(dir / "out"));

  // No LiDAR data at all.
  fs::remove_all(drive + "/proj_depth");
  msg = test::errorOf([&] { importKittiRawDrive(openKittiRawDrive(drive), dir / "out/0023.bag"); });
  EXPECT_NE(msg.find("has neither velodyne_points/data nor proj_depth/velodyne_raw"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_empty(dir / "out"));

  // Object frames of two calibrations in one bag.
  fs::create_directories(dir / "obj");
  for (const char* sub : {"image_2", "image_3", "velodyne", "calib"}) fs::create_directories(dir.path() / "obj" / sub);
  for (const char* id : {"000001", "000002"}) {
    const std::string i(id);
    fs::copy(kData + "/kitti_object/left.png", dir / ("obj/image_2/" + i + ".png"));
    fs::copy(kData + "/kitti_object/right.png", dir / ("obj/image_3/" + i + ".png"));
    fs::copy(kData + "/kitti_object/lidar.bin", dir / ("obj/velodyne/" + i + ".bin"));
    fs::copy(kData + "/kitti_object/calib.txt", dir / ("obj/calib/" + i + ".txt"));
  }
  {
    std::ifstream in(dir / "obj/calib/000002.txt");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("-2.717806000000e-01"), 19, "-3.000000000000e-01");  // LiDAR 3 cm lower
    std::ofstream(dir / "obj/calib/000002.txt") << text;
  }
  msg = test::errorOf([&] { importKittiObjectFrames(listKittiObjectFrames(dir / "obj"), dir / "out/obj.bag"); });
  EXPECT_NE(msg.find("KITTI object frame 000002"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has another calibration than frame 000001"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_empty(dir / "out"));
  EXPECT_EQ(importKittiObjectFrames(listKittiObjectFrames(dir / "obj", {"000001"}), dir / "out/obj.bag").frames, 1u);
}

TEST(KittiImport, SplitListsBecomeOneBagPerDrive) {
  test::TempDir dir;
  const std::string root = dir / "raw";
  syntheticDrive(root + "/2011_09_26", "2011_09_26_drive_0001_sync", 5, 1317043079000000000);
  syntheticDrive(root + "/2011_09_28", "2011_09_28_drive_0002_sync", 3, 1317216000000000000);
  std::ofstream(dir / "test.txt") << "# the test part\n"
                                     "2011_09_26_drive_0001_sync 0000000004\n"
                                     "2011_09_26/2011_09_26_drive_0001_sync 1 l\n"
                                     "val/2011_09_28_drive_0002_sync/proj_depth/groundtruth/image_02/0000000002.png\n";
  std::ofstream(dir / "val.txt") << "2011_09_26_drive_0001_sync 0000000002\n";
  const auto reports = importKittiSplits(root, {dir / "test.txt", dir / "val.txt"}, dir / "bags");
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[0].bag, dir / "bags/test/2011_09_26_drive_0001_sync.bag");
  EXPECT_EQ(reports[0].frames, 2u);
  EXPECT_EQ(reports[1].bag, dir / "bags/test/2011_09_28_drive_0002_sync.bag");
  EXPECT_EQ(reports[2].bag, dir / "bags/val/2011_09_26_drive_0001_sync.bag");
  const auto seq = BagFrameReader().readSequence(reports[0].bag);
  ASSERT_EQ(seq.frames.size(), 2u);
  EXPECT_EQ(seq.frames[0].stamp_ns, 1317043079000000000 + 100000000);  // frame 1 before frame 4
  EXPECT_EQ(seq.frames[1].stamp_ns, 1317043079000000000 + 400000000);

  // Everything is checked before the first bag is written.
  std::ofstream(dir / "bad.txt") << "2011_09_26_drive_0001_sync 1\n2011_09_28_drive_0002_sync 7\n";
  const std::string msg = test::errorOf([&] { importKittiSplits(root, {dir / "bad.txt"}, dir / "bags2"); });
  EXPECT_NE(msg.find("bad.txt: frame 7 of 2011_09_28_drive_0002_sync is not in"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "bags2"));
}

TEST(KittiToBagTool, ConvertsAndFailsCleanly) {
  test::TempDir dir;
  const auto run = [&](const std::string& args) { return runKittiToBag(args, dir / "log.txt"); };
  const auto log = [&] { return readText(dir / "log.txt"); };
  ASSERT_EQ(run("raw " + kDrive + " -o " + (dir / "0023.bag") + " --compression lz4"), 0) << log();
  EXPECT_NE(log().find("wrote " + (dir / "0023.bag") + ": 7 frames (0 with a scan, 7 with sparse depth"),
            std::string::npos)
      << log();
  EXPECT_NE(log().find("7/7 frames (100%)"), std::string::npos) << log();  // progress
  EXPECT_EQ(BagFrameReader().readSequence(dir / "0023.bag").frames.size(), 7u);

  ASSERT_EQ(run("object " + kData + "/kitti_object -o " + (dir / "object.bag")), 0) << log();
  EXPECT_EQ(BagFrameReader().readSequence(dir / "object.bag").frames.size(), 1u);
  EXPECT_EQ(log().find("warning"), std::string::npos) << log();

  // A 0-byte scan is written (an empty cloud), with a warning that names it.
  fs::copy(kData + "/kitti_object", dir / "empty_scan", fs::copy_options::recursive);
  std::ofstream(dir / "empty_scan/lidar.bin", std::ios::trunc).close();
  ASSERT_EQ(run("object " + (dir / "empty_scan") + " -o " + (dir / "empty_scan.bag")), 0) << log();
  EXPECT_NE(log().find("kitti_to_bag: warning: 1 of 1 frames in " + (dir / "empty_scan.bag") +
                       " have an empty scan (0 points, a 0-byte .bin): their clouds are empty, the node gets no LiDAR "
                       "there: " + (dir / "empty_scan/lidar.bin")),
            std::string::npos)
      << log();

  fs::create_directories(dir / "out");
  EXPECT_EQ(run("raw " + kDrive + " -o " + (dir / "out/x.bag") + " --frames 2-9"), 1);
  EXPECT_NE(log().find("kitti_to_bag: --frames: 9 is past the last frame of " + kDrive + " (6; its image_02/data holds 7 "
                       "frames)"),
            std::string::npos)
      << log();
  EXPECT_EQ(run("raw /nonexistent -o " + (dir / "out/x.bag")), 1);
  EXPECT_EQ(run("raw " + kDrive + " -o " + (dir / "out/x.bag") + " --compression zip"), 1);
  EXPECT_NE(log().find("--compression must be none, lz4 or bz2"), std::string::npos) << log();
  EXPECT_EQ(run("convert " + kDrive), 2);  // usage
  EXPECT_TRUE(folderHasNoBag(dir / "out"));
}

// Numbers are checked against the drive before a range is expanded (4294967296 wrapped to frame 0; 0-2147483647
// ended in std::bad_alloc), and a list name may not leave --out-dir.
TEST(KittiToBagTool, RefusesFramesPastTheDriveAndNamesOutsideTheOutputFolder) {
  test::TempDir dir;
  const auto run = [&](const std::string& args) { return runKittiToBag(args, dir / "log.txt"); };
  const auto log = [&] { return readText(dir / "log.txt"); };
  fs::create_directories(dir / "out");
  for (const std::string frames : {"4294967296", "0-2147483647", "3,18446744073709551616"}) {
    EXPECT_EQ(run("raw " + kDrive + " -o " + (dir / "out/x.bag") + " --frames " + frames), 1) << frames;
    EXPECT_NE(log().find("kitti_to_bag: --frames: "), std::string::npos) << log();
    EXPECT_EQ(log().find("bad_alloc"), std::string::npos) << log();
  }
  EXPECT_NE(log().find("is not a non-negative integer"), std::string::npos) << log();  // past 2^64
  EXPECT_TRUE(folderHasNoBag(dir / "out"));

  const fs::path gt = dir.path() / "val/2011_09_26_drive_0002_sync/proj_depth/groundtruth/image_02";
  fs::create_directories(gt);
  for (int i = 0; i < 4; ++i) writeDepthPng((gt / ("000000000" + std::to_string(i) + ".png")).string(), cv::Mat::zeros(4, 4, CV_32FC1));
  fs::create_directories(dir / "a/b/lists");
  EXPECT_EQ(run("make-split --depth-root " + (dir / "val") + " --out-dir " + (dir / "a/b/lists") +
                " --sizes 2,2 --names ok,../../escaped"),
            1);
  EXPECT_NE(log().find("kitti_to_bag: --names: list name \"../../escaped\" is not a plain file name"), std::string::npos)
      << log();
  EXPECT_FALSE(fs::exists(dir / "escaped.txt"));
  EXPECT_FALSE(fs::exists(dir / "a/b/lists/ok.txt")) << "checked before anything is written";
  ASSERT_EQ(run("make-split --depth-root " + (dir / "val") + " --out-dir " + (dir / "a/b/lists") +
                " --sizes 2,2 --names ok,also_ok"),
            0)
      << log();
  EXPECT_TRUE(fs::exists(dir / "a/b/lists/also_ok.txt"));
}
