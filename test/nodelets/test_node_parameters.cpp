// The node's parameter schema (src/nodelets/node_parameters.h), without ROS: each bad value of the
// fault-injection report is refused naming the parameter, its value and what is allowed.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "node_parameters.h"

using namespace listereo::nodelets;
using listereo::PipelineOptions;

namespace {

// Without ~model the checks resolve the package's shipped model: this checkout's, unless one is set.
[[maybe_unused]] const int kShareDir = setenv("LISTEREO_SHARE_DIR", LISTEREO_CONFIG_DIR "/..", 0);

// The one error (or warning) that mentions `name`, or "" when none does.
std::string about(const std::vector<std::string>& messages, const std::string& name) {
  std::string found;
  for (const auto& m : messages)
    if (m.find(name) != std::string::npos) {
      EXPECT_TRUE(found.empty()) << "two messages about " << name << ": " << found << " | " << m;
      found = m;
    }
  return found;
}

}  // namespace

TEST(NodeParameters, DefaultsAndTheShippedConfigPass) {
  const ParameterReport none = checkNodeParameters({}, 8);
  EXPECT_TRUE(none.ok());
  EXPECT_TRUE(none.warnings.empty());
  EXPECT_EQ(none.values.pipeline.sync.queue_size, 10);
  // config/listereo.yaml's values, as rosparam types them.
  const ParamValues shipped = {{"device", ParamValue::of("auto")},      {"threads", ParamValue::of(0)},
                               {"precision", ParamValue::of("auto")},
                               {"lidar_anchoring", ParamValue::of(true)}, {"approximate_sync", ParamValue::of(true)},
                               {"queue_size", ParamValue::of(10)},       {"max_interval", ParamValue::of(0.05)},
                               {"lidar_input", ParamValue::of("cloud")}, {"image_transport", ParamValue::of("raw")},
                               {"tf_timeout", ParamValue::of(0.1)},      {"static_extrinsic", ParamValue::of(true)},
                               {"min_range", ParamValue::of(2.5)},       {"max_range", ParamValue::of(120.0)},
                               {"points_decimation", ParamValue::of(2)}, {"points_max_range", ParamValue::of(80.0)},
                               {"mask_above_scan", ParamValue::of(false)}, {"mask_above_scan_margin", ParamValue::of(2)},
                               {"diagnostic_min_rate", ParamValue::of(1.0)}, {"diagnostic_max_rate", ParamValue::of(20.0)},
                               {"mask_saturated", ParamValue::of(false)}, {"diagnostic_window", ParamValue::of(10.0)},
                               {"diagnostic_warn_drop_ratio", ParamValue::of(0.2)},
                               {"diagnostic_error_drop_ratio", ParamValue::of(0.5)},
                               {"diagnostic_warn_latency", ParamValue::of(1.0)},
                               {"diagnostic_error_latency", ParamValue::of(5.0)},
                               {"model", ParamValue::of("/m.pt")},       {"diagnostic_period", ParamValue::of(1.0)},
                               {"compressed/mode", ParamValue::of("unchanged")}};
  const ParameterReport r = checkNodeParameters(shipped, 8);
  EXPECT_TRUE(r.ok()) << r.errors.front();
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(r.values.model, "/m.pt");
  // An integer where a number is expected is that number.
  EXPECT_EQ(checkNodeParameters({{"max_range", ParamValue::of(90)}}, 8).values.pipeline.projection.max_range, 90.0);
}

TEST(NodeParameters, WrongTypesAreRefusedByName) {
  const ParameterReport r = checkNodeParameters({{"threads", ParamValue::of("abc")},
                                                 {"queue_size", ParamValue::of("ten")},
                                                 {"approximate_sync", ParamValue::of("yes")},
                                                 {"points_decimation", ParamValue::of(2.5)}},
                                                8);
  ASSERT_EQ(r.errors.size(), 4u);
  EXPECT_EQ(about(r.errors, "threads"), "~threads = \"abc\" (a string): must be an integer >= 0 (0 = all cores)");
  EXPECT_EQ(about(r.errors, "queue_size"), "~queue_size = \"ten\" (a string): must be an integer");
  EXPECT_EQ(about(r.errors, "approximate_sync"), "~approximate_sync = \"yes\" (a string): must be true or false");
  EXPECT_EQ(about(r.errors, "points_decimation"), "~points_decimation = 2.5: must be an integer >= 1 (1 = every pixel)");
}

