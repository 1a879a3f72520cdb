// rostest for listereo/DenseDepthNodelet (test/nodelets/dense_depth.test starts the node).
// The real KITTI object frame is written into a bag with BagWriter and replayed from it;
// the bad-input matrix is published to the live node, and /rosout is read for its reports.
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <mutex>

#include <opencv2/imgcodecs.hpp>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <nodelet/loader.h>
#include <ros/console.h>
#include <ros/network.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "listereo/FusionStats.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/pipeline_options.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/eval/evaluator.h"
#include "listereo/eval/holdout.h"
#include "listereo/rosio/bag_frame_reader.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/conversions.h"

using namespace listereo;
const listereo::rosio::BagNames& names = listereo::rosio::kKitti2BagNames;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";
constexpr double kWait = 30.0;  // [s] generous: inference on a loaded 2-core CI machine

// The five inputs of one frame, as messages.
struct InputMsgs {
  sensor_msgs::Image left, right;
  sensor_msgs::CameraInfo left_info, right_info;
  sensor_msgs::PointCloud2 cloud;

  void stamp(const ros::Time& t) {
    left.header.stamp = right.header.stamp = left_info.header.stamp = right_info.header.stamp = cloud.header.stamp = t;
  }
};

// Latest message of one output topic.
template <class M>
struct Latest {
  std::mutex m;
  boost::shared_ptr<const M> msg;
  void cb(const boost::shared_ptr<const M>& p) {
    std::lock_guard<std::mutex> l(m);
    msg = p;
  }
  boost::shared_ptr<const M> get() {
    std::lock_guard<std::mutex> l(m);
    return msg;
  }
};

class DenseDepthNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    nh_ = new ros::NodeHandle;
    writeAndReadBag();
    pub_left_ = nh_->advertise<sensor_msgs::Image>(names.left_image, 5);
    pub_right_ = nh_->advertise<sensor_msgs::Image>(names.right_image, 5);
    pub_left_info_ = nh_->advertise<sensor_msgs::CameraInfo>(names.left_info, 5);
    pub_right_info_ = nh_->advertise<sensor_msgs::CameraInfo>(names.right_info, 5);
    pub_cloud_ = nh_->advertise<sensor_msgs::PointCloud2>(names.cloud, 5);
    rosout_ = nh_->subscribe("/rosout", 100, &DenseDepthNodeTest::onLog);
    spinner_ = new ros::AsyncSpinner(2);
    spinner_->start();
  }

  // The bag is the replay source: one real frame written by the project's writer, read back raw.
  static void writeAndReadBag() {
    StereoLidarFrame f;
    f.left = cv::imread(kFrame + "left.png");
    f.right = cv::imread(kFrame + "right.png");
    f.scan = readVelodyneBin(kFrame + "lidar.bin");
    f.stamp_ns = 1317000000000000000LL;
    const StereoLidarRig rig = loadKittiObjectCalib(kFrame + "calib.txt", f.left.size());
    const std::string path = ::testing::TempDir() + "nodelet_replay.bag";
    {
      listereo::rosio::BagWriter writer(path, rig);
      writer.write(f);
      writer.close();
    }
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      if (m.getTopic() == names.left_image) good_.left = *m.instantiate<sensor_msgs::Image>();
      if (m.getTopic() == names.right_image) good_.right = *m.instantiate<sensor_msgs::Image>();
      if (m.getTopic() == names.left_info) good_.left_info = *m.instantiate<sensor_msgs::CameraInfo>();
      if (m.getTopic() == names.right_info) good_.right_info = *m.instantiate<sensor_msgs::CameraInfo>();
      if (m.getTopic() == names.cloud) good_.cloud = *m.instantiate<sensor_msgs::PointCloud2>();
      if (m.getTopic() == names.tf_static) tf_static_ = *m.instantiate<tf2_msgs::TFMessage>();
    }
    camera_ = StereoCamera::fromProjections(listereo::rosio::projectionFromCameraInfo(good_.left_info),
                                            listereo::rosio::projectionFromCameraInfo(good_.right_info),
                                            rig.camera.size, rig.camera.size);
  }

  static void onLog(const rosgraph_msgs::LogConstPtr& log) {
    if (log->name.find("dense_depth") == std::string::npos) return;
    std::lock_guard<std::mutex> l(log_mutex_);
    logs_.push_back(*log);
  }

  static void broadcastTf() {
    static tf2_ros::StaticTransformBroadcaster broadcaster;
    broadcaster.sendTransform(tf_static_.transforms);
  }

  // Once the node subscribes to its inputs (an output has a subscriber): the static tf, and time for it
  // to arrive. False when the node did not subscribe within 10 s.
  static bool inputsSubscribedWithTf() {
    if (!waitFor([] { return pub_left_.getNumSubscribers() > 0 && pub_cloud_.getNumSubscribers() > 0; }, 10.0))
      return false;
    broadcastTf();
    ros::WallDuration(0.5).sleep();
    return true;
  }

  // Publishes one set; `skip_right_info` leaves that input out.
  static void publish(InputMsgs m, const ros::Time& stamp, bool skip_right_info = false) {
    m.stamp(stamp);
    pub_left_info_.publish(m.left_info);
    if (!skip_right_info) pub_right_info_.publish(m.right_info);
    pub_cloud_.publish(m.cloud);
    pub_right_.publish(m.right);
    pub_left_.publish(m.left);
  }

  static ros::Time nextStamp() {
    static double t = 1317000001.0;
    t += 1.0;  // far beyond max_interval: sets never mix
    return ros::Time(t);
  }

  template <class Pred>
  static bool waitFor(Pred pred, double timeout = kWait) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < end) {
      if (pred()) return true;
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }

  // The pid of a node, asked of the node itself (getPid on its XML-RPC server): the master keeps
  // crashed nodes listed, so only the process answers whether it is alive. 0 when it does not answer.
  static int pidOf(const std::string& node) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = node;
    if (!ros::master::execute("lookupNode", args, result, payload, false)) return 0;
    std::string host;
    std::uint32_t port = 0;
    if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return 0;
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpc::XmlRpcValue req, res;
    req[0] = ros::this_node::getName();
    if (!client.execute("getPid", req, res) || res.getType() != XmlRpc::XmlRpcValue::TypeArray || res.size() < 3 ||
        static_cast<int>(res[0]) != 1)
      return 0;
    return static_cast<int>(res[2]);
  }

  static bool alive(int pid) { return pid > 0 && ::kill(pid, 0) == 0; }

  // The node's report (WARN or worse) containing `text`, since `since` (wall clock of the log).
  static bool reported(const std::string& text, const ros::Time& after_stamp) {
    std::lock_guard<std::mutex> l(log_mutex_);
    for (const auto& log : logs_)
      if (log.level >= rosgraph_msgs::Log::WARN && log.msg.find(text) != std::string::npos &&
          log.header.stamp >= after_stamp)
        return true;
    return false;
  }

  static ros::NodeHandle* nh_;
  static ros::AsyncSpinner* spinner_;
  static ros::Publisher pub_left_, pub_right_, pub_left_info_, pub_right_info_, pub_cloud_;
  static ros::Subscriber rosout_;
  static InputMsgs good_;
  static tf2_msgs::TFMessage tf_static_;
  static StereoCamera camera_;
  static std::mutex log_mutex_;
  static std::deque<rosgraph_msgs::Log> logs_;
};

