#include "listereo/rosio/bag_frame_reader.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "bag_message_filter.h"
#include "listereo/rosio/conversions.h"
#include "listereo/rosio/ground_truth_msg.h"

namespace listereo::rosio {
namespace {

using sensor_msgs::CameraInfo;
using sensor_msgs::Image;
using sensor_msgs::PointCloud2;

/// How long after a frame's stamp an optional image (depth_gt, ...) may still arrive [s],
/// measured on the stamps of the messages that follow it.
constexpr double kRecordLatency = 0.5;
/// Sentinel messages this far after the last stamp flush ApproximateTime's last set [s].
constexpr double kFlushGap = 3600.0;

const char* inputName(int i) {
  static const char* names[5] = {"left images", "left camera_info", "right images", "right camera_info", "LiDAR"};
  return names[i];
}

/// One matched set plus the optional images attached later.
struct SyncedSet {
  sensor_msgs::ImageConstPtr left, right, depth_sparse, depth_gt;
  sensor_msgs::CameraInfoConstPtr left_info, right_info;
  sensor_msgs::PointCloud2ConstPtr cloud;
};

/// Optional per-frame images (depth_gt, ...) waiting for the frame whose stamp they match.
class Attachments {
 public:
  void add(const sensor_msgs::ImageConstPtr& msg) { queue_.push_back(msg); }

  /// The image nearest to `stamp` within `tolerance` [s]; images older than the window are dropped.
  sensor_msgs::ImageConstPtr take(const ros::Time& stamp, double tolerance) {
    const ros::Duration tol(tolerance);
    while (!queue_.empty() && queue_.front()->header.stamp + tol < stamp) queue_.pop_front();
    sensor_msgs::ImageConstPtr best;
    double best_dt = tolerance;
    for (const auto& m : queue_) {
      const double dt = std::abs((m->header.stamp - stamp).toSec());
      if (dt <= best_dt) {
        best = m;
        best_dt = dt;
      }
    }
    return best;
  }

 private:
  std::deque<sensor_msgs::ImageConstPtr> queue_;
};

std::string describe(const ros::Time& t) {
  std::ostringstream s;
  s << t.sec << "." << std::setw(9) << std::setfill('0') << t.nsec << " s";
  return s.str();
}

/// The calibration of one bag: cameras from camera_info (cached while P and size do not
/// change), T_cam_lidar from its static transforms.
class BagRig {
 public:
  BagRig(rosbag::Bag& bag, const std::string& path, const std::string& tf_topic) : path_(path) {
    rosbag::View view(bag, rosbag::TopicQuery(tf_topic));
    for (const rosbag::MessageInstance& m : view) {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      if (!tf) throw std::runtime_error("bag " + path + ": " + tf_topic + " is not a tf2_msgs/TFMessage topic");
      for (const auto& t : tf->transforms) buffer_.setTransform(t, "bag", /*is_static=*/true);
    }
  }

  const StereoLidarRig& get(const CameraInfo& left, const CameraInfo& right, const std::string& lidar_frame,
                            bool lidar_pose_required) {
    if (!valid_ || left.P != left_.P || right.P != right_.P || left.width != left_.width ||
        left.height != left_.height || right.width != right_.width || right.height != right_.height ||
        lidar_frame != lidar_frame_ || left.header.frame_id != left_.header.frame_id) {
      try {
        rig_.camera = stereoCameraFromInfos(left, right);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error("bag " + path_ + ": " + e.what());
      }
      rig_.T_cam_lidar = lidarPose(left.header.frame_id, lidar_frame, lidar_pose_required);
      left_ = left;
      right_ = right;
      lidar_frame_ = lidar_frame;
      valid_ = true;
    }
    return rig_;
  }

 private:
  Eigen::Isometry3d lidarPose(const std::string& camera_frame, const std::string& lidar_frame, bool required) {
    try {
      return tf2::transformToEigen(buffer_.lookupTransform(camera_frame, lidar_frame, ros::Time(0)));
    } catch (const tf2::TransformException& e) {
      // A bag of projected depth images needs no LiDAR pose; one with clouds cannot do without.
      if (!required) return Eigen::Isometry3d::Identity();
      throw std::runtime_error("bag " + path_ + ": no static transform from the LiDAR frame \"" + lidar_frame +
                               "\" to the camera frame \"" + camera_frame + "\" in /tf_static (" + e.what() + ")");
    }
  }

