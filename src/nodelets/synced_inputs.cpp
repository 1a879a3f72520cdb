#include "synced_inputs.h"

#include "transport_check.h"

namespace listereo::nodelets {

using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::ImageConstPtr;
using sensor_msgs::PointCloud2ConstPtr;

SyncedInputs::SyncedInputs(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, bool lidar_is_cloud,
                           const rosio::SyncPolicy& policy, const std::string& transport, SetCallback set)
    : nh_(nh), pnh_(pnh), it_(nh_), lidar_is_cloud_(lidar_is_cloud), queue_size_(policy.queue_size),
      watchdog_(names(), 3.0) {  // [s] of silence: with the 1 s diagnostic period on /diagnostics within 4 s
  const TransportChoice choice = chooseTransport(transport, it_.getLoadableTransports());
  transport_ = choice.transport;
  transport_error_ = choice.error;
  // Arrival times per input (wall time), for the watchdog that names a missing input.
  auto arrived = [this](std::size_t i) {
    return [this, i](const auto&) { watchdog_.received(i, ros::WallTime::now().toSec()); };
  };
  auto on_set = [this, set](InputSet s) {
    s.received = ros::Time::now();
    watchdog_.synchronized(ros::WallTime::now().toSec());
    set(std::move(s));
  };
  left_.registerCallback(boost::function<void(const ImageConstPtr&)>(arrived(0)));
  left_info_.registerCallback(boost::function<void(const CameraInfoConstPtr&)>(arrived(1)));
  right_.registerCallback(boost::function<void(const ImageConstPtr&)>(arrived(2)));
  right_info_.registerCallback(boost::function<void(const CameraInfoConstPtr&)>(arrived(3)));
  if (lidar_is_cloud_) {
    cloud_.registerCallback(boost::function<void(const PointCloud2ConstPtr&)>(arrived(4)));
    cloud_sync_ = std::make_unique<rosio::StereoLidarSync<sensor_msgs::PointCloud2>>(policy);
    cloud_sync_->connectInput(left_, left_info_, right_, right_info_, cloud_);
    cloud_sync_->registerCallback([on_set](const ImageConstPtr& l, const CameraInfoConstPtr& li, const ImageConstPtr& r,
                                           const CameraInfoConstPtr& ri, const PointCloud2ConstPtr& c) {
      on_set({l, r, nullptr, li, ri, c, {}});
    });
  } else {
    sparse_.registerCallback(boost::function<void(const ImageConstPtr&)>(arrived(4)));
    sparse_sync_ = std::make_unique<rosio::StereoLidarSync<sensor_msgs::Image>>(policy);
    sparse_sync_->connectInput(left_, left_info_, right_, right_info_, sparse_);
    sparse_sync_->registerCallback([on_set](const ImageConstPtr& l, const CameraInfoConstPtr& li,
                                            const ImageConstPtr& r, const CameraInfoConstPtr& ri,
                                            const ImageConstPtr& s) { on_set({l, r, s, li, ri, nullptr, {}}); });
  }
}

void SyncedInputs::subscribe() {
  // The hints must not read ~image_transport again (their default parameter name): a missing plugin would be
  // asked for after all.
  const image_transport::TransportHints hints(transport_, ros::TransportHints(), pnh_, "listereo_unused_image_transport");
  left_.subscribe(it_, "left/image_rect_color", queue_size_, hints);
  right_.subscribe(it_, "right/image_rect_color", queue_size_, hints);
  left_info_.subscribe(nh_, "left/camera_info", queue_size_);
  right_info_.subscribe(nh_, "right/camera_info", queue_size_);
  if (lidar_is_cloud_) cloud_.subscribe(nh_, "velodyne_points", queue_size_);
  else sparse_.subscribe(it_, "sparse_depth_in", queue_size_, hints);
  subscribed_ = true;
}

std::vector<std::string> SyncedInputs::names() const {
  auto input = [&](const char* what, const char* topic) { return std::string(what) + " (" + nh_.resolveName(topic) + ")"; };
  return {input("left image", "left/image_rect_color"), input("left camera_info", "left/camera_info"),
          input("right image", "right/image_rect_color"), input("right camera_info", "right/camera_info"),
          lidar_is_cloud_ ? input("LiDAR cloud", "velodyne_points") : input("sparse depth", "sparse_depth_in")};
}

pipeline::InputReport SyncedInputs::watch(double now) {
  watchdog_.listening(subscribed(), now);
  return watchdog_.check(now);
}

void SyncedInputs::unsubscribe() {
  left_.unsubscribe();
  right_.unsubscribe();
  left_info_.unsubscribe();
  right_info_.unsubscribe();
  cloud_.unsubscribe();
  sparse_.unsubscribe();
  subscribed_ = false;
}

}  // namespace listereo::nodelets