ros::NodeHandle* DenseDepthNodeTest::nh_;
ros::AsyncSpinner* DenseDepthNodeTest::spinner_;
ros::Publisher DenseDepthNodeTest::pub_left_, DenseDepthNodeTest::pub_right_, DenseDepthNodeTest::pub_left_info_,
    DenseDepthNodeTest::pub_right_info_, DenseDepthNodeTest::pub_cloud_;
ros::Subscriber DenseDepthNodeTest::rosout_;
InputMsgs DenseDepthNodeTest::good_;
tf2_msgs::TFMessage DenseDepthNodeTest::tf_static_;
StereoCamera DenseDepthNodeTest::camera_;
std::mutex DenseDepthNodeTest::log_mutex_;
std::deque<rosgraph_msgs::Log> DenseDepthNodeTest::logs_;

}  // namespace

namespace {
// Both images `side` x `side` px (their top-left corner) and camera_infos that say so.
void shrink(InputMsgs& m, int side) {
  for (sensor_msgs::Image* image : {&m.left, &m.right}) {
    const std::uint32_t pixel = image->step / image->width;
    std::vector<std::uint8_t> data;
    for (int r = 0; r < side; ++r)
      data.insert(data.end(), image->data.begin() + r * image->step, image->data.begin() + r * image->step + side * pixel);
    image->width = image->height = static_cast<std::uint32_t>(side);
    image->step = side * pixel;
    image->data = data;
  }
  for (sensor_msgs::CameraInfo* info : {&m.left_info, &m.right_info}) info->width = info->height = side;
}
}  // namespace

// Runs first (gtest keeps declaration order): nothing subscribes to an output yet.
TEST_F(DenseDepthNodeTest, LazySubscription) {
  // Let the node come up and connect to our publishers if it (wrongly) would.
  ASSERT_TRUE(waitFor([] { return ros::master::check(); }, 10.0));
  ros::WallDuration(3.0).sleep();
  EXPECT_EQ(pub_left_.getNumSubscribers(), 0u) << "the node subscribed to its inputs with no output subscriber";
  EXPECT_EQ(pub_cloud_.getNumSubscribers(), 0u);

  Latest<sensor_msgs::Image> depth;
  ros::Subscriber sub = nh_->subscribe("/listereo/depth/image", 1, &Latest<sensor_msgs::Image>::cb, &depth);
  EXPECT_TRUE(waitFor([] { return pub_left_.getNumSubscribers() > 0 && pub_cloud_.getNumSubscribers() > 0; }, 10.0))
      << "a subscriber to depth/image did not start the input subscription";
  sub.shutdown();
  EXPECT_TRUE(waitFor([] { return pub_left_.getNumSubscribers() == 0; }, 10.0))
      << "the node kept its inputs after the last output subscriber left";
}

