// dynamic_reconfigure (cfg/ListereoNode.cfg) against the node's parameter schema (node_parameters.h), and
// a reconfigured pipeline::FrameProcessor: the next frame follows the new values.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/projection.h"
#include "listereo/pipeline/frame_processor.h"
#include "net/net_test_utils.h"
#include "node_parameters.h"
#include "node_schema.h"
#include "parameter_server.h"

using namespace listereo;
using namespace listereo::nodelets;

namespace {

// The checks resolve a missing ~model to the package's shipped one: this checkout's, unless one is set.
[[maybe_unused]] const int kShareDir = setenv("LISTEREO_SHARE_DIR", LISTEREO_CONFIG_DIR "/..", 0);

std::string joinedErrors(const ParameterReport& r) {
  std::string all;
  for (const auto& e : r.errors) all += e + " | ";
  return all;
}

}  // namespace

// One list of run-time keys: the cfg declares exactly the schema's, with the schema's types and defaults.
TEST(Reconfigure, TheCfgDeclaresTheSchemasRuntimeKeysWithItsDefaults) {
  const ParamValues cfg = paramValuesOf(ListereoNodeConfig::__getDefault__());
  std::set<std::string> cfg_keys, schema_keys(runtimeParameterKeys().begin(), runtimeParameterKeys().end());
  for (const auto& [name, value] : cfg) cfg_keys.insert(name);
  EXPECT_EQ(cfg_keys, schema_keys);
  // Each cfg default, given alone, is accepted (its type fits) and gives the schema's default settings.
  const NodeParameters defaults = checkNodeParameters({}, 8).values;
  for (const auto& [name, value] : cfg) {
    const ParameterReport r = checkNodeParameters({{name, value}}, 8);
    ASSERT_TRUE(r.ok()) << name << ": " << joinedErrors(r);
    NodeParameters given = r.values, start_up = defaults;  // nodeFields refers to a struct it may write
    EXPECT_EQ(util::options::writeYaml(nodeFields(given)), util::options::writeYaml(nodeFields(start_up))) << name;
  }
}

// The cfg's bounds (rqt_reconfigure's sliders) are the schema's ranges, no more: dynamic_reconfigure clamps a
// request to them before the node's checks see it, so a bound of the cfg's own would hide the node's message.
TEST(Reconfigure, TheCfgsBoundsAreTheSchemasRanges) {
  const ParamValues min = paramValuesOf(ListereoNodeConfig::__getMin__());
  const ParamValues max = paramValuesOf(ListereoNodeConfig::__getMax__());
  const auto number = [](const ParamValue& v) { return v.type == ParamValue::Type::kInt ? double(v.i) : v.d; };
  const NodeDefaults defaults;
  int bounded = 0;
  for (const auto& f : defaults.fields.all()) {
    if (!f.runtime || std::holds_alternative<bool*>(f.ref)) continue;
    bounded += bool(f.range.min) + bool(f.range.max);
    if (f.range.min) EXPECT_EQ(number(min.at(f.key)), *f.range.min) << f.key;
    else EXPECT_LT(number(min.at(f.key)), -1e9) << f.key << ": a lower bound the schema does not have";
    if (f.range.max) EXPECT_EQ(number(max.at(f.key)), *f.range.max) << f.key;
    else EXPECT_GT(number(max.at(f.key)), 1e9) << f.key << ": an upper bound the schema does not have";
  }
  EXPECT_GE(bounded, 10);
}

// The same checks as at start-up, over the running values; a start-up-only key cannot be changed.
TEST(Reconfigure, NewValuesMeetTheStartUpChecks) {
  const ParamValues running = {{"model", ParamValue::of("/m.pt")}, {"max_range", ParamValue::of(60.0)}};
  const ParameterReport ok = checkReconfiguration(running, {{"lidar_anchoring", ParamValue::of(false)},
                                                            {"points_decimation", ParamValue::of(4)}}, 8);
  ASSERT_TRUE(ok.ok()) << joinedErrors(ok);
  EXPECT_FALSE(ok.values.pipeline.anchoring.enabled);
  EXPECT_EQ(ok.values.points_decimation, 4);
  EXPECT_EQ(ok.values.pipeline.projection.max_range, 60.0) << "the running values stay";
  EXPECT_EQ(ok.values.model, "/m.pt");

  // min_range is checked against the running max_range (60 m), as PipelineOptions::problems does at start-up.
  const ParameterReport range = checkReconfiguration(running, {{"min_range", ParamValue::of(70.0)}}, 8);
  ASSERT_EQ(range.errors.size(), 1u) << joinedErrors(range);
  EXPECT_EQ(range.errors[0], "~min_range = 70 and max_range = 60 [m]: min_range must be less than max_range "
                             "(every LiDAR return would be dropped)");
  EXPECT_FALSE(checkReconfiguration(running, {{"points_decimation", ParamValue::of(0)}}, 8).ok());
  EXPECT_FALSE(checkReconfiguration(running, {{"diagnostic_warn_latency", ParamValue::of(9.0)}}, 8).ok())
      << "WARN above the running ERROR latency (5 s)";

  const ParameterReport fixed = checkReconfiguration(running, {{"queue_size", ParamValue::of(3)}}, 8);
  ASSERT_EQ(fixed.errors.size(), 1u);
  EXPECT_EQ(fixed.errors[0].rfind("~queue_size = 3: cannot change while the node runs (run-time keys: min_range, max_range, ", 0), 0u)
      << fixed.errors[0];
}

// What the node's worker does with an accepted reconfiguration: the next frame is computed with it.
TEST(Reconfigure, TheProcessorFollowsTheNewPipeline) {
  const std::string dir = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";
  const cv::Mat left = cv::imread(dir + "left.png", cv::IMREAD_COLOR), right = cv::imread(dir + "right.png", cv::IMREAD_COLOR);
  const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", left.size());
  const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
  const PointBuffer points = PointBuffer::fromFloats(scan.xyzi.data(), scan.size());
  torch::manual_seed(0);  // an untrained network: far from the returns, so anchoring moves it a lot
  pipeline::FrameOptions options;
  pipeline::FrameProcessor processor(
      std::make_unique<net::Engine>(net::LiStereoNet(net::test::shippedConfig("lite")), net::EngineOptions{"cpu", 2}),
      options);

  const pipeline::FrameResult& first = processor.process(left, right, points, rig);
  const cv::Mat returns = first.sparse > 0, anchored = first.depth.clone(), sparse = first.sparse.clone();

  options.pipeline.anchoring.enabled = false;
  options.pipeline.projection.max_range = 20.0;
  processor.setOptions(options);
  const pipeline::FrameResult& second = processor.process(left, right, points, rig);
  // At the first frame's returns that the new mask above the (shorter) scan keeps.
  const cv::Mat kept = returns & (second.depth == second.depth);
  ASSERT_GT(cv::countNonZero(kept), cv::countNonZero(returns) / 2);
  const double raw_error = cv::norm(second.depth, sparse, cv::NORM_L1, kept);
  EXPECT_GT(raw_error, 2 * cv::norm(anchored, sparse, cv::NORM_L1, kept)) << "lidar_anchoring off: the network's own depth at the returns";
  double far = 0;
  cv::minMaxLoc(second.sparse, nullptr, &far);
  EXPECT_LE(far, 20.0) << "max_range 20 m: no farther return is projected";
  EXPECT_LT(cv::countNonZero(second.sparse), cv::countNonZero(sparse));
}
