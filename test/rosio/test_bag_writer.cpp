// BagWriter: two frames written, read back with the plain rosbag API.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <opencv2/imgproc.hpp>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/conversions.h"
#include "listereo/util/atomic_file.h"
#include "common/test_util.h"

using namespace listereo;
using namespace listereo::rosio;
const listereo::rosio::BagNames& names = listereo::rosio::kKitti2BagNames;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kStamp0 = 1317043079287203584;  // 2011-09-26 13:17:59.287203584 (UTC)
constexpr std::int64_t kStep = 103765000;              // ~10 Hz [ns]

}  // namespace

TEST(BagWriter, TwoFramesReadBackWithRosbag) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  const StereoLidarFrame f0 = test::smallFrame(rig, 0, kStamp0);
  StereoLidarFrame f1 = test::smallFrame(rig, 1, kStamp0 + kStep);
  f1.depth_gt.release();  // GT is optional per frame (KITTI has none for the first/last 5 frames)
  {
    BagWriter writer(dir / "out.bag", rig);
    writer.write(f0);
    writer.write(f1);
    EXPECT_EQ(writer.framesWritten(), 2u);
    EXPECT_TRUE(fs::exists(util::temporaryPathOf(dir / "out.bag") + "/out.bag"));
    EXPECT_FALSE(fs::exists(dir / "out.bag"));
    writer.close();
  }
  EXPECT_FALSE(fs::exists(util::temporaryPathOf(dir / "out.bag")));

  rosbag::Bag bag(dir / "out.bag", rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, int> count;
  std::map<std::string, std::string> type;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) type[c->topic] = c->datatype;
  EXPECT_EQ(type[names.left_image], "sensor_msgs/Image");
  EXPECT_EQ(type[names.left_info], "sensor_msgs/CameraInfo");
  EXPECT_EQ(type[names.cloud], "sensor_msgs/PointCloud2");
  EXPECT_EQ(type[names.tf_static], "tf2_msgs/TFMessage");
  for (const rosbag::ConnectionInfo* c : view.getConnections())
    if (c->topic == names.tf_static) EXPECT_EQ(c->header->at("latching"), "1");

  const std::int64_t stamps[2] = {kStamp0, kStamp0 + kStep};
  for (const rosbag::MessageInstance& m : view) {
    const int k = count[m.getTopic()]++;
    ASSERT_LT(k, 2) << m.getTopic();
    EXPECT_EQ(nsFromRosTime(m.getTime()), stamps[k]) << m.getTopic();  // write time = stamp
    const StereoLidarFrame& f = k == 0 ? f0 : f1;
    if (auto img = m.instantiate<sensor_msgs::Image>()) {
      EXPECT_EQ(nsFromRosTime(img->header.stamp), stamps[k]);
      if (m.getTopic() == names.left_image || m.getTopic() == names.right_image) {
        EXPECT_EQ(img->encoding, "bgr8");
        const cv::Mat expected = m.getTopic() == names.left_image ? f.left : f.right;
        EXPECT_EQ(cv::norm(colorImageFromMsg(*img), expected, cv::NORM_INF), 0.0);
        EXPECT_EQ(img->header.frame_id, names.left_frame);  // both cameras: stereo_image_proc's one frame
      } else {
        EXPECT_EQ(img->encoding, "32FC1");
        EXPECT_EQ(img->header.frame_id, names.left_frame);
        const cv::Mat& expected = m.getTopic() == names.depth_sparse ? f.depth_sparse : f.depth_gt;
        EXPECT_EQ(cv::norm(depthImageFromMsg(*img), expected, cv::NORM_INF), 0.0);
        EXPECT_TRUE(std::isnan(reinterpret_cast<const float*>(img->data.data())[0]));  // REP 118: NaN = none
      }
    } else if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
      EXPECT_EQ(nsFromRosTime(info->header.stamp), stamps[k]);
      EXPECT_EQ(info->width, 64u);
      EXPECT_EQ(info->height, 32u);
      EXPECT_EQ(info->distortion_model, "plumb_bob");
      ASSERT_EQ(info->D.size(), 5u);
      EXPECT_EQ(info->K[0], 50.0);
      EXPECT_EQ(info->R[4], 1.0);
      const bool right = m.getTopic() == names.right_info;
      EXPECT_NEAR(info->P[3], right ? -25.0 : 0.0, 1e-12);
      EXPECT_EQ(info->header.frame_id, names.left_frame);  // StereoCameraModel requires one frame
    } else if (auto cloud = m.instantiate<sensor_msgs::PointCloud2>()) {
      EXPECT_EQ(cloud->header.frame_id, names.lidar_frame);
      ASSERT_EQ(cloud->fields.size(), 5u);
      EXPECT_EQ(cloud->fields[3].name, "intensity");
      EXPECT_EQ(cloud->fields[4].name, "ring");
      EXPECT_EQ(cloud->fields[4].datatype, sensor_msgs::PointField::UINT16);
      const LidarScan back = lidarScanFromCloud(*cloud);
      EXPECT_EQ(back.xyzi, f.scan.xyzi);
      EXPECT_EQ(back.ring, f.scan.ring);
    } else if (auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
      ASSERT_EQ(tf->transforms.size(), 3u);
      for (const auto& t : tf->transforms) {
        EXPECT_EQ(nsFromRosTime(t.header.stamp), kStamp0);
        const Eigen::Isometry3d T = tf2::transformToEigen(t);
        if (t.child_frame_id == names.left_frame) {  // REP 105: base_link is the root, at velo_link
          EXPECT_EQ(t.header.frame_id, names.base_frame);
          EXPECT_LT((T.matrix() - rig.T_cam_lidar.inverse().matrix()).cwiseAbs().maxCoeff(), 1e-12);
          continue;
        }
        EXPECT_EQ(t.header.frame_id, names.left_frame);
        if (t.child_frame_id == names.lidar_frame) {
          EXPECT_LT((T.matrix() - rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-12);
        } else {
          EXPECT_EQ(t.child_frame_id, names.right_frame);
          EXPECT_NEAR(T.translation().x(), 0.5, 1e-12);
        }
      }
    } else {
      ADD_FAILURE() << "unexpected message type on " << m.getTopic();
    }
  }
  EXPECT_EQ(count[names.tf_static], 1);  // latched, written once
  for (const char* t : {names.left_image, names.left_info, names.right_image, names.right_info, names.cloud,
                        names.depth_sparse})
    EXPECT_EQ(count[t], 2) << t;
  EXPECT_EQ(count[names.depth_gt], 1);
}