  std::string path_;
  tf2::BufferCore buffer_{ros::Duration(10)};
  bool valid_ = false;
  CameraInfo left_, right_;
  std::string lidar_frame_;
  StereoLidarRig rig_;
};

/// topic -> datatypes of its connections.
std::map<std::string, std::set<std::string>> topicTypes(rosbag::Bag& bag) {
  std::map<std::string, std::set<std::string>> types;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic].insert(c->datatype);
  return types;
}

std::string topicList(const std::map<std::string, std::set<std::string>>& types) {
  std::string s;
  for (const auto& [topic, t] : types) s += (s.empty() ? "" : ", ") + topic + " (" + *t.begin() + ")";
  return s.empty() ? "none" : s;
}

bool hasTopic(const std::map<std::string, std::set<std::string>>& types, const std::string& topic,
              const std::string& type, const std::string& path) {
  const auto it = types.find(topic);
  if (it == types.end()) return false;
  if (it->second.size() != 1 || *it->second.begin() != type)
    throw std::runtime_error("bag " + path + ": topic " + topic + " has type " + *it->second.begin() + ", expected " +
                             type);
  return true;
}

void requireTopic(const std::map<std::string, std::set<std::string>>& types, const std::string& topic,
                  const std::string& type, const std::string& path) {
  if (!hasTopic(types, topic, type, path))
    throw std::runtime_error("bag " + path + ": topic " + topic + " (" + type + ") is absent; the bag has: " +
                             topicList(types));
}

template <class M>
boost::shared_ptr<M> flushMessage(const ros::Time& stamp) {
  auto m = boost::make_shared<M>();
  m->header.stamp = stamp;
  return m;
}

/// One pass over one bag with the LiDAR input of message type Lidar (PointCloud2 or Image).
template <class Lidar>
class BagPass {
 public:
  BagPass(const BagReaderOptions& options, const std::string& path, rosbag::Bag& bag, const std::string& lidar_topic,
          bool attach_sparse, bool attach_gt, BagReadSummary& summary)
      : o_(options), path_(path), bag_(bag), lidar_topic_(lidar_topic), attach_sparse_(attach_sparse),
        attach_gt_(attach_gt), summary_(summary), bag_rig_(bag, path, options.topics.tf_static),
        sync_(options.sync) {
    sync_.connectInput(left_, left_info_, right_, right_info_, lidar_);
    sync_.registerCallback([this](const sensor_msgs::ImageConstPtr& l, const sensor_msgs::CameraInfoConstPtr& li,
                                  const sensor_msgs::ImageConstPtr& r, const sensor_msgs::CameraInfoConstPtr& ri,
                                  const boost::shared_ptr<const Lidar>& lidar) { onSynced(l, li, r, ri, lidar); });
  }

  void run(const BagFrameReader::FrameCallback& callback) {
    const BagTopics& t = o_.topics;
    std::vector<std::string> topics = {t.left_image, t.left_info, t.right_image, t.right_info, lidar_topic_};
    if (attach_sparse_) topics.push_back(t.depth_sparse);
    if (attach_gt_) topics.push_back(t.depth_gt);
    rosbag::View view(bag_, rosbag::TopicQuery(topics));
    // Header stamps, not bag times, decide when a set has waited long enough for its attachments:
    // a bag re-recorded from a replay has bag times years after its stamps.
    const ros::Duration hold(kRecordLatency + o_.attach_tolerance);
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      if (topic == t.left_image) feed(0, left_, m);
      if (topic == t.left_info) feed(1, left_info_, m);
      if (topic == t.right_image) feed(2, right_, m);
      if (topic == t.right_info) feed(3, right_info_, m);
      if (topic == lidar_topic_) feed(4, lidar_, m);
      if (attach_sparse_ && topic == t.depth_sparse) attach(sparse_, m);
      if (attach_gt_ && topic == t.depth_gt) attach(gt_, m);
      if (last_stamp_.toSec() > hold.toSec() && !finalize(callback, last_stamp_ - hold)) return;
    }
    // ApproximateTime holds the last set until it sees later messages: send empty ones far later.
    flush_after_ = last_stamp_ + ros::Duration(kFlushGap);
    left_.add(flushMessage<Image>(flush_after_), flush_after_);
    left_info_.add(flushMessage<CameraInfo>(flush_after_), flush_after_);
    right_.add(flushMessage<Image>(flush_after_), flush_after_);
    right_info_.add(flushMessage<CameraInfo>(flush_after_), flush_after_);
    lidar_.add(flushMessage<Lidar>(flush_after_), flush_after_);
    finalize(callback, ros::TIME_MAX);
  }

 private:
  template <class M>
  boost::shared_ptr<const M> instantiate(const rosbag::MessageInstance& m) {
    boost::shared_ptr<const M> msg = m.instantiate<M>();
    if (!msg) throw std::runtime_error("bag " + path_ + ": a message on " + m.getTopic() + " is a " + m.getDataType());
    return msg;
  }

