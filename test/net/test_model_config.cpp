#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "listereo/net/model_config.h"
#include "net_test_utils.h"

using namespace listereo::net;

TEST(ModelConfig, PaperFileHoldsThePapersNumbers) {
  const ModelConfig c = test::shippedConfig("paper");
  EXPECT_EQ(c.backbone, Backbone::resnet50);
  EXPECT_EQ(c.stage_blocks, (std::vector<int>{3, 4}));
  EXPECT_EQ(c.feature_stride, 8);
  EXPECT_EQ(c.max_displacement, 24);
  EXPECT_FLOAT_EQ(c.maxDisparity(), 192.f);
  EXPECT_EQ(c.disparity_bins, 193);
  EXPECT_FLOAT_EQ(c.binSpacing(), 1.f);
  EXPECT_EQ(c.output_stride, 1);
  EXPECT_EQ(c.psp_bins, (std::vector<int>{1, 2, 3, 6}));
  EXPECT_EQ(c.residual_blocks, 6);
  EXPECT_EQ(c.upsampling_blocks, 4);
  EXPECT_TRUE(c.stereo);
  EXPECT_EQ(c.lidar_conv, LidarConv::regular);
  EXPECT_FLOAT_EQ(c.d_max, 100.f);
  EXPECT_TRUE(c.differences(ModelConfig{}).empty()) << "the struct's defaults are the paper: " << c.differences(ModelConfig{});
}

TEST(ModelConfig, LiteFileKeepsEveryComponentSmaller) {
  const ModelConfig c = test::shippedConfig("lite");
  const ModelConfig paper;
  EXPECT_EQ(c.backbone, Backbone::resnet18);
  EXPECT_EQ(c.max_displacement, paper.max_displacement);
  EXPECT_EQ(c.psp_bins, paper.psp_bins);
  EXPECT_EQ(c.residual_blocks, paper.residual_blocks);
  EXPECT_EQ(c.upsampling_blocks, paper.upsampling_blocks);
  EXPECT_FLOAT_EQ(c.maxDisparity(), 192.f);
  EXPECT_LT(c.fusion_channels, paper.fusion_channels);
  EXPECT_LT(c.stage_channels[1], paper.stage_channels[1]);
}

TEST(ModelConfig, YamlRoundTripIsExact) {
  ModelConfig c = test::shippedConfig("lite");
  c.name = "variant: with colon";
  c.stereo = false;
  c.lidar_conv = LidarConv::sparse_invariant;
  c.leaky_relu_slope = 0.1f;
  c.upsampling_channels = 16;
  const ModelConfig back = ModelConfig::fromYaml(c.toYaml());
  EXPECT_TRUE(back.differences(c).empty()) << back.differences(c);
  EXPECT_EQ(back.name, c.name);

  const std::string path = testing::TempDir() + "/model_roundtrip.yaml";
  saveModelConfig(c, path);
  EXPECT_TRUE(loadModelConfig(path).differences(c).empty());
  std::remove(path.c_str());
}

TEST(ModelConfig, DifferencesNameTheFields) {
  ModelConfig a, b;
  b.disparity_bins = 97;
  b.stereo = false;
  const std::string d = a.differences(b);
  EXPECT_NE(d.find("disparity_bins=193 vs 97"), std::string::npos) << d;
  EXPECT_NE(d.find("stereo=true vs false"), std::string::npos) << d;
  EXPECT_EQ(d.find("backbone"), std::string::npos) << d;
}

// Each bad input must raise std::invalid_argument whose message contains `expected`.
void expectRejected(const std::string& yaml, const std::string& expected) {
  try {
    ModelConfig::fromYaml(yaml, "test.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

TEST(ModelConfig, BadFilesAreRejectedWithTheField) {
  expectRejected("disparity_binz: 193", "unknown key 'disparity_binz'");
  expectRejected("backbone: vgg16", "backbone");
  expectRejected("lidar_conv: dense", "lidar_conv");
  expectRejected("output_stride: 3", "output_stride");
  expectRejected("feature_stride: 16", "feature_stride");
  expectRejected("disparity_bins: many", "disparity_bins");
  expectRejected("upsampling_blocks: 2\ndecoder_channels: [8, 8]", "upsampling_blocks must be >= 3");
  expectRejected("decoder_channels: [8, 8]", "decoder_channels");
  expectRejected("stage_channels: [30, 64]", "multiples of 4");
  expectRejected("d_max: -1", "d_max");
  expectRejected("upsampling_channels: -1", "upsampling_channels");
  expectRejected("lidar_conv: sparse_invariant\nlidar_skip: true", "lidar_skip needs lidar_conv: regular");
  expectRejected("[1, 2]", "expected a map");
  expectRejected("name: [unclosed", "not valid YAML");
}

TEST(ModelConfig, MissingFileNamesThePath) {
  try {
    loadModelConfig("/nonexistent/model.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.yaml"), std::string::npos);
  }
}
