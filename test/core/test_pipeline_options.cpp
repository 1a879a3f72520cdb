#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "listereo/core/pipeline_options.h"

using namespace listereo;

namespace {

std::string writeYaml(const std::string& text) {
  const std::string path = testing::TempDir() + "/pipeline_" + std::to_string(std::hash<std::string>{}(text)) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& text) {
  try {
    loadPipelineOptions(writeYaml(text));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PipelineOptions, ThePackagesFileGivesTheNodesDefaults) {
  // config/pipeline.yaml states the defaults of the struct: a reader that finds no file key gets the same.
  const PipelineOptions file = loadPipelineOptions(std::string(LISTEREO_CONFIG_DIR) + "/pipeline.yaml");
  const PipelineOptions defaults;
  EXPECT_EQ(describe(file), describe(defaults));
  EXPECT_DOUBLE_EQ(file.projection.min_range, 2.5);
  EXPECT_DOUBLE_EQ(file.projection.max_range, 120.0);
  EXPECT_TRUE(file.anchoring.enabled);
  EXPECT_FALSE(file.mask_above_scan.enabled);
}

TEST(PipelineOptions, ReadsEveryKeyAndNamesWhatIsWrong) {
  const PipelineOptions o = loadPipelineOptions(writeYaml(
      "min_range: 1.0\nmax_range: 80\nmin_depth: 0.2\napproximate_sync: false\nqueue_size: 3\nmax_interval: 0\n"
      "lidar_anchoring: false\nmask_above_scan: false\nmask_above_scan_margin: 5\n"));
  EXPECT_DOUBLE_EQ(o.projection.min_range, 1.0);
  EXPECT_DOUBLE_EQ(o.projection.max_range, 80.0);
  EXPECT_DOUBLE_EQ(o.projection.min_depth, 0.2);
  EXPECT_FALSE(o.sync.approximate);
  EXPECT_EQ(o.sync.queue_size, 3);
  EXPECT_DOUBLE_EQ(o.sync.max_interval, 0.0);
  EXPECT_FALSE(o.anchoring.enabled);
  EXPECT_FALSE(o.mask_above_scan.enabled);
  EXPECT_EQ(o.mask_above_scan.margin, 5);

  EXPECT_NE(errorOf("min_range: 50\nmax_range: 10\n").find("min_range = 50 and max_range = 10 [m]: min_range must be less"),
            std::string::npos);
  EXPECT_NE(errorOf("queue_size: -5\n").find("queue_size = -5: must be 1 to 100"), std::string::npos);
  // Bounded: a huge queue grew the node's memory by gigabytes while one input was missing.
  EXPECT_NE(errorOf("queue_size: 2000000000\n").find("queue_size = 2000000000: must be 1 to 100"), std::string::npos);
  EXPECT_EQ(errorOf("queue_size: 100\n"), "");
  EXPECT_NE(errorOf("queue_size: ten\n").find("key 'queue_size': cannot read 'ten' (not an integer)"), std::string::npos);
  EXPECT_NE(errorOf("approximate_sync: maybe\n").find("key 'approximate_sync': cannot read 'maybe' (not true or false)"),
            std::string::npos);
  EXPECT_NE(errorOf("min_rnage: 2\n").find("unknown key 'min_rnage'"), std::string::npos);
  EXPECT_NE(errorOf("mask_above_scan_margin: -1\n").find("mask_above_scan_margin = -1"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]\n").find("expected a map"), std::string::npos);
  EXPECT_EQ(errorOf(""), "");  // an empty file is the defaults
  // Every problem at once, not only the first.
  PipelineOptions bad;
  bad.projection.min_range = -1;
  bad.sync.queue_size = 0;
  bad.sync.max_interval = std::nan("");
  EXPECT_EQ(bad.problems().size(), 3u);
  EXPECT_TRUE(PipelineOptions{}.problems().empty());
  EXPECT_THROW(loadPipelineOptions("/nonexistent/pipeline.yaml"), std::runtime_error);
}