  void attach(Attachments& to, const rosbag::MessageInstance& m) {
    const auto msg = instantiate<Image>(m);
    last_stamp_ = std::max(last_stamp_, msg->header.stamp);
    to.add(msg);
  }

  template <class M>
  void feed(int input, BagMessageFilter<M>& filter, const rosbag::MessageInstance& m) {
    const auto msg = instantiate<M>(m);
    ++summary_.messages[input];
    last_stamp_ = std::max(last_stamp_, msg->header.stamp);
    filter.add(msg, m.getTime());
  }

  void onSynced(const sensor_msgs::ImageConstPtr& l, const sensor_msgs::CameraInfoConstPtr& li,
                const sensor_msgs::ImageConstPtr& r, const sensor_msgs::CameraInfoConstPtr& ri,
                const boost::shared_ptr<const Lidar>& lidar) {
    // Sets that contain a flush message are not frames.
    if (!flush_after_.isZero() && std::max({l->header.stamp, li->header.stamp, r->header.stamp, ri->header.stamp,
                                            lidar->header.stamp}) >= flush_after_)
      return;
    SyncedSet s;
    s.left = l;
    s.left_info = li;
    s.right = r;
    s.right_info = ri;
    if constexpr (std::is_same_v<Lidar, PointCloud2>) s.cloud = lidar;
    else s.depth_sparse = lidar;
    pending_.push_back(std::move(s));
  }

  /// Hands on the pending sets older than `until`; false once max_frames is reached.
  bool finalize(const BagFrameReader::FrameCallback& callback, const ros::Time& until) {
    while (!pending_.empty() && pending_.front().left->header.stamp < until) {
      SyncedSet s = std::move(pending_.front());
      pending_.pop_front();
      const ros::Time stamp = s.left->header.stamp;
      if (attach_sparse_) s.depth_sparse = sparse_.take(stamp, o_.attach_tolerance);
      if (attach_gt_) s.depth_gt = gt_.take(stamp, o_.attach_tolerance);
      deliver(s, callback);
      if (o_.max_frames > 0 && summary_.frames >= o_.max_frames) return false;
    }
    return true;
  }

  void deliver(const SyncedSet& s, const BagFrameReader::FrameCallback& callback) {
    const ros::Time stamp = s.left->header.stamp;
    const std::string lidar_frame = s.cloud ? s.cloud->header.frame_id : o_.lidar_frame;
    const StereoLidarRig& rig = bag_rig_.get(*s.left_info, *s.right_info, lidar_frame, s.cloud != nullptr);
    StereoLidarFrame frame;
    frame.stamp_ns = nsFromRosTime(stamp);
    try {
      frame.left = colorImageFromMsg(*s.left);
      frame.right = colorImageFromMsg(*s.right);
      requireSize(frame.left, rig, "left image");
      requireSize(frame.right, rig, "right image");
      if (s.cloud) frame.scan = lidarScanFromCloud(*s.cloud);
      if (s.depth_sparse) frame.depth_sparse = depthImageFromMsg(*s.depth_sparse);
      if (s.depth_gt) {
        frame.depth_gt = depthImageFromMsg(*s.depth_gt);
        frame.no_surface = noSurfaceFromMsg(*s.depth_gt);  // empty in bags without +Inf (written before, real data)
      }
      if (!frame.depth_sparse.empty()) requireSize(frame.depth_sparse, rig, "sparse depth image");
      if (!frame.depth_gt.empty()) requireSize(frame.depth_gt, rig, "ground-truth depth image");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("bag " + path_ + ", frame at " + describe(stamp) + ": " + e.what());
    }
    ++summary_.frames;
    callback(frame, rig);
  }

  static void requireSize(const cv::Mat& m, const StereoLidarRig& rig, const std::string& what) {
    if (m.size() != rig.camera.size)
      throw std::invalid_argument(what + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                  " but camera_info says " + std::to_string(rig.camera.size.width) + "x" +
                                  std::to_string(rig.camera.size.height));
  }

  const BagReaderOptions& o_;
  const std::string& path_;
  rosbag::Bag& bag_;
  std::string lidar_topic_;
  bool attach_sparse_, attach_gt_;
  BagReadSummary& summary_;
  BagRig bag_rig_;
  BagMessageFilter<Image> left_, right_;
  BagMessageFilter<CameraInfo> left_info_, right_info_;
  BagMessageFilter<Lidar> lidar_;
  StereoLidarSync<Lidar> sync_;
  std::deque<SyncedSet> pending_;
  Attachments sparse_, gt_;
  ros::Time last_stamp_, flush_after_;
};