TEST(NodeParameters, UnknownEnumValuesAndBadRangesAreRefused) {
  const ParameterReport r = checkNodeParameters({{"lidar_input", ParamValue::of("velodyne")},
                                                 {"min_range", ParamValue::of(50)},
                                                 {"max_range", ParamValue::of(10)},
                                                 {"points_decimation", ParamValue::of(0)},
                                                 {"queue_size", ParamValue::of(-5)},
                                                 {"max_interval", ParamValue::of(-0.1)},
                                                 {"mask_above_scan_margin", ParamValue::of(-1)}},
                                                8);
  EXPECT_EQ(about(r.errors, "lidar_input"), "~lidar_input = \"velodyne\" (a string): must be one of cloud, sparse_depth");
  EXPECT_EQ(about(r.errors, "max_range"), "~min_range = 50 and max_range = 10 [m]: min_range must be less than "
                                          "max_range (every LiDAR return would be dropped)");
  EXPECT_EQ(about(r.errors, "points_decimation"), "~points_decimation = 0: must be an integer >= 1 (1 = every pixel)");
  EXPECT_EQ(about(r.errors, "queue_size").rfind("~queue_size = -5: must be 1 to 100", 0), 0u);
  EXPECT_EQ(about(r.errors, "max_interval"), "~max_interval = -0.1 [s]: must be >= 0 (0 = unbounded)");
  EXPECT_EQ(about(r.errors, "mask_above_scan_margin"), "~mask_above_scan_margin = -1 [px]: must be >= 0");
  EXPECT_EQ(r.errors.size(), 6u);
  EXPECT_FALSE(checkNodeParameters({{"tf_timeout", ParamValue::of(-1.0)}}, 8).ok());
  EXPECT_FALSE(checkNodeParameters({{"queue_size", ParamValue::of(2000000000)}}, 8).ok());
  // Durations beyond what ros::Duration holds threw from its constructor, after every check had passed.
  const ParameterReport huge = checkNodeParameters({{"tf_timeout", ParamValue::of(1e10)},
                                                    {"diagnostic_window", ParamValue::of(1e10)},
                                                    {"adaptation_save_period", ParamValue::of(1e300)}},
                                                   8);
  EXPECT_EQ(about(huge.errors, "tf_timeout"), "~tf_timeout = 1e+10: must be a number from 0 to 60 [s]");
  EXPECT_EQ(about(huge.errors, "diagnostic_window"), "~diagnostic_window = 1e+10: must be a number > 0 and <= 86400 [s]");
  EXPECT_EQ(huge.errors.size(), 3u);
  EXPECT_TRUE(checkNodeParameters({{"tf_timeout", ParamValue::of(60.0)}}, 8).ok());
  EXPECT_FALSE(checkNodeParameters({{"diagnostic_min_rate", ParamValue::of(30.0)}}, 8).ok());
}

TEST(NodeParameters, PipelineRangesInOnePlace) {
  // The node's cross-field checks are the pipeline's own (core/pipeline_options.h), which listereo_eval
  // and listereo_train apply to config/pipeline.yaml.
  const auto with = [](auto change) {
    PipelineOptions o;
    change(o);
    return o.problems().size();
  };
  EXPECT_TRUE(PipelineOptions{}.problems().empty());
  EXPECT_EQ(with([](PipelineOptions& o) { o.projection.min_range = 0, o.projection.max_range = 1, o.sync.max_interval = 0; }),
            0u);  // max_interval 0 = unbounded
  EXPECT_EQ(with([](PipelineOptions& o) { o.projection.min_range = -1; }), 1u);
  EXPECT_EQ(with([](PipelineOptions& o) { o.projection.min_range = 5, o.projection.max_range = 5; }), 1u);  // empty range
  EXPECT_EQ(with([](PipelineOptions& o) { o.sync.queue_size = 0; }), 1u);
  EXPECT_EQ(with([](PipelineOptions& o) { o.sync.max_interval = std::nan(""); }), 1u);
  // A value given to the node lands in the same struct.
  const ParameterReport r = checkNodeParameters({{"max_range", ParamValue::of(90)}, {"min_depth", ParamValue::of(0.5)}}, 8);
  EXPECT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.values.pipeline.projection.max_range, 90.0);
  EXPECT_DOUBLE_EQ(r.values.pipeline.projection.min_depth, 0.5);
}

TEST(NodeParameters, ThreadsAreBoundedByTheCores) {
  const ParameterReport r = checkNodeParameters({{"threads", ParamValue::of(100000)}}, 16);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.values.threads, 16);
  EXPECT_EQ(about(r.warnings, "threads"), "~threads = 100000 is more than the 16 cores present: using 16");
  EXPECT_EQ(checkNodeParameters({{"threads", ParamValue::of(4)}}, 16).values.threads, 4);
  EXPECT_EQ(checkNodeParameters({{"threads", ParamValue::of(4)}}, 0).values.threads, 1);  // cores unknown: 1
  EXPECT_FALSE(checkNodeParameters({{"threads", ParamValue::of(-2)}}, 16).ok());
}