TEST_F(DenseDepthNodeTest, ReplayedFrameGivesConsistentOutputs) {
  Latest<sensor_msgs::Image> depth, confidence, sparse;
  Latest<sensor_msgs::CameraInfo> depth_info;
  Latest<stereo_msgs::DisparityImage> disparity;
  Latest<sensor_msgs::PointCloud2> points;
  Latest<FusionStats> stats;
  auto s1 = nh_->subscribe("/listereo/depth/image", 1, &Latest<sensor_msgs::Image>::cb, &depth);
  auto s2 = nh_->subscribe("/listereo/depth/camera_info", 1, &Latest<sensor_msgs::CameraInfo>::cb, &depth_info);
  auto s3 = nh_->subscribe("/listereo/confidence/image", 1, &Latest<sensor_msgs::Image>::cb, &confidence);
  auto s4 = nh_->subscribe("/listereo/sparse_depth/image", 1, &Latest<sensor_msgs::Image>::cb, &sparse);
  auto s5 = nh_->subscribe("/listereo/disparity", 1, &Latest<stereo_msgs::DisparityImage>::cb, &disparity);
  auto s6 = nh_->subscribe("/listereo/points", 1, &Latest<sensor_msgs::PointCloud2>::cb, &points);
  auto s7 = nh_->subscribe("/listereo/stats", 1, &Latest<FusionStats>::cb, &stats);
  ASSERT_TRUE(inputsSubscribedWithTf());

  const ros::Time t = nextStamp();
  publish(good_, t);
  auto all = [&] {
    for (auto p : {depth.get(), confidence.get(), sparse.get()})
      if (!p || p->header.stamp != t) return false;
    return depth_info.get() && disparity.get() && disparity.get()->header.stamp == t && points.get() &&
           points.get()->header.stamp == t && stats.get() && stats.get()->header.stamp == t;
  };
  ASSERT_TRUE(waitFor(all)) << "not every output arrived for the replayed frame";

  const int W = camera_.size.width, H = camera_.size.height;
  for (auto img : {depth.get(), confidence.get(), sparse.get()}) {
    EXPECT_EQ(img->encoding, "32FC1");
    EXPECT_EQ(static_cast<int>(img->width), W);
    EXPECT_EQ(static_cast<int>(img->height), H);
    EXPECT_EQ(img->header.frame_id, names.left_frame);
  }
  EXPECT_EQ(depth_info.get()->header.stamp, t);

  // DisparityImage agrees with camera_info, and depth = f*T / disparity on valid pixels.
  const auto& d = *disparity.get();
  EXPECT_NEAR(d.f, camera_.fx, 1e-3);
  EXPECT_NEAR(d.T, camera_.baseline, 1e-6);
  EXPECT_EQ(d.image.encoding, "32FC1");
  EXPECT_EQ(static_cast<int>(d.valid_window.width), W);
  EXPECT_GT(d.max_disparity, d.min_disparity);
  const cv::Mat dm = listereo::rosio::depthImageFromMsg(d.image);  // same layout; 0 where not valid
  const cv::Mat zm = listereo::rosio::depthImageFromMsg(*depth.get());
  const cv::Mat cm = listereo::rosio::depthImageFromMsg(*confidence.get());
  int checked = 0;
  for (int r = 0; r < H; r += 7)
    for (int c = 0; c < W; c += 7) {
      const float disp = dm.at<float>(r, c), z = zm.at<float>(r, c);
      ASSERT_GE(cm.at<float>(r, c), 0.f);
      ASSERT_LE(cm.at<float>(r, c), 1.f + 1e-6f);
      if (disp <= 0 || z <= 0) continue;
      ASSERT_NEAR(z, d.f * d.T / disp, 1e-3 * z + 1e-3);
      ++checked;
    }
  EXPECT_GT(checked, 1000);

  // points: organized, decimated by points_decimation (2 in the .test).
  const auto& pc = *points.get();
  EXPECT_EQ(pc.width * pc.height, static_cast<std::uint32_t>(((W + 1) / 2) * ((H + 1) / 2)));
  EXPECT_EQ(pc.header.frame_id, names.left_frame);
  EXPECT_EQ(pc.fields.size(), 4u);

  const cv::Mat sm = listereo::rosio::depthImageFromMsg(*sparse.get());
  EXPECT_GT(cv::countNonZero(sm), 15000);  // ~17.8k returns of this scan fall into the image
  EXPECT_EQ(stats.get()->lidar_points_in_image, static_cast<std::uint32_t>(cv::countNonZero(sm)));
  EXPECT_GT(stats.get()->network_ms, 0.f);
  // The non-network stages are timed one by one (each ran here: the cloud input, anchoring and the mask are on,
  // and depth, disparity and points have subscribers).
  EXPECT_GT(stats.get()->conversion_ms, 0.f);
  EXPECT_GE(stats.get()->tf_ms, 0.f);
  EXPECT_GT(stats.get()->anchoring_ms, 0.f);
  EXPECT_GT(stats.get()->mask_ms, 0.f);
  EXPECT_GT(stats.get()->depth_msg_ms, 0.f);
  EXPECT_GT(stats.get()->disparity_msg_ms, 0.f);
  EXPECT_GT(stats.get()->points_msg_ms, 0.f);
  EXPECT_LE(stats.get()->depth_msg_ms + stats.get()->disparity_msg_ms + stats.get()->points_msg_ms,
            stats.get()->publishing_ms + 1e-3f);
  // The Engine's stages each on their own (the network is not "the rest" of the call), and all the
  // worker's stages within its whole frame.
  const auto last = stats.get();
  const FusionStats& st = *last;
  EXPECT_GT(st.preprocessing_ms, 0.f);
  EXPECT_GT(st.confidence_ms, 0.f);
  EXPECT_GT(st.output_ms, 0.f);
  EXPECT_GT(st.network_ms, st.preprocessing_ms + st.anchoring_ms) << "the lite network dominates a frame";
  EXPECT_LE(st.conversion_ms + st.tf_ms + st.projection_ms + st.preprocessing_ms + st.network_ms + st.confidence_ms +
                st.output_ms + st.anchoring_ms + st.mask_ms + st.publishing_ms,
            st.total_ms + 1e-3f);
  EXPECT_FALSE(st.adaptation_on);
  EXPECT_EQ(st.adaptation_steps, 0u);

  // mask_above_scan (on in dense_depth.test, margin as the core default): no depth and no disparity
  // exactly above the scan's top ring, the network's depth everywhere else.
  const cv::Mat above = aboveScanMask(sm);
  const int masked = cv::countNonZero(above);
  EXPECT_GT(masked, W * H / 10);  // the sky and tree tops of this frame: about the top third
  int mismatched = 0;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const bool hidden = above.at<std::uint8_t>(r, c) != 0;
      mismatched += hidden != (zm.at<float>(r, c) == 0) || (hidden && dm.at<float>(r, c) > 0);
    }
  EXPECT_EQ(mismatched, 0);
  EXPECT_NEAR(stats.get()->above_scan_fraction, masked / static_cast<double>(W * H), 1e-6);
}

