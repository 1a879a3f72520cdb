// BagFrameReader: bags of our writer and a bag in kitti2bag's own layout, sync policies, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <geometry_msgs/TransformStamped.h>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <tf2_msgs/TFMessage.h>

#include "listereo/core/kitti/calib.h"
#include "listereo/rosio/bag_frame_reader.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/conversions.h"
#include "listereo/rosio/ground_truth_msg.h"
#include "common/test_util.h"

using namespace listereo;
using namespace listereo::rosio;
const listereo::rosio::BagNames& names = listereo::rosio::kKitti2BagNames;

namespace {

const std::string kCalibDir = std::string(LISTEREO_TEST_DATA) + "/kitti_raw/2011_09_26";
constexpr std::int64_t kStamp0 = 1317043079287203584;  // 2011-09-26 13:17:59.287203584
constexpr std::int64_t kStep = 103765000;              // [ns]

std::vector<StereoLidarFrame> writeOurBag(const std::string& path, const StereoLidarRig& rig, int n,
                                          bool with_scan = true) {
  std::vector<StereoLidarFrame> frames;
  BagWriter writer(path, rig);
  for (int k = 0; k < n; ++k) {
    frames.push_back(test::smallFrame(rig, k, kStamp0 + k * kStep));
    if (!with_scan) frames.back().scan = LidarScan();
    if (k % 2 == 1) frames.back().depth_gt.release();  // GT on some frames only
    writer.write(frames.back());
  }
  writer.close();
  return frames;
}

std::vector<std::pair<StereoLidarFrame, StereoLidarRig>> readAll(const std::string& path,
                                                                 const BagReaderOptions& o = {}) {
  std::vector<std::pair<StereoLidarFrame, StereoLidarRig>> out;
  BagFrameReader(o).read(path, [&](const StereoLidarFrame& f, const StereoLidarRig& c) { out.emplace_back(f, c); });
  return out;
}

Eigen::Isometry3d rt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Eigen::Isometry3d translationX(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x;
  return T;
}

sensor_msgs::CameraInfo kitti2bagInfo(const CalibFile& cam, const std::string& n, const std::string& frame,
                                      const ros::Time& stamp) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame;
  info.header.stamp = stamp;
  const auto s = cam.numbers("S_rect_" + n, 2);
  info.width = static_cast<std::uint32_t>(s[0]);
  info.height = static_cast<std::uint32_t>(s[1]);
  info.distortion_model = "plumb_bob";
  info.D = cam.numbers("D_" + n, 5);  // kitti2bag copies the unrectified camera's K, D, R
  const auto K = cam.numbers("K_" + n, 9), R = cam.numbers("R_rect_" + n, 9), P = cam.numbers("P_rect_" + n, 12);
  std::copy(K.begin(), K.end(), info.K.begin());
  std::copy(R.begin(), R.end(), info.R.begin());
  std::copy(P.begin(), P.end(), info.P.begin());
  return info;
}