TEST(BagWriter, CompressedBagReadsBack) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  BagWriter writer(dir / "lz4.bag", rig, BagCompression::kLz4);
  writer.write(test::smallFrame(rig, 0, kStamp0, false));
  writer.close();
  rosbag::Bag bag(dir / "lz4.bag", rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(names.cloud));
  ASSERT_EQ(view.size(), 1u);
  const auto cloud = view.begin()->instantiate<sensor_msgs::PointCloud2>();
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->fields.size(), 4u);  // no ring field for a scan without rings
  EXPECT_EQ(cloud->point_step, 16u);
}

TEST(BagWriter, PartialBagRemovedWithoutClose) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  {
    BagWriter writer(dir / "out.bag", rig);
    writer.write(test::smallFrame(rig, 0, kStamp0));
    // destroyed without close(), as when an exception unwinds the importer
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(BagWriter, RejectsBadFramesWithoutWritingHalfAFrame) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  BagWriter writer(dir / "out.bag", rig);
  StereoLidarFrame small = test::smallFrame(rig, 0, kStamp0);
  cv::resize(small.left, small.left, cv::Size(32, 16));
  EXPECT_NE(test::errorOf([&] { writer.write(small); }).find("left image is 32x16"), std::string::npos);

  StereoLidarFrame bad_rings = test::smallFrame(rig, 0, kStamp0);
  bad_rings.scan.ring.pop_back();
  EXPECT_NE(test::errorOf([&] { writer.write(bad_rings); }).find("rings for"), std::string::npos);

  writer.write(test::smallFrame(rig, 0, kStamp0));
  EXPECT_NE(test::errorOf([&] { writer.write(test::smallFrame(rig, 1, kStamp0)); }).find("increasing"),
            std::string::npos);
  writer.close();
  EXPECT_NE(test::errorOf([&] { writer.write(test::smallFrame(rig, 2, kStamp0 + kStep)); }).find("after close"),
            std::string::npos);

  rosbag::Bag bag(dir / "out.bag", rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery(names.left_info)).size(), 1u);
  EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery(names.left_image)).size(), 1u);
}

TEST(BagWriter, UnwritableFolderIsAClearError) {
  const std::string msg = test::errorOf([] { BagWriter w("/nonexistent_dir/x.bag", test::smallRig()); });
  EXPECT_NE(msg.find("cannot create bag /nonexistent_dir/x.bag: cannot write /nonexistent_dir/x.bag: cannot create the "
                     "folder /nonexistent_dir/x.bag.tmp."),
            std::string::npos)
      << msg;
}

// The partial bag's name was fixed (<out>.bag.partial), so a link planted there made the writer
// overwrite its target. Now it is written in a folder the writer creates itself: old and new planted
// names are left alone, their targets unchanged.
TEST(BagWriter, APlantedSymlinkIsNotWrittenThrough) {
  test::TempDir dir;
  const std::string victim = dir / "victim.txt";
  { std::ofstream(victim) << "precious"; }
  fs::create_symlink(victim, dir / "out.bag.partial");
  {
    BagWriter writer(dir / "out.bag", test::smallRig());
    writer.write(test::smallFrame(test::smallRig(), 0, kStamp0));
    writer.close();
  }
  std::ifstream in(victim);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious");
  EXPECT_TRUE(fs::is_symlink(dir / "out.bag.partial"));
  rosbag::Bag bag(dir / "out.bag", rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery(names.left_image)).size(), 1u);

  fs::create_symlink(dir.path(), util::temporaryPathOf(dir / "second.bag"));
  const std::string msg = test::errorOf([&] { BagWriter w(dir / "second.bag", test::smallRig()); });
  EXPECT_NE(msg.find("File exists"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "second.bag"));
}