// listereo_eval runs the method as the node runs it: the bag read back by the evaluator's reader, projected
// with config/pipeline.yaml, gives every method exactly the sparse depth the node publishes for that frame.
TEST_F(DenseDepthNodeTest, OfflineEvaluatorSeesTheNodesSparseDepth) {
  Latest<sensor_msgs::Image> sparse;
  auto sub = nh_->subscribe("/listereo/sparse_depth/image", 1, &Latest<sensor_msgs::Image>::cb, &sparse);
  ASSERT_TRUE(inputsSubscribedWithTf());
  const ros::Time t = nextStamp();
  publish(good_, t);
  ASSERT_TRUE(waitFor([&] { return sparse.get() && sparse.get()->header.stamp == t; }));
  const cv::Mat node = listereo::rosio::depthImageFromMsg(*sparse.get());

  // What a method sees in listereo_eval (default protocol on a frame without ground truth: pixels:0.2).
  struct Recorder : eval::DepthMethod {
    cv::Mat input;
    std::string name() const override { return "recorder"; }
    std::string description() const override { return "keeps its input"; }
    cv::Mat complete(const eval::MethodInput& in) override {
      input = in.sparse.clone();
      return cv::Mat::zeros(in.sparse.size(), CV_32FC1);
    }
  };
  auto recorder = std::make_unique<Recorder>();
  Recorder* seen = recorder.get();
  std::vector<std::unique_ptr<eval::DepthMethod>> methods;
  methods.push_back(std::move(recorder));
  eval::EvalOptions options;
  options.pipeline = loadPipelineOptions(std::string(LISTEREO_CONFIG_DIR) + "/pipeline.yaml");
  eval::Evaluator evaluator(std::move(methods), options);
  listereo::rosio::BagFrameReader(listereo::rosio::BagReaderOptions{})
      .read(::testing::TempDir() + "nodelet_replay.bag",
            [&](const StereoLidarFrame& f, const StereoLidarRig& rig) { evaluator.addFrame(f, rig); });
  ASSERT_EQ(evaluator.frames(), 1u);
  const cv::Mat expected = eval::holdOut(node, options.held_out).input;
  ASSERT_EQ(seen->input.size(), expected.size());
  EXPECT_GT(cv::countNonZero(expected), 10000);
  EXPECT_EQ(cv::countNonZero(cv::abs(seen->input - expected) > 1e-4f), 0)
      << "listereo_eval projects the frame differently from the node (" << describe(options.pipeline) << ")";
}

