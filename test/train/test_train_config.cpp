#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "listereo/train/train_config.h"

using namespace listereo;
using namespace listereo::train;
namespace fs = std::filesystem;

TEST(TrainConfig, ShippedFileHoldsThePapersSettings) {
  const TrainConfig c = loadTrainConfig(std::string(LISTEREO_CONFIG_DIR) + "/train.yaml");
  EXPECT_DOUBLE_EQ(c.adam_beta1, 0.9);
  EXPECT_DOUBLE_EQ(c.adam_beta2, 0.999);
  EXPECT_DOUBLE_EQ(c.adam_eps, 1e-8);
  EXPECT_EQ(c.epochs, 12);
  EXPECT_EQ(c.batch_size, 10);
  EXPECT_EQ(c.crop_width, 1024);
  EXPECT_EQ(c.crop_height, 256);
  EXPECT_DOUBLE_EQ(c.alpha, 1.0);
  EXPECT_DOUBLE_EQ(c.beta, 0.5);
  EXPECT_DOUBLE_EQ(c.smoothnessWeight(), 0.01);
  EXPECT_FALSE(c.supervised());
  // 1e-4 for epochs 1..6, 5e-5 for 7..12 (epochs are 0-based here).
  EXPECT_DOUBLE_EQ(c.learningRateAt(0), 1e-4);
  EXPECT_DOUBLE_EQ(c.learningRateAt(5), 1e-4);
  EXPECT_DOUBLE_EQ(c.learningRateAt(6), 5e-5);
  EXPECT_DOUBLE_EQ(c.learningRateAt(11), 5e-5);
  EXPECT_TRUE(fs::exists(c.model_config)) << "resolved against the YAML's folder: " << c.model_config;
  // The file sets every key, and to the struct's defaults: one source of truth for both. The pipeline's
  // keys come from config/pipeline.yaml (test_core_pipeline_options: also the struct's defaults).
  EXPECT_EQ(c.differences(TrainConfig{}), "pipeline: \"\" -> \"" + c.pipeline + "\", model_config: \"model_paper.yaml\" -> \"" +
                                              c.model_config + "\"");
  std::ifstream in(std::string(LISTEREO_CONFIG_DIR) + "/train.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  PipelineOptions p;
  const std::vector<std::string> keys = pipelineFields(p).keys();
  const std::set<std::string> pipeline_keys(keys.begin(), keys.end());
  for (const auto& key : TrainConfig::keys())
    EXPECT_EQ(text.find("\n" + key + ":") != std::string::npos, pipeline_keys.count(key) == 0) << key;
  c.validate();
}

TEST(TrainConfig, SupervisedModeUsesItsOwnSmoothnessWeight) {
  TrainConfig c;
  c.set("gt_topic", "/kitti/camera_color_left/depth_gt");
  EXPECT_TRUE(c.supervised());
  EXPECT_DOUBLE_EQ(c.smoothnessWeight(), 0.001);
}

TEST(TrainConfig, MixedSupervisionNeedsAGroundTruthTopicAndUsesTheSelfSupervisedGamma) {
  TrainConfig c;
  c.set("self_supervised_bags", "real.bag");
  EXPECT_THROW(c.validate(), std::invalid_argument) << "a mix without gt_topic";
  c.set("gt_topic", "/kitti/camera_color_left/depth_gt");
  c.validate();
  EXPECT_TRUE(c.mixedSupervision());
  EXPECT_DOUBLE_EQ(c.smoothnessWeight(), 0.01);
  c.self_supervised_bags.clear();
  EXPECT_FALSE(c.mixedSupervision());
  EXPECT_DOUBLE_EQ(c.smoothnessWeight(), 0.001);
}

TEST(TrainConfig, AugmentationKeysAreOffByDefaultAndChecked) {
  TrainConfig c;
  EXPECT_FALSE(c.augmentation.enabled());
  c.set("aug_ring_keep", "1,2,4");
  c.set("aug_flip", "0.5");
  c.set("aug_stereo_difference", "0.1");
  const listereo::data::Augmentation& a = c.augmentation;
  EXPECT_EQ(a.lidar.ring_keep_every, (std::vector<int>{1, 2, 4}));
  EXPECT_DOUBLE_EQ(a.flip, 0.5);
  EXPECT_DOUBLE_EQ(a.image.stereo_difference, 0.1);
  EXPECT_TRUE(a.enabled());
  c.validate();  // bad values: ValidationNamesTheKey
}

TEST(TrainConfig, EveryKeyCanBeSetFromText) {
  TrainConfig c;
  c.set("epochs", "3");
  c.set("learning_rate", "2e-4");
  c.set("approximate_sync", "false");
  c.set("train_bags", "[a.bag, b.bag]");
  c.set("val_bags", "c.bag,d.bag");
  c.set("lr_milestones", "2,4");
  c.set("seed", "18446744073709551615");
  c.set("left_image_topic", "/cam: left");  // strings are taken verbatim, not parsed as YAML
  EXPECT_EQ(c.epochs, 3);
  EXPECT_DOUBLE_EQ(c.learning_rate, 2e-4);
  EXPECT_FALSE(c.pipeline_options.sync.approximate);  // a pipeline key is a train key too
  EXPECT_EQ(c.train_bags, (std::vector<std::string>{"a.bag", "b.bag"}));
  EXPECT_EQ(c.val_bags, (std::vector<std::string>{"c.bag", "d.bag"}));
  EXPECT_EQ(c.lr_milestones, (std::vector<int>{2, 4}));
  EXPECT_EQ(c.seed, 18446744073709551615ULL);
  EXPECT_EQ(c.left_image_topic, "/cam: left");
  EXPECT_DOUBLE_EQ(c.learningRateAt(3), 2e-4 * 0.5);
  EXPECT_DOUBLE_EQ(c.learningRateAt(4), 2e-4 * 0.25);
  try {
    c.set("epoch", "3");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'epoch'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("epochs"), std::string::npos) << "lists the known keys: " << e.what();
  }
  EXPECT_THROW(c.set("epochs", "three"), std::invalid_argument);
  EXPECT_THROW(c.set("approximate_sync", "maybe"), std::invalid_argument);
}