/// What kitti2bag (tomas789/kitti2bag, `kitti2bag raw_synced`) writes: per-camera stamps (right
/// 0.5 ms early, scanner 6.5 ms late as in drive 0023), rgb8 images, camera_info with KITTI's
/// P_rect_0x (left P(0,3) != 0), a cloud with fields x, y, z, i, /tf_static re-sent with every
/// frame along base_link -> imu_link -> {velo_link, camera_color_left, camera_color_right}, and
/// topics the reader must ignore (/tf, /kitti/oxts/imu). Returns pykitti's T_cam2_velo.
Eigen::Isometry3d writeKitti2bagBag(const std::string& path, int n, std::vector<StereoLidarFrame>& frames) {
  const CalibFile cam = CalibFile::load(kCalibDir + "/calib_cam_to_cam.txt");
  const CalibFile velo = CalibFile::load(kCalibDir + "/calib_velo_to_cam.txt");
  const CalibFile imu = CalibFile::load(kCalibDir + "/calib_imu_to_velo.txt");
  const auto tv = velo.numbers("T", 3), ti = imu.numbers("T", 3);
  const Eigen::Isometry3d T_cam0_velo = rt(velo.matrix3x3("R"), Eigen::Vector3d(tv[0], tv[1], tv[2]));
  const Eigen::Isometry3d T_velo_imu = rt(imu.matrix3x3("R"), Eigen::Vector3d(ti[0], ti[1], ti[2]));
  const Eigen::Isometry3d R_rect = rt(cam.matrix3x3("R_rect_00"), Eigen::Vector3d::Zero());
  // pykitti: T_camN_velo = [I | P_rect_N0(0,3)/fx] * R_rect_00 * T_cam0_velo.
  const auto P2 = cam.matrix3x4("P_rect_02"), P3 = cam.matrix3x4("P_rect_03");
  const Eigen::Isometry3d T_cam2_velo = translationX(P2(0, 3) / P2(0, 0)) * R_rect * T_cam0_velo;
  const Eigen::Isometry3d T_cam3_velo = translationX(P3(0, 3) / P3(0, 0)) * R_rect * T_cam0_velo;
  Eigen::Isometry3d T_base_imu = Eigen::Isometry3d::Identity();
  T_base_imu.translation() = Eigen::Vector3d(-2.71 / 2.0 - 0.05, 0.32, 0.93);

  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const cv::Size size(1242, 375);
  for (int k = 0; k < n; ++k) {
    const ros::Time t_left = rosTimeFromNs(kStamp0 + k * kStep);
    const ros::Time t_right = rosTimeFromNs(kStamp0 + k * kStep - 485120);
    const ros::Time t_velo = rosTimeFromNs(kStamp0 + k * kStep + 6557456);
    tf2_msgs::TFMessage tf_static;
    tf_static.transforms = {transformMsg(T_base_imu, "base_link", "imu_link", t_left),
                            transformMsg(T_velo_imu.inverse(), "imu_link", names.lidar_frame, t_left),
                            transformMsg((T_cam2_velo * T_velo_imu).inverse(), "imu_link", names.left_frame, t_left),
                            transformMsg((T_cam3_velo * T_velo_imu).inverse(), "imu_link", names.right_frame, t_left)};
    bag.write(names.tf_static, t_left, tf_static);
    tf2_msgs::TFMessage tf;
    tf.transforms = {transformMsg(Eigen::Isometry3d(translationX(k * 1.0)), "world", "base_link", t_left)};
    bag.write("/tf", t_left, tf);
    sensor_msgs::Imu imu_msg;
    imu_msg.header.stamp = t_left;
    bag.write("/kitti/oxts/imu", t_left, imu_msg);

    StereoLidarFrame f;
    f.stamp_ns = nsFromRosTime(t_left);
    f.left = cv::Mat(size, CV_8UC3, cv::Scalar(10 + k, 20, 30));
    f.right = cv::Mat(size, CV_8UC3, cv::Scalar(40, 50 + k, 60));
    f.left.at<cv::Vec3b>(100, 200) = cv::Vec3b(1, 2, 3);  // rgb8 must come back as BGR
    for (int i = 0; i < 20; ++i) f.scan.xyzi.insert(f.scan.xyzi.end(), {8.f + i, 0.5f * i - 5.f, -1.f, 0.02f * i});
    frames.push_back(f);

    for (int side = 0; side < 2; ++side) {
      const bool right = side == 1;
      const ros::Time t = right ? t_right : t_left;
      const std::string frame_id = right ? names.right_frame : names.left_frame;
      std_msgs::Header h;
      h.stamp = t;
      h.frame_id = frame_id;
      sensor_msgs::Image img = colorImageToMsg(right ? f.right : f.left, h);
      cv::Mat rgb;
      cv::cvtColor(right ? f.right : f.left, rgb, cv::COLOR_BGR2RGB);
      std::memcpy(img.data.data(), rgb.data, img.data.size());
      img.encoding = "rgb8";
      bag.write(right ? names.right_image : names.left_image, t, img);
      bag.write(right ? names.right_info : names.left_info, t,
                kitti2bagInfo(cam, right ? "03" : "02", frame_id, t));
    }
    std_msgs::Header hv;
    hv.stamp = t_velo;
    hv.frame_id = names.lidar_frame;
    sensor_msgs::PointCloud2 cloud = cloudFromLidarScan(f.scan, hv);
    cloud.fields[3].name = "i";
    bag.write(names.cloud, t_velo, cloud);
  }
  bag.close();
  return T_cam2_velo;
}

}  // namespace

