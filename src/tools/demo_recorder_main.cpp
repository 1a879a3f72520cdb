// listereo_demo_recorder: writes what the nodelet publishes to a folder, frame by frame:
// colourized depth PNG, KITTI 16-bit depth PNG, the dense cloud as PLY, and a 2x2 panel
// (left image | sparse LiDAR on it / dense depth | the dense cloud from behind and above).
//
// Topics: left/image (the input left image), left/camera_info, depth (depth/image), sparse
// (sparse_depth/image), matched by exact stamp. Parameters: `listereo_demo_recorder --help`.
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <ros/ros.h>

#include "listereo/core/depth_conversions.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/ply_io.h"
#include "listereo/core/visualization.h"
#include "listereo/rosio/conversions.h"
#include "listereo/util/command_line.h"
#include "listereo/util/image_file.h"
#include "listereo/util/write_signals.h"

namespace {

using sensor_msgs::CameraInfo;
using sensor_msgs::Image;

class Recorder {
 public:
  Recorder(ros::NodeHandle& nh, ros::NodeHandle& pnh) : sync_(Policy(20)) {
    out_ = pnh.param<std::string>("out", "out/demo/frames");
    max_frames_ = pnh.param("max_frames", 3);
    std::filesystem::create_directories(out_);
    left_.subscribe(nh, "left/image", 20);
    info_.subscribe(nh, "left/camera_info", 20);
    depth_.subscribe(nh, "depth", 5);
    sparse_.subscribe(nh, "sparse", 5);
    sync_.connectInput(left_, info_, depth_, sparse_);
    sync_.registerCallback(boost::bind(&Recorder::onFrame, this, boost::placeholders::_1, boost::placeholders::_2,
                                       boost::placeholders::_3, boost::placeholders::_4));
    const double idle = pnh.param("idle_timeout", 15.0);
    timer_ = nh.createWallTimer(ros::WallDuration(0.5), [this, idle](const ros::WallTimerEvent&) {
      if (frames_ > 0 && (ros::WallTime::now() - last_).toSec() > idle) ros::shutdown();
    });
  }
  int frames() const { return frames_; }

 private:
  using Policy = message_filters::sync_policies::ExactTime<Image, CameraInfo, Image, Image>;

  void onFrame(const sensor_msgs::ImageConstPtr& left_msg, const sensor_msgs::CameraInfoConstPtr& info,
               const sensor_msgs::ImageConstPtr& depth_msg, const sensor_msgs::ImageConstPtr& sparse_msg) {
    last_ = ros::WallTime::now();
    try {
      const cv::Mat left = listereo::rosio::colorImageFromMsg(*left_msg);
      const cv::Mat depth = listereo::rosio::depthImageFromMsg(*depth_msg);
      const cv::Mat sparse = listereo::rosio::depthImageFromMsg(*sparse_msg);
      listereo::StereoCamera cam;
      cam.fx = info->P[0];
      cam.fy = info->P[5];
      cam.cx = info->P[2];
      cam.cy = info->P[6];
      cam.size = left.size();
      std::ostringstream base;
      base << out_ << "/frame_" << std::setw(4) << std::setfill('0') << frames_;
      const cv::Mat colour = listereo::colorizeDepth(depth);
      listereo::util::writeImageFile(base.str() + "_depth.png", colour);
      listereo::writeDepthPng(base.str() + "_depth16.png", depth);
      if (max_frames_ == 0 || frames_ < max_frames_) {
        const listereo::OrganizedCloud cloud = listereo::backProject(depth, left, cam, 1, 80.f);
        listereo::writePly(base.str() + ".ply", cloud);
        cv::Mat top, bottom, panel;
        // Both depth pictures carry the colour bar in metres (and so keep the two rows equally wide).
        cv::hconcat(listereo::labelled(left, "left image", 0.9),
                    listereo::labelled(listereo::withDepthColourBar(listereo::overlaySparseDepth(left, sparse, 1)), "sparse LiDAR", 0.9),
                    top);
        cv::hconcat(listereo::labelled(listereo::withDepthColourBar(colour), "LiStereo dense depth", 0.9),
                    listereo::labelled(listereo::renderCloudView(listereo::backProject(depth, left, cam, 2, 60.f), left.size(), cam.fx),
                                       "dense cloud (from behind, above)", 0.9),
                    bottom);
        cv::vconcat(top, bottom, panel);
        listereo::util::writeImageFile(base.str() + "_panel.png", panel);
      }
      ++frames_;
      ROS_INFO("recorded frame %d at %.3f", frames_, depth_msg->header.stamp.toSec());
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "cannot record the frame at %.3f: %s", depth_msg->header.stamp.toSec(), e.what());
    }
  }

  std::string out_;
  int max_frames_ = 3, frames_ = 0;
  ros::WallTime last_;
  ros::WallTimer timer_;
  message_filters::Subscriber<Image> left_, depth_, sparse_;
  message_filters::Subscriber<CameraInfo> info_;
  message_filters::Synchronizer<Policy> sync_;
};

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  listereo::util::CommandLine cl("listereo_demo_recorder", "[_out:=DIR] [_max_frames:=N] [_idle_timeout:=S]", R"(
Writes what the nodelet publishes to a folder, frame by frame: colourized and KITTI 16-bit depth PNGs,
the dense cloud as PLY and a 2x2 panel. Topics: left/image, left/camera_info, depth, sparse (exact stamps).
parameters (private; rosrun: _name:=value):
  ~out DIR                the folder (default: out/demo/frames)
  ~max_frames N           PLY and panels for the first N frames; 0 = all (default: 3)
  ~idle_timeout S         [s] no new frame for this long: the replay is over, the node exits (default: 15))");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  ros::init(argc, argv, "listereo_demo_recorder");
  ros::NodeHandle nh, pnh("~");
  Recorder recorder(nh, pnh);
  ros::spin();
  ROS_INFO("recorded %d frames", recorder.frames());
  return recorder.frames() > 0 ? 0 : 1;
}