TEST(NodeParameters, UnknownKeysAreWarnedAbout) {
  const ParameterReport r = checkNodeParameters({{"queue_sise", ParamValue::of(5)}, {"queue_size", ParamValue::of(5)}}, 8);
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind("unknown parameter ~queue_sise = 5 is ignored (a typo? known: ", 0), 0u) << r.warnings[0];
}

// Online adaptation: off by default; its period, threads and save period are checked, its threads bounded
// by the cores, its output may not be the model file, and no output is a warning (nothing is saved).
TEST(NodeParameters, OnlineAdaptationParameters) {
  const ParameterReport none = checkNodeParameters({}, 8);
  EXPECT_FALSE(none.values.online_adaptation);
  EXPECT_EQ(none.values.adaptation_period, 10);
  EXPECT_EQ(none.values.adaptation_threads, 1);
  const ParameterReport bad = checkNodeParameters({{"adaptation_period", ParamValue::of(0)},
                                                   {"adaptation_threads", ParamValue::of("two")},
                                                   {"adaptation_save_period", ParamValue::of(0.0)},
                                                   {"online_adaptation", ParamValue::of(1)}},
                                                  8);
  EXPECT_EQ(about(bad.errors, "adaptation_period"),
            "~adaptation_period = 0: must be an integer >= 1 (1 = every synced frame)");
  EXPECT_EQ(about(bad.errors, "adaptation_threads"), "~adaptation_threads = \"two\" (a string): must be an integer >= 1");
  EXPECT_EQ(about(bad.errors, "adaptation_save_period"), "~adaptation_save_period = 0: must be a number > 0 and <= 86400 [s]");
  EXPECT_EQ(about(bad.errors, "online_adaptation"), "~online_adaptation = 1: must be true or false");
  const ParameterReport same = checkNodeParameters(
      {{"model", ParamValue::of("/m.pt")}, {"adaptation_output", ParamValue::of("/m.pt")}}, 8);
  EXPECT_NE(about(same.errors, "adaptation_output").find("is the model file"), std::string::npos);
  const ParameterReport on = checkNodeParameters(
      {{"online_adaptation", ParamValue::of(true)}, {"adaptation_threads", ParamValue::of(64)}}, 4);
  EXPECT_TRUE(on.ok());
  EXPECT_EQ(on.values.adaptation_threads, 4);
  EXPECT_NE(about(on.warnings, "adaptation_threads").find("more than the 4 cores"), std::string::npos);
  EXPECT_NE(about(on.warnings, "online_adaptation").find("not saved"), std::string::npos);
}

// Without ~model the node runs the shipped model of the package found at run time (package_paths.h), so
// `rosrun listereo listereo_node` works from any folder; without one found it is refused, naming ~model.
TEST(NodeParameters, NoModelIsTheShippedOne) {
  const ParameterReport r = checkNodeParameters({}, 8);
  ASSERT_TRUE(r.ok()) << r.errors.front();
  EXPECT_TRUE(std::filesystem::equivalent(r.values.model, LISTEREO_CONFIG_DIR "/../models/listereo_lite.pt"))
      << r.values.model;
  EXPECT_EQ(checkNodeParameters({{"model", ParamValue::of("/m.pt")}}, 8).values.model, "/m.pt");

  const std::string saved = std::getenv("LISTEREO_SHARE_DIR");
  setenv("LISTEREO_SHARE_DIR", "/nonexistent", 1);
  const ParameterReport missing = checkNodeParameters({}, 8);
  setenv("LISTEREO_SHARE_DIR", saved.c_str(), 1);
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(about(missing.errors, "model").find("~model is not set and the shipped model was not found: "
                                                "LISTEREO_SHARE_DIR=/nonexistent"), std::string::npos)
      << about(missing.errors, "model");
}

TEST(NodeParameters, MinConfidenceIsOffByDefaultAtMostOneAndReconfigurable) {
  EXPECT_EQ(checkNodeParameters({}, 8).values.min_confidence, listereo::kDefaultMinConfidence);
  EXPECT_EQ(checkNodeParameters({{"min_confidence", ParamValue::of(0.6)}}, 8).values.min_confidence, 0.6);
  const ParameterReport r = checkNodeParameters({{"min_confidence", ParamValue::of(1.5)}}, 8);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors.front().find("min_confidence"), std::string::npos) << r.errors.front();
  const auto& keys = runtimeParameterKeys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "min_confidence"), keys.end());
}
