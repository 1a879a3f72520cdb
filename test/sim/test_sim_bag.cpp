// The listereo_sim tool end to end: the bag it writes opens with the rosbag API and holds the
// kitti2bag topics, types and counts; the LiDAR returns, projected with the bag's own tf and
// camera_info, match the bag's ground-truth depth; the project's bag reader reads it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "listereo/core/projection.h"
#include "listereo/rosio/bag_frame_reader.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/conversions.h"
#include "listereo/sim/generator.h"

namespace fs = std::filesystem;
const listereo::rosio::BagNames& names = listereo::rosio::kKitti2BagNames;
using namespace listereo;

namespace {

constexpr int kFrames = 3;

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

int runTool(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(LISTEREO_SIM_TOOL) + " " + args + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

std::string text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(SimBag, ToolWritesTheKittiTopicsAndTheyAgree) {
  const fs::path dir = tempDir("listereo_sim_bag");
  const fs::path bag_path = dir / "sim.bag";
  ASSERT_EQ(runTool("--out " + bag_path.string() + " --frames " + std::to_string(kFrames) +
                        " --seed 3 --lidar hdl64 --size 621x188 --gt dense",
                    dir / "log.txt"),
            0)
      << text(dir / "log.txt");
  EXPECT_NE(text(dir / "log.txt").find("frame 3/3"), std::string::npos) << "progress on stderr";

  rosbag::Bag bag(bag_path.string(), rosbag::bagmode::Read);
  std::map<std::string, std::pair<std::string, int>> topics;  // topic -> (type, count)
  rosbag::View all(bag);
  for (const rosbag::MessageInstance& m : all) {
    auto& t = topics[m.getTopic()];
    t.first = m.getDataType();
    ++t.second;
  }
  const std::map<std::string, std::pair<std::string, int>> expected = {
      {names.left_image, {"sensor_msgs/Image", kFrames}},       {names.right_image, {"sensor_msgs/Image", kFrames}},
      {names.left_info, {"sensor_msgs/CameraInfo", kFrames}},   {names.right_info, {"sensor_msgs/CameraInfo", kFrames}},
      {names.cloud, {"sensor_msgs/PointCloud2", kFrames}},     {names.depth_gt, {"sensor_msgs/Image", kFrames}},
      {names.depth_sparse, {"sensor_msgs/Image", kFrames}},     {names.tf_static, {"tf2_msgs/TFMessage", 1}}};
  EXPECT_EQ(topics, expected);

  // The rig from the bag alone: camera_info for the intrinsics, tf_static for the LiDAR mount.
  auto first = [&](const std::string& topic) {
    rosbag::View v(bag, rosbag::TopicQuery(topic));
    return *v.begin();
  };
  const auto left_info = first(names.left_info).instantiate<sensor_msgs::CameraInfo>();
  const auto right_info = first(names.right_info).instantiate<sensor_msgs::CameraInfo>();
  const StereoCamera camera = listereo::rosio::stereoCameraFromInfos(*left_info, *right_info);
  EXPECT_EQ(camera.size, cv::Size(621, 188));
  EXPECT_NEAR(camera.baseline, 0.54, 1e-9);
  EXPECT_EQ(left_info->header.frame_id, names.left_frame);
  const auto tf = first(names.tf_static).instantiate<tf2_msgs::TFMessage>();
  Eigen::Isometry3d T_cam_lidar = Eigen::Isometry3d::Identity();
  bool found = false;
  for (const auto& t : tf->transforms)
    if (t.header.frame_id == names.left_frame && t.child_frame_id == names.lidar_frame) {
      T_cam_lidar = tf2::transformToEigen(t);
      found = true;
    }
  ASSERT_TRUE(found) << "no camera_color_left -> velo_link transform on /tf_static";

  rosbag::View clouds(bag, rosbag::TopicQuery(names.cloud)), gts(bag, rosbag::TopicQuery(names.depth_gt));
  auto gt_it = gts.begin();
  int checked = 0, matched = 0;
  for (const rosbag::MessageInstance& m : clouds) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    const auto gt_msg = gt_it->instantiate<sensor_msgs::Image>();
    ++gt_it;
    EXPECT_EQ(cloud->header.frame_id, names.lidar_frame);
    EXPECT_EQ(gt_msg->encoding, "32FC1");
    EXPECT_EQ(cloud->header.stamp, gt_msg->header.stamp);
    const LidarScan scan = listereo::rosio::lidarScanFromCloud(*cloud);
    ASSERT_EQ(scan.ring.size(), scan.size()) << "the cloud carries the ring field";
    const cv::Mat gt = listereo::rosio::depthImageFromMsg(*gt_msg);
    const SparseDepth sparse = projectToSparseDepth(listereo::rosio::pointBufferFromCloud(*cloud), T_cam_lidar, camera);
    constexpr float kTol = 0.05f + 3 * 0.02f;  // 5 cm + 3 sigma of the HDL-64E preset
    for (int r = 1; r + 1 < gt.rows; ++r)
      for (int c = 1; c + 1 < gt.cols; ++c) {
        const float z = sparse.depth.at<float>(r, c), d = gt.at<float>(r, c);
        if (!(z > 0) || !(d > 0)) continue;
        bool smooth = true;  // away from depth edges
        for (int dr = -1; dr <= 1 && smooth; ++dr)
          for (int dc = -1; dc <= 1 && smooth; ++dc) smooth = std::abs(gt.at<float>(r + dr, c + dc) - d) <= kTol;
        if (!smooth) continue;
        ++checked;
        matched += std::abs(z - d) <= kTol;
      }
  }
  bag.close();
  ASSERT_GT(checked, 3000);
  EXPECT_GE(matched, 0.99 * checked) << matched << " of " << checked;

  // The project's reader gets the same rig and every frame.
  const StereoLidarSequence seq = listereo::rosio::BagFrameReader().readSequence(bag_path.string());
  EXPECT_EQ(seq.frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_LT((seq.rig.T_cam_lidar.matrix() - T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-6);
  fs::remove_all(dir);
}

TEST(SimBag, ToolRejectsBadOptionsAndWritesKittiFolders) {
  const fs::path dir = tempDir("listereo_sim_tool");
  EXPECT_EQ(runTool("--out " + (dir / "x.bag").string() + " --lidar hdl128", dir / "log.txt"), 2);
  EXPECT_NE(text(dir / "log.txt").find("unknown LiDAR preset \"hdl128\""), std::string::npos) << text(dir / "log.txt");
  EXPECT_FALSE(fs::exists(dir / "x.bag"));
  ASSERT_EQ(runTool("--kitti-dir " + (dir / "kitti").string() + " --frames 2 --seed 12 --size 64x32 --lidar vlp16",
                    dir / "log.txt"),
            0)
      << text(dir / "log.txt");
  const fs::path drive = dir / "kitti" / "2011_09_26_drive_0012_sync";
  EXPECT_TRUE(fs::exists(dir / "kitti" / "calib_cam_to_cam.txt"));
  EXPECT_TRUE(fs::exists(drive / "image_03" / "data" / "0000000001.png"));
  EXPECT_TRUE(fs::exists(drive / "velodyne_points" / "data" / "0000000001.bin"));
  EXPECT_TRUE(fs::exists(drive / "proj_depth" / "groundtruth" / "image_02" / "0000000001.png"));
  fs::remove_all(dir);
}
