// listereo_latency_probe: end-to-end latency of any perception node as its consumer sees it.
// Subscribes to one stamped output topic and, per message, records the wall time from the
// arrival of the input image with the same stamp (topic `input`, also subscribed here) to the
// arrival of the output: "left image published -> output received", independent of how /clock
// reaches the nodes during a replay. Without `input`: ROS time now - header.stamp.
// Writes a JSON summary when it shuts down; scripts/bench_node.sh runs it for LiStereo and for
// the peer stereo_image_proc in the same replay conditions.
// Parameters: `listereo_latency_probe --help`.
#include <algorithm>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include "listereo/core/statistics.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/command_line.h"
#include "listereo/util/write_signals.h"

namespace {

class LatencyProbe {
 public:
  LatencyProbe(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    out_ = pnh.param<std::string>("out", "latency.json");
    skip_ = pnh.param("skip", 3);
    duration_ = pnh.param("duration", 0.0);
    const std::string type = pnh.param<std::string>("type", "image");
    if (type == "image") sub_ = nh.subscribe("topic", 5, &LatencyProbe::onMessage<sensor_msgs::Image>, this);
    else if (type == "disparity") sub_ = nh.subscribe("topic", 5, &LatencyProbe::onMessage<stereo_msgs::DisparityImage>, this);
    else if (type == "cloud") sub_ = nh.subscribe("topic", 5, &LatencyProbe::onMessage<sensor_msgs::PointCloud2>, this);
    else throw std::invalid_argument("~type must be image, disparity or cloud, not '" + type + "'");
    topic_ = sub_.getTopic();
    if (pnh.param("use_input", true))
      input_sub_ = nh.subscribe("input", 20, &LatencyProbe::onInput, this);
  }

  void write() {
    std::lock_guard<std::mutex> lock(mutex_);
    auto pct = [&](double q) { return listereo::percentile(latencies_ms_, q); };  // NaN (JSON null) without frames
    const double wall = received_ > 0 ? (last_ - first_).toSec() : 0.0;
    const nlohmann::json j = {{"topic", topic_},
                              {"messages", received_},
                              {"timed", latencies_ms_.size()},
                              {"clock", input_sub_ ? "wall, from the input's arrival" : "ROS time - stamp"},
                              {"inputs", inputs_},
                              {"rate_hz", wall > 0 ? (received_ - 1) / wall : 0.0},
                              {"latency_ms", {{"median", pct(0.5)}, {"p95", pct(0.95)}, {"max", pct(1.0)}}}};
    listereo::util::writeFileAtomically(out_, j.dump(2) + "\n");
    ROS_INFO("%s: %zu messages, latency median %.1f ms, p95 %.1f ms -> %s", topic_.c_str(), received_, pct(0.5),
             pct(0.95), out_.c_str());
  }

 private:
  void onInput(const sensor_msgs::ImageConstPtr& msg) {
    const ros::WallTime wall = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex_);
    ++inputs_;
    input_arrival_[msg->header.stamp] = wall;
    while (input_arrival_.size() > 100) input_arrival_.erase(input_arrival_.begin());
  }

  template <class M>
  void onMessage(const boost::shared_ptr<const M>& msg) {
    const ros::Time now = ros::Time::now();
    const ros::WallTime wall = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (received_++ == 0) first_ = wall;
    last_ = wall;
    if (received_ > static_cast<std::size_t>(skip_)) {
      if (!input_sub_) {
        latencies_ms_.push_back((now - msg->header.stamp).toSec() * 1e3);
      } else if (const auto in = input_arrival_.find(msg->header.stamp); in != input_arrival_.end()) {
        latencies_ms_.push_back((wall - in->second).toSec() * 1e3);
      } else {
        ROS_WARN_THROTTLE(5.0, "output at %.3f has no input image with its stamp on %s", msg->header.stamp.toSec(),
                          input_sub_.getTopic().c_str());
      }
    }
    if (duration_ > 0 && (wall - first_).toSec() > duration_) ros::shutdown();
  }

  std::mutex mutex_;
  std::string out_, topic_;
  int skip_ = 3;
  double duration_ = 0;
  ros::Subscriber sub_, input_sub_;
  std::map<ros::Time, ros::WallTime> input_arrival_;
  std::vector<double> latencies_ms_;
  std::size_t received_ = 0, inputs_ = 0;
  ros::WallTime first_, last_;
};

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  listereo::util::CommandLine cl("listereo_latency_probe", "topic:=OUTPUT [input:=IMAGE] [_type:=image|disparity|cloud] [_out:=FILE] ...", R"(
End-to-end latency of a perception node as its consumer sees it: per message on `topic`, the wall time
from the arrival of the input image with the same stamp (`input`) to the arrival of the output.
parameters (private; rosrun: _name:=value):
  ~type NAME              the output's message type: image, disparity or cloud (default: image)
  ~out FILE               the JSON summary, written at shutdown (default: latency.json)
  ~skip N                 first outputs not counted: model warm-up (default: 3)
  ~use_input BOOL         subscribe to `input`; false: ROS time now - header.stamp (default: true)
  ~duration S             [s] wall time after the first output, then the node exits; 0 = until shut down
                          (default: 0))");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  ros::init(argc, argv, "listereo_latency_probe");
  ros::NodeHandle nh, pnh("~");
  try {
    LatencyProbe probe(nh, pnh);
    ros::spin();
    probe.write();
  } catch (const std::exception& e) {
    ROS_FATAL("listereo_latency_probe: %s", e.what());
    return 1;
  }
  return 0;
}
