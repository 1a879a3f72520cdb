// KITTI folders (ROS-free, core): timestamps, the real drive 0023, object frames, and the
// raw-drive writer the synthetic generator uses, read back by the importer's reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/object.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/raw_drive.h"
#include "listereo/core/kitti/raw_drive_writer.h"
#include "listereo/core/kitti/timestamps.h"
#include "common/test_util.h"

using namespace listereo;
namespace fs = std::filesystem;

namespace {

const std::string kData = LISTEREO_TEST_DATA;
const std::string kDrive = kData + "/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync";

/// A copy of drive 0023 (and its calibration) that a test may break.
std::string copyDrive(const test::TempDir& dir) {
  fs::copy(kData + "/kitti_raw/2011_09_26", dir / "2011_09_26", fs::copy_options::recursive);
  return dir / "2011_09_26/2011_09_26_drive_0023_sync";
}

}  // namespace

TEST(KittiFolder, TimestampsKeepNanoseconds) {
  EXPECT_EQ(parseKittiTimestamp("2011-09-26 13:17:59.287203584"), 1317043079287203584);
  EXPECT_EQ(parseKittiTimestamp("2011-09-26 13:17:59.5"), 1317043079500000000);  // short fraction
  EXPECT_EQ(parseKittiTimestamp("2000-02-29 00:00:00"), 951782400LL * 1000000000);
  EXPECT_EQ(parseKittiTimestamp("1969-12-31 23:59:59.000000001"), -999999999);
  for (const std::int64_t ns : {1317043079287203584LL, 951782400000000001LL, -999999999LL})
    EXPECT_EQ(parseKittiTimestamp(formatKittiTimestamp(ns)), ns);
  EXPECT_EQ(formatKittiTimestamp(1317043079287203584), "2011-09-26 13:17:59.287203584");
  EXPECT_NE(test::errorOf([] { parseKittiTimestamp("2011-09-26T13:17:59"); }).find("is not a KITTI timestamp"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { parseKittiTimestamp("2011-13-26 13:17:59.1"); }).find("out of range"),
            std::string::npos);
}

