// listereo_eval's `listereo` method is what the node publishes, bit for bit: depth, disparity and confidence of the
// evaluator's method (eval/listereo_method.h, built as listereo_eval builds it) against the nodelet's path (its
// pipeline::FrameProcessor made from the node's parameters, frame_settings.h, given the scan's points as the nodelet
// gives a cloud's), with the shipped model, on the real KITTI object frame and a synthetic street's frame. No ROS
// node: the nodelet's ROS side only converts messages (rosio, tested there) and publishes these Mats.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "common/synthetic_street.h"
#include "frame_settings.h"
#include "listereo/core/kitti/object.h"
#include "listereo/eval/evaluator.h"
#include "listereo/eval/listereo_method.h"

using namespace listereo;

namespace {

// The node resolves a missing ~model to the package's shipped one: this checkout's, unless one is set.
[[maybe_unused]] const int kShareDir = setenv("LISTEREO_SHARE_DIR", LISTEREO_CONFIG_DIR "/..", 0);

struct Frame {
  std::string name;
  StereoLidarFrame frame;
  StereoLidarRig rig;
};

const std::vector<Frame>& frames() {
  static const std::vector<Frame> f = [] {
    const KittiObjectFrame object =
        loadKittiObjectFrame(listKittiObjectFrames(std::string(LISTEREO_TEST_DATA) + "/kitti_object").at(0), 0);
    const test::SyntheticStreet& street = test::syntheticStreet(11, 1);
    return std::vector<Frame>{{"KITTI object frame", object.frame, object.rig},
                              {"synthetic frame", street.frames.at(0).frame, street.generator.rig()}};
  }();
  return f;
}

// Equal bytes (NaN payloads included), or how many pixels differ.
testing::AssertionResult sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size())
    return testing::AssertionFailure() << "type/size " << a.type() << " " << a.size() << " vs " << b.type() << " "
                                       << b.size();
  int differ = 0;
  for (int r = 0; r < a.rows; ++r)
    for (int c = 0; c < a.cols; ++c) differ += std::memcmp(a.ptr(r, c), b.ptr(r, c), a.elemSize()) != 0;
  if (differ == 0) return testing::AssertionSuccess();
  return testing::AssertionFailure() << differ << " of " << a.total() << " pixels differ";
}

struct Sides {
  std::unique_ptr<pipeline::FrameProcessor> node;
  std::unique_ptr<eval::DepthMethod> evaluator;
  eval::EvalOptions eval_options;
};

// Both sides from the node's parameters `given` (over its defaults); the evaluator's method as listereo_eval's
// makeMethods builds listereo:CKPT from the same pipeline keys and node settings.
Sides sides(const nodelets::ParamValues& given) {
  const nodelets::ParameterReport checked = nodelets::checkNodeParameters(given, std::thread::hardware_concurrency());
  EXPECT_TRUE(checked.ok());
  const nodelets::NodeParameters& p = checked.values;
  Sides s;
  s.node = nodelets::makeFrameProcessor(p);
  eval::LiStereoMethodOptions o;
  o.device = p.device;
  o.precision = p.precision;
  o.threads = p.threads;
  o.frame.pipeline = p.pipeline;
  o.frame.mask_saturated = p.mask_saturated;
  o.frame.min_confidence = p.min_confidence;
  s.evaluator = eval::makeLiStereoMethod(p.model, o);
  s.eval_options.pipeline = p.pipeline;
  s.eval_options.holdout = eval::HoldoutSpec::parse("none");  // every return, as the node gets them
  return s;
}

// One frame through both; `without_returns`: its LiDAR gave nothing (the sky fallback's case).
void expectSameOutputs(Sides& s, const Frame& f, bool without_returns = false) {
  SCOPED_TRACE(f.name + (without_returns ? " without returns" : ""));
  const PointBuffer points = without_returns ? PointBuffer{} : PointBuffer::fromFloats(f.frame.scan.xyzi.data(), f.frame.scan.size());
  const pipeline::FrameResult& node = s.node->process(f.frame.left, f.frame.right, points, f.rig);
  const cv::Mat input = without_returns ? cv::Mat::zeros(f.rig.camera.size, CV_32FC1)
                                        : eval::methodInput(f.frame, f.rig, s.eval_options);
  ASSERT_TRUE(sameBits(input, node.sparse)) << "the evaluator's input is the node's projection";
  const cv::Mat depth = s.evaluator->complete({f.frame.left, f.frame.right, input, f.rig.camera, &f.rig.T_cam_lidar});
  EXPECT_TRUE(sameBits(depth, node.depth)) << "depth";
  EXPECT_TRUE(sameBits(s.evaluator->disparity(), node.disparity)) << "disparity";
  EXPECT_TRUE(sameBits(s.evaluator->confidence(), node.confidence)) << "confidence";
  if (!without_returns) EXPECT_GT(cv::countNonZero(depth == depth), 0) << "some depth";
  std::printf("%s%s: %d of %zu pixels with depth\n", f.name.c_str(), without_returns ? " without returns" : "",
              cv::countNonZero(depth == depth), depth.total());
}

}  // namespace

// The node's default parameters (config/listereo.yaml's values): anchored, nothing masked.
TEST(EvaluatorEqualsNode, WithTheNodesDefaults) {
  Sides s = sides({});
  for (const Frame& f : frames()) expectSameOutputs(s, f);
}

// Every mask on: above the scan, at d_max, below a confidence; a frame without returns before any with them takes
// the sky fallback's horizon, one after them the last scan's top, on both sides.
TEST(EvaluatorEqualsNode, WithEveryMaskAndTheSkyFallback) {
  Sides s = sides({{"mask_above_scan", nodelets::ParamValue::of(true)},
                   {"mask_saturated", nodelets::ParamValue::of(true)},
                   {"min_confidence", nodelets::ParamValue::of(0.05)}});
  const Frame& object = frames().at(0);
  expectSameOutputs(s, object, true);
  EXPECT_EQ(s.node->process(object.frame.left, object.frame.right, PointBuffer{}, object.rig).sky_fallback.rfind("the horizon", 0), 0u);
  for (const Frame& f : frames()) expectSameOutputs(s, f);
  expectSameOutputs(s, object);  // the last frame with returns (the remembered mask is of its size)
  expectSameOutputs(s, object, true);
  EXPECT_EQ(s.node->process(object.frame.left, object.frame.right, PointBuffer{}, object.rig).sky_fallback,
            "the last scan's top");
}
