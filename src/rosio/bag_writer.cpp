#include <cstdio>
#include <stdexcept>

#include <boost/make_shared.hpp>
#include <ros/message_traits.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/conversions.h"
#include "listereo/rosio/ground_truth_msg.h"
#include "listereo/util/atomic_file.h"

namespace listereo::rosio {
namespace {

const BagNames& names = kKitti2BagNames;

constexpr const char* kCallerId = "/listereo_kitti_bag_writer";  // as ever: a bag's bytes stay the same

/// The connection header rosbag stores for a latched topic, so that `rosbag play` republishes
/// /tf_static latched, as tf2_ros's static broadcaster does.
template <class M>
boost::shared_ptr<ros::M_string> latchedConnectionHeader(const std::string& topic) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["topic"] = topic;
  (*h)["type"] = ros::message_traits::datatype<M>();
  (*h)["md5sum"] = ros::message_traits::md5sum<M>();
  (*h)["message_definition"] = ros::message_traits::definition<M>();
  (*h)["callerid"] = kCallerId;
  (*h)["latching"] = "1";
  return h;
}

rosbag::compression::CompressionType rosbagCompression(BagCompression c) {
  switch (c) {
    case BagCompression::kLz4: return rosbag::compression::LZ4;
    case BagCompression::kBz2: return rosbag::compression::BZ2;
    case BagCompression::kNone: break;
  }
  return rosbag::compression::Uncompressed;
}

void requireImage(const cv::Mat& m, int type, const cv::Size& size, const std::string& what) {
  if (m.type() != type || m.size() != size)
    throw std::invalid_argument("BagWriter: " + what + " is " + std::to_string(m.cols) + "x" +
                                std::to_string(m.rows) + " type " + std::to_string(m.type()) + ", expected " +
                                std::to_string(size.width) + "x" + std::to_string(size.height) + " type " +
                                std::to_string(type) + " (rig.camera.size)");
}

std_msgs::Header header(const std::string& frame_id, const ros::Time& stamp, std::uint32_t seq) {
  std_msgs::Header h;
  h.frame_id = frame_id;
  h.stamp = stamp;
  h.seq = seq;
  return h;
}

}  // namespace

struct BagWriter::Impl {
  std::string path, partial_path;
  std::unique_ptr<util::AtomicFileByName> file;  ///< rosbag opens by name: it writes in a private folder
  StereoLidarRig rig;
  rosbag::Bag bag;
  bool open = false;
  std::size_t frames = 0;
  std::int64_t last_stamp_ns = 0;

  void writeStaticTransforms(const ros::Time& stamp) {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transformMsg(rig.T_cam_lidar, names.left_frame, names.lidar_frame, stamp));
    Eigen::Isometry3d T_left_right = Eigen::Isometry3d::Identity();
    T_left_right.translation() = Eigen::Vector3d(rig.camera.baseline, 0, 0);  // right camera at +x
    tf.transforms.push_back(transformMsg(T_left_right, names.left_frame, names.right_frame, stamp));
    // REP 105's vehicle frame, at the Velodyne with its axes (x forward, z up): base_link is the root,
    // so rviz and the tools can use it as the fixed frame. (KITTI's Velodyne is 1.73 m above the road.)
    tf.transforms.push_back(transformMsg(rig.T_cam_lidar.inverse(), names.base_frame, names.left_frame, stamp));
    bag.write(names.tf_static, stamp, tf, latchedConnectionHeader<tf2_msgs::TFMessage>(names.tf_static));
  }

  void discard() noexcept {
    if (!open) return;
    open = false;
    try {
      bag.close();
    } catch (...) {
    }
    file.reset();  // removes the partial bag and its folder
  }
};

BagWriter::BagWriter(const std::string& path, const StereoLidarRig& rig, BagCompression compression)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->rig = rig;
  if (rig.camera.fx <= 0 || rig.camera.size.empty() || rig.camera.baseline <= 0)
    throw std::invalid_argument("BagWriter: calibration has no camera (fx, size and baseline must be positive)");
  try {
    impl_->file = std::make_unique<util::AtomicFileByName>(path);
  } catch (const util::FileWriteError& e) {
    throw std::runtime_error("cannot create bag " + path + ": " + e.what());
  }
  impl_->partial_path = impl_->file->path();
  try {
    impl_->bag.open(impl_->partial_path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot create bag " + impl_->partial_path + ": " + e.what());
  }
  impl_->bag.setCompression(rosbagCompression(compression));
  impl_->open = true;
}