// Each bad input: a report that names the problem, the node stays alive, the next good frame is processed.
TEST_F(DenseDepthNodeTest, BadInputMatrix) {
  Latest<sensor_msgs::Image> depth;
  auto sub = nh_->subscribe("/listereo/depth/image", 1, &Latest<sensor_msgs::Image>::cb, &depth);
  ASSERT_TRUE(inputsSubscribedWithTf());

  const int pid = pidOf("/listereo/dense_depth");
  ASSERT_TRUE(alive(pid)) << "no process answers for /listereo/dense_depth";
  const std::string W = std::to_string(camera_.size.width), H = std::to_string(camera_.size.height);
  struct Case {
    const char* name;
    std::function<void(InputMsgs&)> spoil;
    std::string report;
    bool skip_right_info = false;
    std::string also = "";     // a second report, when the case has two
    std::string never = "";    // a report that must not come (since the bad set)
  };
  const std::vector<Case> cases = {
      {"wrong image encoding", [](InputMsgs& m) { m.left.encoding = "16UC1"; },
       "left image: image (frame " + std::string(names.left_frame) +
           "): encoding \"16UC1\" is not supported for colour images"},
      {"left/right size mismatch",
       [](InputMsgs& m) {
         m.right.width /= 2;
         m.right.step /= 2;
         m.right.data.resize(m.right.step * m.right.height);
       },
       "image size: left " + W + "x" + H + " and right " + std::to_string(camera_.size.width / 2) + "x" + H +
           " images do not both match camera_info's " + W + "x" + H},
      {"cloud without x/y/z",
       [](InputMsgs& m) {
         for (auto& f : m.cloud.fields) f.name = "a" + f.name;
       },
       "cloud: PointCloud2 (frame " + std::string(names.lidar_frame) + "): no field \"x\" (x, y, z are required)"},
      // Item 1 of the fault-injection report: width*height*point_step wraps around; it segfaulted.
      {"cloud header whose sizes wrap around",
       [](InputMsgs& m) {
         m.cloud.width = m.cloud.height = 1u << 30;
         m.cloud.row_step = 0;
         m.cloud.data.resize(64);
       },
       "cloud: PointCloud2 (frame " + std::string(names.lidar_frame) + "): data has 64 bytes, " +
           std::to_string(64 / good_.cloud.point_step) + " points of point_step " +
           std::to_string(good_.cloud.point_step) + ", but width*height = 1073741824*1073741824"},
      // (The same header with one row, where row_step is not compared, is the same problem: one report per
      // 5 s; test_rosio_message_fuzz's WrappingCloudHeaderIsRefused checks its message.)
      // Item 6: checked before the lookup, one report instead of tf2's error on every poll.
      {"cloud with an empty frame_id", [](InputMsgs& m) { m.cloud.header.frame_id = ""; },
       "frame_id: cloud has an empty frame_id", false, "", "no transform"},
      {"NaN-only cloud",
       [](InputMsgs& m) {
         for (std::size_t i = 0; i + 12 <= m.cloud.data.size(); i += m.cloud.point_step) {
           const float nan = std::nanf("");
           for (int k = 0; k < 3; ++k) std::memcpy(&m.cloud.data[i + 4 * k], &nan, 4);
         }
       },
       "put no LiDAR depth into the image",
       false, "no LiDAR return in this frame: depth is blanked above the last scan's top"},
      {"empty cloud",
       [](InputMsgs& m) {
         m.cloud.width = 0;
         m.cloud.row_step = 0;
         m.cloud.data.clear();
       },
       "empty cloud (0 points)"},
      {"missing tf", [](InputMsgs& m) { m.cloud.header.frame_id = "lidar_without_tf"; },
       "no transform lidar_without_tf -> " + std::string(names.left_frame)},
      {"missing right camera_info", [](InputMsgs&) {},
       "missing input: right camera_info (" + std::string(names.right_info) + ") stopped ", true},
      // #31 item 1: a 1x1 pair passed every check and the node died in the correlation layer (SIGSEGV).
      {"1x1 stereo pair", [](InputMsgs& m) { shrink(m, 1); },
       "camera_info: left camera_info (frame " + std::string(names.left_frame) +
           "): image size 1x1 px is below the smallest the network runs on, 16x16 px"},
      {"camera_info with a focal length of 1e300 px",
       [](InputMsgs& m) {
         for (auto* info : {&m.left_info, &m.right_info}) info->P[0] = info->P[5] = 1e300;
       },
       "px is above 1000000 px: not a camera"},
      {"camera_info with zero focal length",
       [](InputMsgs& m) {
         for (auto* info : {&m.left_info, &m.right_info}) info->P[0] = info->P[5] = 0;
       },
       "camera_info: camera_info P matrices (left ", false, "focal length must be positive (fx=0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    InputMsgs bad = good_;
    c.spoil(bad);
    const ros::Time t_bad = nextStamp();
    const ros::Time since = ros::Time::now();
    // The watchdog case needs the other inputs to keep arriving for longer than its 3 s window.
    const int repeats = c.skip_right_info ? 40 : 1;
    bool seen = false;
    for (int i = 0; i < repeats && !seen; ++i) {
      publish(bad, i == 0 ? t_bad : nextStamp(), c.skip_right_info);
      seen = waitFor([&] { return reported(c.report, since); }, c.skip_right_info ? 0.2 : kWait);
    }
    EXPECT_TRUE(seen) << "no WARN/ERROR containing '" << c.report << "'";
    if (!c.also.empty()) EXPECT_TRUE(waitFor([&] { return reported(c.also, since); }, 5.0)) << c.also;

    const ros::Time t_good = nextStamp();
    publish(good_, t_good);
    EXPECT_TRUE(waitFor([&] { return depth.get() && depth.get()->header.stamp == t_good; }))
        << "the good frame after the bad one was not processed";
    if (!c.never.empty()) EXPECT_FALSE(reported(c.never, since)) << "reported '" << c.never << "'";
    ASSERT_TRUE(alive(pid)) << "the node's process died at this case";
  }
  EXPECT_EQ(pidOf("/listereo/dense_depth"), pid) << "the node was restarted or does not answer";
}

// Item 8: a set republished with the same stamps is processed once.
TEST_F(DenseDepthNodeTest, ARepeatedSetIsProcessedOnce) {
  Latest<FusionStats> stats;
  std::atomic<int> count{0};
  const ros::Time t = nextStamp();
  auto sub = nh_->subscribe<FusionStats>("/listereo/stats", 10, [&](const listereo::FusionStatsConstPtr& m) {
    if (m->header.stamp == t) ++count;
  });
  ASSERT_TRUE(inputsSubscribedWithTf());
  const ros::Time since = ros::Time::now();
  publish(good_, t);
  ASSERT_TRUE(waitFor([&] { return count.load() == 1; }));
  publish(good_, t);
  EXPECT_TRUE(waitFor([&] { return reported("was processed already: skipping its repeat", since); }));
  ros::WallDuration(1.0).sleep();
  EXPECT_EQ(count.load(), 1);
}

// dynamic_reconfigure: lidar_anchoring off changes the published depth at the returns from the next frame;
// a value the start-up checks refuse is refused here too, and the node answers with its running values.
TEST_F(DenseDepthNodeTest, ReconfigureChangesTheNextFrame) {
  Latest<sensor_msgs::Image> depth, sparse;
  Latest<FusionStats> stats;
  auto s1 = nh_->subscribe("/listereo/depth/image", 1, &Latest<sensor_msgs::Image>::cb, &depth);
  auto s2 = nh_->subscribe("/listereo/sparse_depth/image", 1, &Latest<sensor_msgs::Image>::cb, &sparse);
  auto s3 = nh_->subscribe("/listereo/stats", 1, &Latest<FusionStats>::cb, &stats);
  ASSERT_TRUE(inputsSubscribedWithTf());
  auto frame = [&] {
    const ros::Time t = nextStamp();
    publish(good_, t);
    EXPECT_TRUE(waitFor([&] {
      return depth.get() && depth.get()->header.stamp == t && sparse.get() && sparse.get()->header.stamp == t &&
             stats.get() && stats.get()->header.stamp == t;
    }));
    return std::make_pair(listereo::rosio::depthImageFromMsg(*depth.get()), listereo::rosio::depthImageFromMsg(*sparse.get()));
  };
  auto set = [](const std::string& name, auto value) {
    dynamic_reconfigure::Reconfigure srv;
    if constexpr (std::is_same_v<decltype(value), bool>) {
      dynamic_reconfigure::BoolParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.bools.push_back(p);
    } else {
      dynamic_reconfigure::DoubleParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.doubles.push_back(p);
    }
    EXPECT_TRUE(ros::service::call("/listereo/dense_depth/set_parameters", srv)) << name;
    return srv.response.config;
  };
  ASSERT_TRUE(ros::service::waitForService("/listereo/dense_depth/set_parameters", 10000));
  const auto [anchored, returns_depth] = frame();
  const cv::Mat returns = returns_depth > 0;
  const double anchored_error = cv::norm(anchored, returns_depth, cv::NORM_L1, returns);
  EXPECT_GT(stats.get()->anchoring_ms, 0.f);

  set("lidar_anchoring", false);
  const auto [raw, unused] = frame();
  EXPECT_EQ(stats.get()->anchoring_ms, 0.f) << "anchoring off: the frame had returns, but no anchoring ran";
  // The rostest's network is untrained (lite_init.pt): alone, it is far from the returns.
  EXPECT_GT(cv::norm(raw, returns_depth, cv::NORM_L1, returns), 2 * anchored_error);
  bool anchoring = true;
  EXPECT_TRUE(ros::param::get("/listereo/dense_depth/lidar_anchoring", anchoring));
  EXPECT_FALSE(anchoring) << "the parameter server holds the value in force";

  const ros::Time since = ros::Time::now();
  const dynamic_reconfigure::Config answer = set("min_range", 500.0);  // above max_range (120 m)
  for (const auto& d : answer.doubles)
    if (d.name == "min_range") EXPECT_EQ(d.value, 2.5) << "answered with the running value";
  EXPECT_TRUE(waitFor([&] { return reported("reconfiguration refused, keeping the running values: ~min_range = 500", since); }, 5.0));
  set("lidar_anchoring", true);
  const auto [again, unused2] = frame();
  EXPECT_NEAR(cv::norm(again, returns_depth, cv::NORM_L1, returns), anchored_error, 1e-3 * anchored_error + 1e-3)
      << "anchored again, with min_range as before";
}

namespace {

// Everything this process logs, as rosconsole formats it (the nodelet loaded in-process below logs here).
struct LogCapture : ros::console::LogAppender {
  std::mutex m;
  std::vector<std::string> lines;
  void log(ros::console::Level, const char* str, const char*, const char*, int) override {
    std::lock_guard<std::mutex> l(m);
    lines.emplace_back(str);
  }
  bool has(const std::string& text) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& line : lines)
      if (line.find(text) != std::string::npos) return true;
    return false;
  }
};

}  // namespace

