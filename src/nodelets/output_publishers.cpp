#include "output_publishers.h"

#include <stereo_msgs/DisparityImage.h>

#include "listereo/pipeline/stage_time.h"
#include "listereo/rosio/conversions.h"
#include "output_messages.h"

namespace listereo::nodelets {
using Clock = std::chrono::steady_clock;
using pipeline::msSince;

OutputPublishers::OutputPublishers(ros::NodeHandle& nh, const std::function<void()>& connect) : it_(nh) {
  const ros::SubscriberStatusCallback cb = [connect](const ros::SingleSubscriberPublisher&) { connect(); };
  const image_transport::SubscriberStatusCallback it_cb = [connect](const image_transport::SingleSubscriberPublisher&) {
    connect();
  };
  depth_ = it_.advertiseCamera("depth/image", 1, it_cb, it_cb, cb, cb);
  confidence_ = it_.advertise("confidence/image", 1, it_cb, it_cb);
  sparse_ = it_.advertise("sparse_depth/image", 1, it_cb, it_cb);
  disparity_ = nh.advertise<stereo_msgs::DisparityImage>("disparity", 1, cb, cb);
  points_ = nh.advertise<sensor_msgs::PointCloud2>("points", 1, cb, cb);
  stats_ = nh.advertise<FusionStats>("stats", 10, cb, cb);
}

bool OutputPublishers::wanted() const {
  return depth_.getNumSubscribers() || confidence_.getNumSubscribers() || sparse_.getNumSubscribers() ||
         disparity_.getNumSubscribers() || points_.getNumSubscribers() || stats_.getNumSubscribers();
}

bool OutputPublishers::publish(const std_msgs::Header& header, const sensor_msgs::CameraInfo& left_info,
                               const pipeline::FrameResult& r, const cv::Mat& left_bgr, const StereoCamera& camera,
                               double max_disparity, const PointsOptions& points, FusionStats& stats) {
  const auto t0 = Clock::now();
  const bool depth = depth_.getNumSubscribers() > 0;
  if (depth) depth_.publish(rosio::depthImageToMsg(r.depth, header), left_info);
  if (confidence_.getNumSubscribers()) confidence_.publish(floatImageMsg(r.confidence, header));
  if (sparse_.getNumSubscribers()) sparse_.publish(rosio::depthImageToMsg(r.sparse, header));
  stats.depth_msg_ms = msSince(t0);
  const auto t_disparity = Clock::now();
  if (disparity_.getNumSubscribers()) disparity_.publish(disparityMsg(r.disparity, camera, max_disparity, header));
  stats.disparity_msg_ms = msSince(t_disparity);
  const auto t_points = Clock::now();
  if (points_.getNumSubscribers())
    points_.publish(pointsMsg(r.depth, left_bgr, camera, points.decimation, points.max_range, header));
  stats.points_msg_ms = msSince(t_points);
  stats.publishing_ms = msSince(t0);
  return depth;
}

}  // namespace listereo::nodelets