BagWriter::~BagWriter() { impl_->discard(); }

void BagWriter::write(const StereoLidarFrame& frame) {
  Impl& d = *impl_;
  if (!d.open) throw std::logic_error("BagWriter::write after close() of " + d.path);
  const cv::Size size = d.rig.camera.size;
  requireImage(frame.left, CV_8UC3, size, "left image");
  requireImage(frame.right, CV_8UC3, size, "right image");
  if (!frame.depth_sparse.empty()) requireImage(frame.depth_sparse, CV_32FC1, size, "depth_sparse");
  if (!frame.depth_gt.empty()) requireImage(frame.depth_gt, CV_32FC1, size, "depth_gt");
  if (!frame.no_surface.empty()) requireImage(frame.no_surface, CV_8UC1, size, "no_surface");
  if (frame.stamp_ns <= 0 || frame.stamp_ns <= d.last_stamp_ns)
    throw std::invalid_argument("BagWriter: frame " + std::to_string(d.frames) + " has stamp " +
                                std::to_string(frame.stamp_ns) + " ns; stamps must be positive and increasing (previous " +
                                std::to_string(d.last_stamp_ns) + " ns)");
  const ros::Time stamp = rosTimeFromNs(frame.stamp_ns);
  const auto seq = static_cast<std::uint32_t>(d.frames);
  // Convert everything first: a malformed scan must not leave half a frame in the bag.
  const auto left_header = header(names.left_frame, stamp, seq);
  // The right camera's messages name the left optical frame, as stereo_image_proc requires
  // (image_geometry's StereoCameraModel: one frame for the pair; the right camera's offset is in its
  // camera_info, P(0,3) = -fx*B). camera_color_right stays in /tf_static for other consumers.
  const auto right_header = header(names.left_frame, stamp, seq);
  sensor_msgs::PointCloud2 cloud;
  if (frame.scan.size() > 0) cloud = cloudFromLidarScan(frame.scan, header(names.lidar_frame, stamp, seq));

  try {
    if (d.frames == 0) d.writeStaticTransforms(stamp);
    d.bag.write(names.left_info, stamp, cameraInfoFromStereo(d.rig.camera, false, left_header));
    d.bag.write(names.left_image, stamp, colorImageToMsg(frame.left, left_header));
    d.bag.write(names.right_info, stamp, cameraInfoFromStereo(d.rig.camera, true, right_header));
    d.bag.write(names.right_image, stamp, colorImageToMsg(frame.right, right_header));
    if (frame.scan.size() > 0) d.bag.write(names.cloud, stamp, cloud);
    if (!frame.depth_sparse.empty())
      d.bag.write(names.depth_sparse, stamp, depthImageToMsg(frame.depth_sparse, left_header));
    if (!frame.depth_gt.empty())
      d.bag.write(names.depth_gt, stamp, groundTruthToMsg(frame.depth_gt, frame.no_surface, left_header));
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("writing " + d.partial_path + ": " + e.what());
  }
  d.last_stamp_ns = frame.stamp_ns;
  ++d.frames;
}

void BagWriter::close() {
  Impl& d = *impl_;
  if (!d.open) return;
  try {
    d.bag.close();
  } catch (const rosbag::BagException& e) {
    d.discard();
    throw std::runtime_error("closing " + d.partial_path + ": " + e.what());
  }
  d.open = false;
  d.file->commit();  // on failure the destructor of d.file removes the partial bag
  d.file.reset();
}

std::size_t BagWriter::framesWritten() const { return impl_->frames; }

const std::string& BagWriter::path() const { return impl_->path; }

const StereoLidarRig& BagWriter::rig() const { return impl_->rig; }

}  // namespace listereo::rosio