// Items 3 and 5: start-up parameters. The nodelet is loaded into this process (nodelet::Loader, as a
// manager would) so that its start-up messages are read where they are logged.
TEST_F(DenseDepthNodeTest, StartUpParametersAreCheckedAndThreadsBounded) {
  std::string model;
  ASSERT_TRUE(ros::param::get("/listereo/dense_depth/model", model));
  LogCapture capture;
  ros::console::register_appender(&capture);
  nodelet::Loader loader(false);

  const std::string bad = "/params_test/bad";
  ros::param::set(bad + "/model", model);
  ros::param::set(bad + "/threads", std::string("abc"));
  ros::param::set(bad + "/approximate_sync", std::string("yes"));
  ros::param::set(bad + "/lidar_input", std::string("velodyne"));
  ros::param::set(bad + "/min_range", 50);
  ros::param::set(bad + "/max_range", 10);
  ros::param::set(bad + "/points_decimation", 0);
  ros::param::set(bad + "/queue_size", -5);
  ros::param::set(bad + "/queue_sise", 5);
  EXPECT_FALSE(loader.load(bad, "listereo/DenseDepthNodelet", {}, {})) << "started with invalid parameters";
  for (const char* text : {"invalid parameter ~threads = \"abc\" (a string): must be an integer >= 0",
                           "invalid parameter ~approximate_sync = \"yes\" (a string): must be true or false",
                           "invalid parameter ~lidar_input = \"velodyne\" (a string): must be one of cloud, sparse_depth",
                           "invalid parameter ~min_range = 50 and max_range = 10 [m]: min_range must be less than max_range",
                           "invalid parameter ~points_decimation = 0: must be an integer >= 1",
                           "invalid parameter ~queue_size = -5: must be 1 to 100", "unknown parameter ~queue_sise = 5"})
    EXPECT_TRUE(capture.has(text)) << text;

  // #31 items 4, 6, 7: a huge queue grew RSS by gigabytes; a huge tf_timeout threw from ros::Duration with no
  // message; an unwritable adaptation_output was found only at the first save, minutes later.
  const std::string huge = "/params_test/huge";
  ros::param::set(huge + "/model", model);
  ros::param::set(huge + "/queue_size", 2000000000);
  ros::param::set(huge + "/tf_timeout", 1e10);
  EXPECT_FALSE(loader.load(huge, "listereo/DenseDepthNodelet", {}, {})) << "started with a huge queue_size";
  for (const char* text : {"invalid parameter ~queue_size = 2000000000: must be 1 to 100",
                           "invalid parameter ~tf_timeout = 1e+10: must be a number from 0 to 60 [s]"})
    EXPECT_TRUE(capture.has(text)) << text;
  const std::string unwritable = "/params_test/unwritable";
  ros::param::set(unwritable + "/model", model);
  ros::param::set(unwritable + "/online_adaptation", true);
  ros::param::set(unwritable + "/adaptation_output", std::string("/nonexistent_folder/adapted.pt"));
  EXPECT_FALSE(loader.load(unwritable, "listereo/DenseDepthNodelet", {}, {})) << "started with an unwritable output";
  EXPECT_TRUE(capture.has("cannot start the online adaptation")) << "no message about the adaptation output";
  EXPECT_TRUE(capture.has("/nonexistent_folder")) << "the message does not name the folder";

  const std::string many = "/params_test/many_threads";
  ros::param::set(many + "/model", model);
  ros::param::set(many + "/threads", 100000);
  const ros::WallTime t0 = ros::WallTime::now();
  EXPECT_TRUE(loader.load(many, "listereo/DenseDepthNodelet", {}, {}));
  EXPECT_LT((ros::WallTime::now() - t0).toSec(), 60.0);
  EXPECT_TRUE(capture.has("~threads = 100000 is more than the ")) << "no message about the bounded threads";
  EXPECT_TRUE(capture.has(" cores present: using "));
  loader.clear();
  ros::console::deregister_appender(&capture);
}