std::string policyText(const SyncPolicy& p) {
  std::ostringstream s;
  if (p.approximate) s << "ApproximateTime, max_interval " << (p.max_interval > 0 ? std::to_string(p.max_interval) + " s" : "unbounded");
  else s << "ExactTime";
  s << ", queue_size " << p.queue_size;
  return s.str();
}

// Why rosbag may have refused `path`: a file that starts as a bag but cannot be opened was cut short
// (a recorder killed, a copy interrupted) and has no index, which `rosbag reindex` rebuilds.
std::string unopenableBagHint(const std::string& path) {
  static const std::string kMagic = "#ROSBAG V2.0\n";
  std::ifstream in(path, std::ios::binary);
  std::string head(kMagic.size(), '\0');
  if (!in.read(head.data(), static_cast<std::streamsize>(head.size())) || head != kMagic) return "not a bag, or corrupt";
  return "a truncated or unindexed bag: `rosbag reindex " + path + "` rebuilds its index";
}

}  // namespace

BagFrameReader::BagFrameReader(BagReaderOptions options) : options_(std::move(options)) {
  if (options_.attach_tolerance < 0) throw std::invalid_argument("BagReaderOptions: attach_tolerance must be >= 0");
}

BagReadSummary BagFrameReader::read(const std::string& path, const FrameCallback& callback) const {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("bag " + path + " does not exist");
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot open bag " + path + " (" + unopenableBagHint(path) + "): " + e.what());
  }
  const auto types = topicTypes(bag);
  const BagTopics& t = options_.topics;
  requireTopic(types, t.left_image, "sensor_msgs/Image", path);
  requireTopic(types, t.left_info, "sensor_msgs/CameraInfo", path);
  requireTopic(types, t.right_image, "sensor_msgs/Image", path);
  requireTopic(types, t.right_info, "sensor_msgs/CameraInfo", path);
  const bool has_cloud = hasTopic(types, t.cloud, "sensor_msgs/PointCloud2", path);
  const bool has_sparse = hasTopic(types, t.depth_sparse, "sensor_msgs/Image", path);
  const bool has_gt = hasTopic(types, t.depth_gt, "sensor_msgs/Image", path);

  BagReadSummary summary;
  summary.path = path;
  summary.lidar = options_.lidar;
  if (summary.lidar == LidarInput::kAuto) {
    if (!has_cloud && !has_sparse)
      throw std::runtime_error("bag " + path + ": neither a cloud on " + t.cloud + " nor a sparse depth image on " +
                               t.depth_sparse + "; the bag has: " + topicList(types));
    summary.lidar = has_cloud ? LidarInput::kCloud : LidarInput::kSparseDepth;
  }
  try {
    if (summary.lidar == LidarInput::kCloud) {
      requireTopic(types, t.cloud, "sensor_msgs/PointCloud2", path);
      BagPass<PointCloud2>(options_, path, bag, t.cloud, has_sparse, has_gt, summary).run(callback);
    } else {
      requireTopic(types, t.depth_sparse, "sensor_msgs/Image", path);
      BagPass<Image>(options_, path, bag, t.depth_sparse, false, has_gt, summary).run(callback);
    }
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("bag " + path + " is corrupt: " + e.what());
  }
  if (summary.frames == 0) {
    std::ostringstream s;
    s << "bag " << path << ": no synchronized frames (";
    for (int i = 0; i < 5; ++i) s << (i ? ", " : "") << summary.messages[i] << " " << inputName(i);
    s << " on " << (summary.lidar == LidarInput::kCloud ? t.cloud : t.depth_sparse) << "; " << policyText(options_.sync)
      << "): check the topic names and the stamps";
    throw std::runtime_error(s.str());
  }
  return summary;
}

std::vector<BagReadSummary> BagFrameReader::read(const std::vector<std::string>& paths,
                                                 const FrameCallback& callback) const {
  if (paths.empty()) throw std::runtime_error("BagFrameReader: no bag given");
  std::vector<BagReadSummary> out;
  for (const std::string& p : paths) out.push_back(read(p, callback));
  return out;
}

StereoLidarSequence BagFrameReader::readSequence(const std::string& path) const {
  StereoLidarSequence seq;
  read(path, [&](const StereoLidarFrame& f, const StereoLidarRig& rig) {
    if (seq.frames.empty()) seq.rig = rig;
    seq.frames.push_back(f);
  });
  return seq;
}

}  // namespace listereo::rosio