TEST(KittiFolder, OpensTheRealDriveWithoutScans) {
  const KittiRawDrive d = openKittiRawDrive(kDrive);
  EXPECT_EQ(d.name, "2011_09_26_drive_0023_sync");
  EXPECT_EQ(d.frames, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(d.stamps.size(), 474u);  // the whole drive's stamps; only 7 frames are bundled
  EXPECT_FALSE(d.has_scans);
  EXPECT_FALSE(d.velodyne_raw_dir.empty());
  EXPECT_TRUE(d.groundtruth_dir.empty());
  EXPECT_EQ(d.rig.camera.size, cv::Size(1242, 375));
  const StereoLidarFrame f = loadKittiRawFrame(d, 6);
  EXPECT_EQ(f.stamp_ns, parseKittiTimestamp("2011-09-26 13:17:59.909503232"));
  EXPECT_EQ(f.left.type(), CV_8UC3);
  EXPECT_EQ(f.scan.size(), 0u);
  EXPECT_GT(cv::countNonZero(f.depth_sparse), 15000);
  EXPECT_TRUE(f.depth_gt.empty());
  EXPECT_NE(test::errorOf([&] { loadKittiRawFrame(d, 7); }).find("has no frame 0000000007"), std::string::npos);
}

TEST(KittiFolder, BadDrivesGiveClearErrors) {
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    fs::remove(drive + "/image_03/data/0000000004.png");
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("image_02 has 7 frames but image_03 has 6 (image_03 lacks 0000000004.png)"), std::string::npos)
        << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    std::ofstream(drive + "/image_02/timestamps.txt") << "2011-09-26 13:17:59.287203584\n";
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("timestamps.txt has 1 lines but the frames go up to 0000000006.png"), std::string::npos) << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    std::ofstream(drive + "/image_02/timestamps.txt") << "2011-09-26 13:17:59.287203584\nyesterday\n";
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("timestamps.txt:2: \"yesterday\" is not a KITTI timestamp"), std::string::npos) << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    std::ifstream in(dir / "2011_09_26/calib_cam_to_cam.txt");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto p = text.find("P_rect_02:");
    text.replace(p, text.find('\n', p) - p, "P_rect_02: 7.215377e+02 0.000000e+00 6.095593e+02");  // truncated
    std::ofstream(dir / "2011_09_26/calib_cam_to_cam.txt") << text;
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("calib_cam_to_cam.txt: key P_rect_02 has 3 values, expected 12"), std::string::npos) << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    fs::remove(dir / "2011_09_26/calib_velo_to_cam.txt");
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("calib_velo_to_cam.txt does not exist"), std::string::npos) << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    fs::create_directories(drive + "/velodyne_points/data");
    std::ofstream(drive + "/velodyne_points/data/0000000000.bin").write("\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 16);
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("velodyne_points/data has 1 scans for 7 frames (no 0000000001.bin)"), std::string::npos) << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    fs::copy(drive + "/proj_depth/velodyne_raw/image_02/0000000000.png",
             drive + "/proj_depth/velodyne_raw/image_02/0000000099.png");
    const std::string msg = test::errorOf([&] { openKittiRawDrive(drive); });
    EXPECT_NE(msg.find("0000000099.png has no image_02 frame"), std::string::npos) << msg;
  }
  {
    test::TempDir dir;
    const std::string drive = copyDrive(dir);
    cv::imwrite(drive + "/image_03/data/0000000002.png", cv::Mat::zeros(10, 10, CV_8UC3));
    const KittiRawDrive d = openKittiRawDrive(drive);
    const std::string msg = test::errorOf([&] { loadKittiRawFrame(d, 2); });
    EXPECT_NE(msg.find("0000000002.png is 10x10 but S_rect_03 says 1242x375"), std::string::npos) << msg;
  }
  EXPECT_NE(test::errorOf([] { openKittiRawDrive("/nonexistent/drive_sync"); }).find("does not exist"),
            std::string::npos);
}

TEST(KittiFolder, DepthBenchmarkAnnotationsFromASeparateRoot) {
  test::TempDir dir;
  const std::string drive = copyDrive(dir);
  // data_depth_annotated/val/<drive>/proj_depth/groundtruth/image_02, as the benchmark ships it.
  const std::string gt = dir / "data_depth_annotated/val/2011_09_26_drive_0023_sync/proj_depth/groundtruth/image_02";
  fs::create_directories(gt);
  cv::Mat depth = cv::Mat::zeros(375, 1242, CV_32FC1);
  depth.at<float>(300, 600) = 12.5f;
  writeDepthPng(gt + "/0000000005.png", depth);
  KittiRawOptions o;
  o.depth_roots = {dir / "data_depth_annotated"};
  const KittiRawDrive d = openKittiRawDrive(drive, o);
  EXPECT_EQ(d.groundtruth_dir, gt);
  EXPECT_TRUE(loadKittiRawFrame(d, 4).depth_gt.empty());
  EXPECT_EQ(loadKittiRawFrame(d, 5).depth_gt.at<float>(300, 600), 12.5f);
}