// Online adaptation: a nodelet with online_adaptation:=true (loaded into this process, fed the test's frames)
// publishes depth, reports its adapter's steps on /diagnostics and saves the adapted weights at shutdown.
TEST_F(DenseDepthNodeTest, OnlineAdaptationStepsAreReportedAndSavedAtShutdown) {
  std::string model;
  ASSERT_TRUE(ros::param::get("/listereo/dense_depth/model", model));
  const std::string ns = "/online_test", name = ns + "/dense_depth";
  const std::string out = ::testing::TempDir() + "online_adapted.pt";
  std::remove(out.c_str());
  ros::param::set(name + "/model", model);
  ros::param::set(name + "/tf_timeout", 0.3);
  ros::param::set(name + "/online_adaptation", true);
  ros::param::set(name + "/adaptation_period", 1);
  ros::param::set(name + "/adaptation_output", out);
  const nodelet::M_string remap = {{ns + "/left/image_rect_color", names.left_image},
                                   {ns + "/right/image_rect_color", names.right_image},
                                   {ns + "/left/camera_info", names.left_info},
                                   {ns + "/right/camera_info", names.right_info},
                                   {ns + "/velodyne_points", names.cloud}};
  std::atomic<int> depth_frames{0};
  std::atomic<long> steps{-1};
  Latest<FusionStats> stats;
  ros::Subscriber depth = nh_->subscribe<sensor_msgs::Image>(
      ns + "/depth/image", 5, [&](const sensor_msgs::ImageConstPtr&) { ++depth_frames; });
  ros::Subscriber stats_sub = nh_->subscribe(ns + "/stats", 5, &Latest<FusionStats>::cb, &stats);
  ros::Subscriber diagnostics = nh_->subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
        for (const auto& status : a->status)
          if (status.name.find("online_test") != std::string::npos)
            for (const auto& kv : status.values)
              if (kv.key == "adaptation steps") steps = std::stol(kv.value);
      });
  {
    nodelet::Loader loader(false);
    ASSERT_TRUE(loader.load(name, "listereo/DenseDepthNodelet", remap, {}));
    broadcastTf();
    ASSERT_TRUE(waitFor([&] { return depth.getNumPublishers() > 0; }));
    // A frame a second until the adapter has taken a step and said so (a step of the lite model on a
    // 1024x256 crop: about a frame's inference).
    EXPECT_TRUE(waitFor([&] {
      publish(good_, nextStamp());
      ros::WallDuration(1.0).sleep();
      return depth_frames > 0 && steps >= 1 && stats.get() && stats.get()->adaptation_steps >= 1;
    }, 180.0)) << depth_frames << " depth frames, " << steps << " adapter steps reported";
    // FusionStats carries the adapter's state too (a frame's stats are filled before it is offered).
    const auto s = stats.get();
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->adaptation_on);
    EXPECT_GE(s->adaptation_steps, 1u);
    EXPECT_GT(s->adaptation_last_loss, 0.f);
    EXPECT_GT(s->adaptation_s_per_step, 0.f);
    EXPECT_EQ(s->adaptation_reverts, 0u);
    EXPECT_EQ(s->adaptation_frames_without_lidar, 0u) << "every test frame has returns";
    loader.clear();  // the nodelet's shutdown: the adapter checks and saves
  }
  EXPECT_TRUE(std::ifstream(out).good()) << "no adapted weights at " << out;
  std::remove(out.c_str());
}