TEST(TrainConfig, ThePipelineFileGivesTheNodesProjectionAndTheTrainYamlOverridesIt) {
  // config/train.yaml names config/pipeline.yaml: training projects scans as the node does.
  const TrainConfig shipped = loadTrainConfig(std::string(LISTEREO_CONFIG_DIR) + "/train.yaml");
  const PipelineOptions node = loadPipelineOptions(std::string(LISTEREO_CONFIG_DIR) + "/pipeline.yaml");
  EXPECT_EQ(describe(shipped.pipeline_options), describe(node));
  EXPECT_EQ(shipped.pipeline, std::string(LISTEREO_CONFIG_DIR) + "/pipeline.yaml");

  const std::string dir = ::testing::TempDir() + "/train_pipeline";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/pipe.yaml") << "min_range: 4.0\nmax_range: 60\nqueue_size: 7\n";
  std::ofstream(dir + "/train.yaml") << "pipeline: pipe.yaml\nmax_range: 50\n";
  const TrainConfig c = loadTrainConfig(dir + "/train.yaml");
  EXPECT_DOUBLE_EQ(c.pipeline_options.projection.min_range, 4.0);   // from the pipeline file
  EXPECT_DOUBLE_EQ(c.pipeline_options.projection.max_range, 50.0);  // the train YAML's own key wins
  EXPECT_EQ(c.pipeline_options.sync.queue_size, 7);
  std::ofstream(dir + "/bad.yaml") << "pipeline: pipe.yaml\nmin_range: 70\n";  // 70 > the file's max_range 60
  EXPECT_THROW(loadTrainConfig(dir + "/bad.yaml").validate(), std::invalid_argument);
  std::ofstream(dir + "/missing.yaml") << "pipeline: nowhere.yaml\n";
  EXPECT_THROW(loadTrainConfig(dir + "/missing.yaml"), std::invalid_argument);
}

TEST(TrainConfig, YamlRoundTripIsExact) {
  TrainConfig c;
  c.set("learning_rate", "0.000123456789012345");
  c.set("train_bags", "[\"with space.bag\", b.bag]");
  c.set("gt_topic", "/gt");
  c.set("seed", "12345678901234567");
  const TrainConfig back = TrainConfig::fromYaml(c.toYaml());
  EXPECT_EQ(back.differences(c), "");
  EXPECT_EQ(back.learning_rate, c.learning_rate);
  EXPECT_EQ(back.train_bags, c.train_bags);
  EXPECT_THROW(TrainConfig::fromYaml("epochs: 2\nbogus: 1\n"), std::invalid_argument);
  EXPECT_THROW(TrainConfig::fromYaml("epochs: [1, 2]\n"), std::invalid_argument);
  EXPECT_THROW(TrainConfig::fromYaml("- a\n- b\n"), std::invalid_argument);
  EXPECT_THROW(loadTrainConfig("/nonexistent/train.yaml"), std::invalid_argument);
}

TEST(TrainConfig, ValidationNamesTheKey) {
  const auto expectBad = [](const std::string& key, const std::string& value) {
    TrainConfig c;
    c.set(key, value);
    try {
      c.validate();
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expectBad("batch_size", "0");
  expectBad("los", "0");
  expectBad("los", "1.5");
  expectBad("lidar_input", "radar");
  expectBad("crop_width", "0");
  expectBad("rank", "1");
  expectBad("backend", "mpi");
  expectBad("device", "tpu");
  expectBad("aug_flip", "1.5");
  expectBad("aug_ring_keep", "0");
  expectBad("aug_los_min", "0");
  expectBad("aug_gamma", "-0.1");
  expectBad("aug_blur", "20");
  expectBad("aug_stereo_difference", "2");
  TrainConfig ok;
  ok.validate();
}

TEST(TrainConfig, ResumeMayChangeOnlyRunKeys) {
  TrainConfig a, b;
  b.set("epochs", "20");
  b.set("threads", "1");
  b.set("log_every", "1");
  EXPECT_EQ(b.differences(a, true), "");
  EXPECT_NE(b.differences(a, false).find("epochs: 12 -> 20"), std::string::npos) << b.differences(a, false);
  b.set("batch_size", "4");
  b.set("seed", "9");
  const std::string d = b.differences(a, true);
  EXPECT_NE(d.find("batch_size: 10 -> 4"), std::string::npos) << d;
  EXPECT_NE(d.find("seed"), std::string::npos) << d;
  EXPECT_EQ(d.find("epochs"), std::string::npos) << d;
  for (const char* fixed : {"crop_width", "los", "beta", "learning_rate", "world_size", "gt_topic", "model_config"})
    EXPECT_FALSE(TrainConfig::changeableOnResume(fixed)) << fixed;
}
