#pragma once
/// @file The node's outputs: depth (with the left camera_info), confidence, the sparse input, disparity,
/// the organized cloud and FusionStats, each built and published only while someone listens.

#include <functional>

#include <image_transport/image_transport.h>
#include <ros/node_handle.h>
#include <sensor_msgs/CameraInfo.h>

#include "listereo/FusionStats.h"
#include "listereo/core/stereo_camera.h"
#include "listereo/pipeline/frame_processor.h"

namespace listereo::nodelets {

struct PointsOptions {
  int decimation = 2;       ///< every decimation-th pixel (~points_decimation)
  double max_range = 80.0;  ///< [m] no point beyond (~points_max_range)
};

class OutputPublishers {
 public:
  /// Advertises the topics; `connect` is called whenever a subscriber comes or goes (the lazy subscription).
  OutputPublishers(ros::NodeHandle& nh, const std::function<void()>& connect);

  /// Whether any output has a subscriber.
  bool wanted() const;
  /// The frame's images and cloud, every one with `header` (the left image's stamp and frame); times
  /// depth_msg_ms, disparity_msg_ms, points_msg_ms and publishing_ms into `stats`. Returns whether depth went out.
  /// @param max_disparity [px] the network's largest bin (the disparity message's range)
  bool publish(const std_msgs::Header& header, const sensor_msgs::CameraInfo& left_info, const pipeline::FrameResult& r,
               const cv::Mat& left_bgr, const StereoCamera& camera, double max_disparity, const PointsOptions& points,
               FusionStats& stats);
  void publishStats(const FusionStats& stats) { stats_.publish(stats); }

 private:
  image_transport::ImageTransport it_;
  image_transport::CameraPublisher depth_;
  image_transport::Publisher confidence_, sparse_;
  ros::Publisher disparity_, points_, stats_;
};

}  // namespace listereo::nodelets