// An input withheld (the right camera_info; issue 34), with the largest queue_size, which the test's 10 Hz does not
// fill in 5 s (issue 31, item 4): /diagnostics names it at WARN or ERROR within 5 s of the node's start, not level 0
// "waiting for input".
TEST_F(DenseDepthNodeTest, AWithheldInputIsOnDiagnosticsWithinFiveSeconds) {
  std::string model;
  ASSERT_TRUE(ros::param::get("/listereo/dense_depth/model", model));
  const std::string ns = "/watchdog_test", name = ns + "/dense_depth";
  ros::param::set(name + "/model", model);
  ros::param::set(name + "/queue_size", 100);  // the largest allowed: 10 s of sets at 10 Hz, twice the 5 s here
  const std::string withheld = ns + "/withheld/camera_info";  // nobody publishes it
  const nodelet::M_string remap = {{ns + "/left/image_rect_color", names.left_image},
                                   {ns + "/right/image_rect_color", names.right_image},
                                   {ns + "/left/camera_info", names.left_info},
                                   {ns + "/right/camera_info", withheld},
                                   {ns + "/velodyne_points", names.cloud}};
  std::mutex m;
  diagnostic_msgs::DiagnosticStatus seen;
  ros::Subscriber diagnostics = nh_->subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
        for (const auto& status : a->status)
          if (status.name.find("watchdog_test") != std::string::npos && status.name.find("LiStereo pipeline") != std::string::npos) {
            std::lock_guard<std::mutex> l(m);
            if (seen.level < diagnostic_msgs::DiagnosticStatus::WARN) seen = status;
          }
      });
  Latest<sensor_msgs::Image> depth_msg;  // a subscriber: the node subscribes to its inputs (lazy subscription)
  ros::Subscriber depth = nh_->subscribe(ns + "/depth/image", 1, &Latest<sensor_msgs::Image>::cb, &depth_msg);
  nodelet::Loader loader(false);
  ASSERT_TRUE(loader.load(name, "listereo/DenseDepthNodelet", remap, {}));
  const ros::WallTime started = ros::WallTime::now();  // the model is loaded; the subscription follows
  const bool reported = waitFor([&] {
    publish(good_, nextStamp(), /*skip_right_info=*/true);
    ros::WallDuration(0.1).sleep();
    std::lock_guard<std::mutex> l(m);
    return seen.level >= diagnostic_msgs::DiagnosticStatus::WARN;
  }, 5.0);
  const double after = (ros::WallTime::now() - started).toSec();
  std::printf("withheld input on /diagnostics after %.1f s\n", after);
  std::lock_guard<std::mutex> l(m);
  EXPECT_TRUE(reported) << "after " << after << " s /diagnostics still says level " << int(seen.level) << " \""
                        << seen.message << "\"";
  EXPECT_NE(seen.message.find("right camera_info (" + withheld + ") never arrived"), std::string::npos) << seen.message;
  EXPECT_EQ(seen.message.find("left image"), std::string::npos) << "only the withheld input is named: " << seen.message;
  loader.clear();
}

// #31 item 10: the latency of a set stamped at sec 4294967295 was a ros::Duration out of range, which
// threw after the outputs and lost the frame's stats. Last: the stamps of later sets would be older.
TEST_F(DenseDepthNodeTest, ASetStampedAtTheEndOfTimeKeepsItsStats) {
  const ros::Time t(4294967295u, 0);
  std::atomic<int> stats{0};
  auto sub = nh_->subscribe<FusionStats>("/listereo/stats", 10, [&](const listereo::FusionStatsConstPtr& m) {
    if (m->header.stamp == t) ++stats;
  });
  ASSERT_TRUE(inputsSubscribedWithTf());
  const ros::Time since = ros::Time::now();
  publish(good_, t);
  EXPECT_TRUE(waitFor([&] { return stats.load() == 1; })) << "no stats for the set at sec 4294967295";
  EXPECT_FALSE(reported("out of dual 32-bit range", since));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_dense_depth_node");
  return RUN_ALL_TESTS();
}
