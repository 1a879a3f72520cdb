// listereo_replay_monitor: ends a replay (replay.launch runs it required) once the nodelet's
// outputs for the bag's last frame are out, so that neither a one-frame bag (the player is done
// before the model has loaded) nor the last frame of a longer one is cut off.
//
// It reads the bag's left-image stamps with the rosbag API, subscribes to the nodelet's `stats`
// (one FusionStats per frame out, stamped as the frame's left image; the subscription also wakes
// the lazily subscribing nodelet) and exits 0 when the last stamp is out: "replay: M of N frames
// out". Frames the node drops under load (its latest-frame slot) are counted, not waited for.
// Exits 1 when no frame came out for ~idle_timeout [s] of wall time (~startup_timeout before the
// first: the model loads), naming how far it got. Parameters: `listereo_replay_monitor --help`.
#include <set>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "listereo/FusionStats.h"
#include "listereo/util/command_line.h"
#include "listereo/util/write_signals.h"

namespace {

std::set<ros::Time> leftStamps(const std::string& bag_path, const std::string& topic) {
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::set<ros::Time> stamps;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic)))
    if (const auto image = m.instantiate<sensor_msgs::Image>()) stamps.insert(image->header.stamp);
  return stamps;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  listereo::util::CommandLine cl("listereo_replay_monitor", "_bag:=FILE [_left_topic:=TOPIC] [_idle_timeout:=S] [_startup_timeout:=S]", R"(
Ends a replay once the nodelet's outputs (`stats`) for the bag's last frame are out (exit 0); exits 1
when no frame came out for too long, naming how far it got.
parameters (private; rosrun: _name:=value):
  ~bag FILE               the bag being replayed
  ~left_topic TOPIC       its left images (default: /kitti/camera_color_left/image_raw)
  ~idle_timeout S         [s] wall time without a frame out, after the first (default: 30)
  ~startup_timeout S      [s] wall time before the first frame out: the model loads (default: 120))");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  ros::init(argc, argv, "listereo_replay_monitor");
  ros::NodeHandle nh, pnh("~");
  const std::string bag = pnh.param<std::string>("bag", "");
  const std::string left_topic = pnh.param<std::string>("left_topic", "/kitti/camera_color_left/image_raw");
  const double idle_timeout = pnh.param("idle_timeout", 30.0), startup_timeout = pnh.param("startup_timeout", 120.0);
  std::set<ros::Time> expected;
  try {
    expected = leftStamps(bag, left_topic);
  } catch (const std::exception& e) {
    ROS_FATAL("replay: cannot read the bag '%s': %s", bag.c_str(), e.what());
    return 1;
  }
  if (expected.empty()) {
    ROS_FATAL("replay: the bag '%s' has no sensor_msgs/Image on %s (set left_topic)", bag.c_str(), left_topic.c_str());
    return 1;
  }
  const ros::Time last = *expected.rbegin();
  std::size_t out = 0;
  bool done = false;
  ros::WallTime last_progress = ros::WallTime::now();
  const ros::Subscriber sub = nh.subscribe<listereo::FusionStats>(
      "stats", 10, [&](const listereo::FusionStatsConstPtr& s) {
        if (!expected.count(s->header.stamp)) return;  // a looping player's or another source's frame
        ++out;
        last_progress = ros::WallTime::now();
        if (s->header.stamp == last) done = true;
      });
  ROS_INFO("replay: %zu frames in %s; waiting for the outputs of the last (%.3f)", expected.size(), bag.c_str(),
           last.toSec());
  ros::WallRate spin_rate(20);
  while (ros::ok() && !done) {
    ros::spinOnce();
    const double idle = (ros::WallTime::now() - last_progress).toSec();
    if (idle > (out ? idle_timeout : startup_timeout)) {
      ROS_ERROR("replay: %zu of %zu frames out, none for %.0f s; the last frame (%.3f) never came out (with "
                "approximate_sync:=true a bag's last set waits for a later message that never comes)",
                out, expected.size(), idle, last.toSec());
      return 1;
    }
    spin_rate.sleep();
  }
  if (!done) return 1;
  ROS_INFO("replay: %zu of %zu frames out, the last included (%zu dropped by the node under load)", out,
           expected.size(), expected.size() - out);
  return 0;
}