TEST(KittiFolder, WrittenDriveReadsBack) {
  test::TempDir dir;
  StereoLidarSequence seq;
  seq.rig = test::smallRig();
  const Eigen::Vector3d left_offset(0.06, 0.0003, 0.003);  // as KITTI's camera 2
  for (int k = 0; k < 3; ++k) {
    seq.frames.push_back(test::smallFrame(seq.rig, k, 1317043079287203584 + k * 103765000, /*rings=*/false));
    if (k == 0) seq.frames.back().depth_gt.release();
  }
  {
    KittiRawDriveWriter writer(dir / "2011_09_26", "2011_09_26_drive_0001_sync", seq.rig, 10.0, left_offset);
    for (const StereoLidarFrame& f : seq.frames) writer.write(f);
  }
  const KittiRawDrive d = openKittiRawDrive(dir / "2011_09_26/2011_09_26_drive_0001_sync/");
  EXPECT_EQ(d.name, "2011_09_26_drive_0001_sync");
  EXPECT_EQ(d.frames, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(d.has_scans);
  EXPECT_NEAR(d.rig.camera.fx, 50, 1e-9);
  EXPECT_NEAR(d.rig.camera.baseline, 0.5, 1e-9);
  EXPECT_LT((d.left_offset - left_offset).norm(), 1e-9);
  EXPECT_LT((d.rig.T_cam_lidar.matrix() - seq.rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  for (int k = 0; k < 3; ++k) {
    const StereoLidarFrame f = loadKittiRawFrame(d, k);
    EXPECT_EQ(f.stamp_ns, seq.frames[k].stamp_ns);
    EXPECT_EQ(cv::norm(f.left, seq.frames[k].left, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(f.right, seq.frames[k].right, cv::NORM_INF), 0.0);
    EXPECT_EQ(f.scan.xyzi, seq.frames[k].scan.xyzi);
    EXPECT_LE(cv::norm(f.depth_sparse, seq.frames[k].depth_sparse, cv::NORM_INF), 1.0 / 256);  // PNG: m*256
    EXPECT_EQ(f.depth_gt.empty(), k == 0);
  }
  // openKittiRawDrive rejects a partial velodyne_points/data: the writer refuses to make one.
  KittiRawDriveWriter partial(dir / "x", "d", seq.rig);
  partial.write(seq.frames[0]);
  seq.frames[1].scan = LidarScan();
  EXPECT_NE(test::errorOf([&] { partial.write(seq.frames[1]); }).find("frame 1 has no scan unlike frame 0"),
            std::string::npos);
  KittiRawDriveWriter without_scans(dir / "y", "d", seq.rig);
  without_scans.write(seq.frames[1]);
  EXPECT_NE(test::errorOf([&] { without_scans.write(seq.frames[2]); }).find("frame 1 has a scan unlike frame 0"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "y/d/velodyne_points")) << "no scans, no velodyne_points folder";
}

TEST(KittiFolder, ObjectFrames) {
  const auto single = listKittiObjectFrames(kData + "/kitti_object");
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].id, "kitti_object");
  const KittiObjectFrame o = loadKittiObjectFrame(single[0], 1000000000);
  EXPECT_EQ(o.frame.scan.size(), 103344u);
  EXPECT_EQ(o.rig.camera.size, cv::Size(1242, 375));
  EXPECT_EQ(o.frame.stamp_ns, 1000000000);

  // The benchmark's layout: image_2, image_3, velodyne, rig.
  test::TempDir dir;
  for (const char* sub : {"image_2", "image_3", "velodyne", "calib"}) fs::create_directories(dir / sub);
  for (const char* id : {"000007", "000002"}) {
    fs::copy(kData + "/kitti_object/left.png", dir / (std::string("image_2/") + id + ".png"));
    fs::copy(kData + "/kitti_object/right.png", dir / (std::string("image_3/") + id + ".png"));
    fs::copy(kData + "/kitti_object/lidar.bin", dir / (std::string("velodyne/") + id + ".bin"));
    fs::copy(kData + "/kitti_object/calib.txt", dir / (std::string("calib/") + id + ".txt"));
  }
  const auto all = listKittiObjectFrames(dir.path().string());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, "000002");
  EXPECT_EQ(listKittiObjectFrames(dir.path().string(), {"000007"}).size(), 1u);
  fs::remove(dir / "velodyne/000007.bin");
  const std::string msg = test::errorOf([&] { listKittiObjectFrames(dir.path().string()); });
  EXPECT_NE(msg.find("velodyne/000007.bin does not exist"), std::string::npos) << msg;
  EXPECT_NE(test::errorOf([&] { listKittiObjectFrames(dir.path().string(), {"000003"}); }).find("000003"),
            std::string::npos);
}