TEST(BagFrameReader, ReadsOurWriterBack) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  const auto written = writeOurBag(dir / "ours.bag", rig, 4);
  const auto read = readAll(dir / "ours.bag");
  ASSERT_EQ(read.size(), 4u);  // the last frame too: ApproximateTime is flushed at the end of the bag
  for (std::size_t k = 0; k < read.size(); ++k) {
    const auto& [f, c] = read[k];
    const StereoLidarFrame& w = written[k];
    EXPECT_EQ(f.stamp_ns, w.stamp_ns);
    EXPECT_EQ(cv::norm(f.left, w.left, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(f.right, w.right, cv::NORM_INF), 0.0);
    EXPECT_EQ(f.scan.xyzi, w.scan.xyzi);
    EXPECT_EQ(f.scan.ring, w.scan.ring);
    EXPECT_EQ(cv::norm(f.depth_sparse, w.depth_sparse, cv::NORM_INF), 0.0);  // attached to the cloud frame
    EXPECT_EQ(f.depth_gt.empty(), w.depth_gt.empty()) << k;
    if (!w.depth_gt.empty()) EXPECT_EQ(cv::norm(f.depth_gt, w.depth_gt, cv::NORM_INF), 0.0);
    EXPECT_DOUBLE_EQ(c.camera.fx, rig.camera.fx);
    EXPECT_DOUBLE_EQ(c.camera.cx, rig.camera.cx);
    EXPECT_NEAR(c.camera.baseline, rig.camera.baseline, 1e-12);
    EXPECT_EQ(c.camera.size, rig.camera.size);
    EXPECT_LT((c.T_cam_lidar.matrix() - rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
  BagReaderOptions exact;
  exact.sync.approximate = false;
  EXPECT_EQ(readAll(dir / "ours.bag", exact).size(), 4u);  // our frames share one stamp
  BagReaderOptions first2;
  first2.max_frames = 2;
  EXPECT_EQ(readAll(dir / "ours.bag", first2).size(), 2u);
  EXPECT_EQ(BagFrameReader().readSequence(dir / "ours.bag").frames.size(), 4u);
}

TEST(BagFrameReader, BagTimesFarFromTheStampsDoNotMatter) {
  // A bag re-recorded from a replay without sim time: bag times are the recording's wall clock.
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  const auto written = writeOurBag(dir / "ours.bag", rig, 4);
  {
    rosbag::Bag in(dir / "ours.bag", rosbag::bagmode::Read), out(dir / "rerecorded.bag", rosbag::bagmode::Write);
    for (const rosbag::MessageInstance& m : rosbag::View(in))
      out.write(m.getTopic(), m.getTime() + ros::Duration(4e8), m, m.getConnectionHeader());
  }
  const auto read = readAll(dir / "rerecorded.bag");
  ASSERT_EQ(read.size(), 4u);
  for (std::size_t k = 0; k < read.size(); ++k) {
    EXPECT_EQ(read[k].first.stamp_ns, written[k].stamp_ns);
    EXPECT_EQ(read[k].first.depth_gt.empty(), written[k].depth_gt.empty()) << k;
    EXPECT_FALSE(read[k].first.depth_sparse.empty()) << k;
  }
}

TEST(BagFrameReader, SparseDepthStandsInForTheCloud) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  const auto written = writeOurBag(dir / "depth_only.bag", rig, 3, /*with_scan=*/false);
  const auto read = readAll(dir / "depth_only.bag");
  ASSERT_EQ(read.size(), 3u);
  for (std::size_t k = 0; k < read.size(); ++k) {
    EXPECT_EQ(read[k].first.scan.size(), 0u);
    EXPECT_EQ(cv::norm(read[k].first.depth_sparse, written[k].depth_sparse, cv::NORM_INF), 0.0);
    EXPECT_LT((read[k].second.T_cam_lidar.matrix() - rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
  BagReaderOptions cloud;
  cloud.lidar = LidarInput::kCloud;
  const std::string msg = test::errorOf([&] { readAll(dir / "depth_only.bag", cloud); });
  EXPECT_NE(msg.find("topic /kitti/velo/pointcloud (sensor_msgs/PointCloud2) is absent"), std::string::npos) << msg;
}

TEST(BagFrameReader, ReadsAKitti2bagLayoutBag) {
  test::TempDir dir;
  std::vector<StereoLidarFrame> written;
  const Eigen::Isometry3d T_cam2_velo = writeKitti2bagBag(dir / "kitti2bag.bag", 4, written);
  const StereoLidarRig core = loadKittiRawCalib(kCalibDir + "/calib_cam_to_cam.txt", kCalibDir + "/calib_velo_to_cam.txt");
  const auto read = readAll(dir / "kitti2bag.bag");
  ASSERT_EQ(read.size(), 4u);
  for (std::size_t k = 0; k < read.size(); ++k) {
    const auto& [f, c] = read[k];
    EXPECT_EQ(f.stamp_ns, written[k].stamp_ns);  // the left image's stamp
    EXPECT_EQ(cv::norm(f.left, written[k].left, cv::NORM_INF), 0.0);
    EXPECT_EQ(f.left.at<cv::Vec3b>(100, 200), cv::Vec3b(1, 2, 3));
    EXPECT_EQ(cv::norm(f.right, written[k].right, cv::NORM_INF), 0.0);
    EXPECT_EQ(f.scan.xyzi, written[k].scan.xyzi);  // intensity from kitti2bag's field "i"
    EXPECT_TRUE(f.depth_sparse.empty());
    // Cameras from P_rect_02/03 as the core reads them from the calibration file.
    EXPECT_DOUBLE_EQ(c.camera.fx, core.camera.fx);
    EXPECT_DOUBLE_EQ(c.camera.cy, core.camera.cy);
    EXPECT_NEAR(c.camera.baseline, core.camera.baseline, 1e-9);
    EXPECT_EQ(c.camera.size, cv::Size(1242, 375));
    // T_cam_lidar through imu_link.
    EXPECT_LT((c.T_cam_lidar.matrix() - T_cam2_velo.matrix()).cwiseAbs().maxCoeff(), 1e-6);
  }
  // The stamps differ by a few ms: ExactTime finds nothing, and says so.
  BagReaderOptions exact;
  exact.sync.approximate = false;
  const std::string msg = test::errorOf([&] { readAll(dir / "kitti2bag.bag", exact); });
  EXPECT_NE(msg.find("no synchronized frames (4 left images, 4 left camera_info, 4 right images, "
                     "4 right camera_info, 4 LiDAR on /kitti/velo/pointcloud; ExactTime"),
            std::string::npos)
      << msg;
  // A max interval below the 7 ms spread rejects every set.
  BagReaderOptions tight;
  tight.sync.max_interval = 0.002;
  EXPECT_NE(test::errorOf([&] { readAll(dir / "kitti2bag.bag", tight); }).find("no synchronized frames"),
            std::string::npos);
}

TEST(BagFrameReader, SkipsAFrameWithAMissingImage) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  {
    BagWriter writer(dir / "full.bag", rig);
    for (int k = 0; k < 5; ++k) writer.write(test::smallFrame(rig, k, kStamp0 + k * kStep));
    writer.close();
  }
  // Copy it without frame 2's right image (a dropped message in a recording).
  {
    rosbag::Bag in(dir / "full.bag", rosbag::bagmode::Read), out(dir / "drop.bag", rosbag::bagmode::Write);
    for (const rosbag::MessageInstance& m : rosbag::View(in)) {
      if (m.getTopic() == names.right_image && nsFromRosTime(m.getTime()) == kStamp0 + 2 * kStep) continue;
      out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
    }
  }
  const auto read = readAll(dir / "drop.bag");
  ASSERT_EQ(read.size(), 4u);
  EXPECT_EQ(read[1].first.stamp_ns, kStamp0 + kStep);
  EXPECT_EQ(read[2].first.stamp_ns, kStamp0 + 3 * kStep);
}

// A bag cut short (a recorder killed, a copy interrupted) has no index: the error says so and names the fix.
TEST(BagFrameReader, ATruncatedBagGetsTheReindexHint) {
  test::TempDir dir;
  writeOurBag(dir / "cut.bag", test::smallRig(), 3);
  std::filesystem::resize_file(dir / "cut.bag", std::filesystem::file_size(dir / "cut.bag") / 2);
  const std::string msg = test::errorOf([&] { readAll(dir / "cut.bag"); });
  EXPECT_NE(msg.find("cannot open bag " + (dir / "cut.bag") + " (a truncated or unindexed bag: `rosbag reindex " +
                     (dir / "cut.bag") + "` rebuilds its index)"),
            std::string::npos)
      << msg;
}

TEST(BagFrameReader, ClearErrors) {
  test::TempDir dir;
  BagFrameReader reader;
  const auto ignore = [](const StereoLidarFrame&, const StereoLidarRig&) {};
  EXPECT_NE(test::errorOf([&] { reader.read(dir / "missing.bag", ignore); }).find("missing.bag does not exist"),
            std::string::npos);

  std::ofstream(dir / "garbage.bag") << "this is not a bag";
  std::string garbage = test::errorOf([&] { reader.read(dir / "garbage.bag", ignore); });
  EXPECT_NE(garbage.find("cannot open bag " + (dir / "garbage.bag") + " (not a bag, or corrupt)"), std::string::npos)
      << garbage;

  const StereoLidarRig rig = test::smallRig();
  writeOurBag(dir / "ours.bag", rig, 2);
  BagReaderOptions renamed;
  renamed.topics.left_image = "/stereo/left/image_rect_color";
  std::string msg = test::errorOf([&] { readAll(dir / "ours.bag", renamed); });
  EXPECT_NE(msg.find("topic /stereo/left/image_rect_color (sensor_msgs/Image) is absent; the bag has: "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("/kitti/camera_color_left/image_raw (sensor_msgs/Image)"), std::string::npos) << msg;

  BagReaderOptions wrong_type;
  wrong_type.topics.left_image = names.left_info;
  msg = test::errorOf([&] { readAll(dir / "ours.bag", wrong_type); });
  EXPECT_NE(msg.find("has type sensor_msgs/CameraInfo, expected sensor_msgs/Image"), std::string::npos) << msg;

  // A cloud bag without its static transforms cannot give T_cam_lidar.
  {
    rosbag::Bag in(dir / "ours.bag", rosbag::bagmode::Read), out(dir / "no_tf.bag", rosbag::bagmode::Write);
    for (const rosbag::MessageInstance& m : rosbag::View(in))
      if (m.getTopic() != names.tf_static) out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
  }
  msg = test::errorOf([&] { readAll(dir / "no_tf.bag"); });
  EXPECT_NE(msg.find("no static transform from the LiDAR frame \"velo_link\" to the camera frame \"camera_color_left\""),
            std::string::npos)
      << msg;
}

TEST(BagFrameReader, TheNoSurfaceMaskGoesThroughTheBagAsInfAndBagsWithoutItStillLoad) {
  test::TempDir dir;
  const StereoLidarRig rig = test::smallRig();
  StereoLidarFrame sky = test::smallFrame(rig, 0, kStamp0), older = test::smallFrame(rig, 1, kStamp0 + kStep);
  sky.no_surface = cv::Mat::zeros(rig.camera.size, CV_8UC1);
  sky.no_surface.rowRange(0, 5).setTo(255);  // the top rows see no surface; depth_gt is 0 there
  {
    BagWriter writer(dir / "sky.bag", rig);
    writer.write(sky);
    writer.write(older);  // no mask: written as before
    writer.close();
  }
  // In the bag: +Inf (REP 118's "too far") at the no-surface pixels, NaN where there is no ground truth, and
  // depthImageFromMsg reads both as 0, as before.
  rosbag::Bag bag(dir / "sky.bag");
  std::vector<sensor_msgs::Image> gt;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(names.depth_gt)))
    gt.push_back(*m.instantiate<sensor_msgs::Image>());
  ASSERT_EQ(gt.size(), 2u);
  const cv::Mat in_bag(gt[0].height, gt[0].width, CV_32FC1, gt[0].data.data(), gt[0].step);
  EXPECT_TRUE(std::isinf(in_bag.at<float>(2, 7)) && in_bag.at<float>(2, 7) > 0);
  EXPECT_TRUE(std::isnan(in_bag.at<float>(8, 7)));
  EXPECT_EQ(depthImageFromMsg(gt[0]).at<float>(2, 7), 0.f);
  EXPECT_TRUE(noSurfaceFromMsg(gt[1]).empty());

  const auto read = readAll(dir / "sky.bag");
  ASSERT_EQ(read.size(), 2u);
  const StereoLidarFrame& f = read[0].first;
  ASSERT_FALSE(f.no_surface.empty());
  EXPECT_EQ(cv::norm(f.no_surface, sky.no_surface, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.depth_gt, sky.depth_gt, cv::NORM_INF), 0.0);
  EXPECT_TRUE(read[1].first.no_surface.empty());  // not known
  EXPECT_EQ(cv::norm(read[1].first.depth_gt, older.depth_gt, cv::NORM_INF), 0.0);
  // A mask of the wrong size is refused before anything is written.
  StereoLidarFrame bad = test::smallFrame(rig, 2, kStamp0 + 2 * kStep);
  bad.no_surface = cv::Mat::zeros(4, 4, CV_8UC1);
  BagWriter writer(dir / "bad.bag", rig);
  EXPECT_THROW(writer.write(bad), std::invalid_argument);
}
