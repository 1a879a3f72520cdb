// The node's two profiles (the launch files' profile:=accurate|fast, README's node section): the accurate
// models/listereo_lite.pt and the fast models/listereo_fast.pt (config/model_fast.yaml) load through the Engine,
// as the node loads its ~model, and give depth on the real KITTI object frame. Not timed: listereo_bench's
// net_engine_{lite,fast}_kitti_object_1242x375_t2* cases are the timings.
//
// Until models/listereo_fast.pt is trained, the fast profile runs config/model_fast.yaml initialised and written
// to a temporary file (its shape and cost are the fast model's; its depth is not). Once the file is in models/,
// kRequireFastModel = true makes its absence a failure.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/kitti_object_frame.h"
#include "listereo/net/checkpoint.h"
#include "listereo/net/engine.h"
#include "listereo/net/profiler.h"
#include "net_test_utils.h"

using namespace listereo;
using namespace listereo::net;

namespace {

constexpr bool kRequireFastModel = true;  // true once models/listereo_fast.pt is in the repository

// The budget for the fast profile: ForwardProfiler's count, 2 x MACs, per 1242x375 frame.
constexpr double kFastGflopsBudget = 6.0;

const std::string kAccurateModel = std::string(LISTEREO_MODEL_DIR) + "/listereo_lite.pt";
const std::string kFastModel = std::string(LISTEREO_MODEL_DIR) + "/listereo_fast.pt";

using listereo::test::KittiFrame;
const KittiFrame& kittiFrame() { return listereo::test::kittiObjectFrame(); }

// The fast profile's model file: the trained one where it exists, else config/model_fast.yaml initialised
// (seed 0) and written as a weights-only file, once per test program.
const std::string& fastModelPath() {
  static const std::string path = [] {
    if (std::filesystem::exists(kFastModel)) return kFastModel;
    const std::string tmp =
        (std::filesystem::path(testing::TempDir()) / ("listereo_fast_init_" + std::to_string(::getpid()) + ".pt")).string();
    torch::manual_seed(0);
    LiStereoNet net(net::test::shippedConfig("fast"));
    CheckpointMetadata metadata;
    metadata.data = "untrained: config/model_fast.yaml initialised by test_net_profiles";
    saveWeights(tmp, net, metadata);
    return tmp;
  }();
  return path;
}

// What the node needs of a frame's maps: the input's size, finite, depth in (0, d_max], confidence in [0, 1].
void expectUsableMaps(const EngineOutput& out, const KittiFrame& f, double d_max, const std::string& what) {
  for (const cv::Mat* m : {&out.depth, &out.disparity, &out.confidence}) {
    EXPECT_EQ(m->size(), f.left.size()) << what;
    EXPECT_EQ(m->type(), CV_32FC1) << what;
    EXPECT_TRUE(cv::checkRange(*m)) << what;
  }
  double lo, hi;
  cv::minMaxLoc(out.depth, &lo, &hi);
  EXPECT_GT(lo, 0.0) << what;
  EXPECT_LE(hi, d_max + 1e-3) << what;
  cv::minMaxLoc(out.confidence, &lo, &hi);
  EXPECT_GE(lo, 0.0) << what;
  EXPECT_LE(hi, 1.0) << what;
}

}  // namespace

TEST(Profiles, TheFastModelIsInModelsOrNotYetRequired) {
  if (kRequireFastModel) {
    EXPECT_TRUE(std::filesystem::exists(kFastModel)) << kFastModel << " (profile:=fast) is missing";
  } else if (!std::filesystem::exists(kFastModel)) {
    std::cout << "[ note ] " << kFastModel << " not yet trained: the fast profile runs config/model_fast.yaml "
              << "initialised\n";
  }
  EXPECT_TRUE(std::filesystem::exists(kAccurateModel)) << kAccurateModel << " (profile:=accurate) is missing";
}

// A trained fast model must be config/model_fast.yaml's network (the launch files' profile promises its cost),
// and a weights-only file, as the shipped lite model is.
TEST(Profiles, TheFastModelIsModelFastYaml) {
  CheckpointInfo info;
  LiStereoNet fast = loadModel(fastModelPath(), &info);
  ModelConfig expected = net::test::shippedConfig("fast");
  expected.validity_channels = 8;  // the head scripts/train_validity_head.sh grafts onto the trained network
  EXPECT_EQ(info.config.toYaml(), expected.toYaml()) << fastModelPath() << " is not config/model_fast.yaml's network";
  EXPECT_FALSE(info.has_optimizer) << fastModelPath() << " must hold weights only";
  if (fastModelPath() == kFastModel) EXPECT_GT(info.metadata.steps, 0) << "models/listereo_fast.pt is untrained";
}

// Both profiles as the node runs them (EngineOptions' defaults on 2 threads: precision auto, NHWC, anchored), on
// the full real frame; the fast one within the 6 GFLOPs, a quarter of the accurate one's.
TEST(Profiles, BothLoadAndRunOnTheRealFrame) {
  const KittiFrame& f = kittiFrame();
  ASSERT_EQ(f.left.size(), cv::Size(1242, 375));
  double gflops[2] = {0, 0};
  int i = 0;
  for (const auto& [profile, path] : {std::pair<std::string, std::string>{"accurate", kAccurateModel},
                                      {"fast", fastModelPath()}}) {
    Engine engine(path, EngineOptions{"cpu", 2});
    EngineOutput out;
    {
      ForwardProfiler profiler;
      engine.infer(f.left, f.right, f.sparse, f.camera, out);
      gflops[i] = profiler.gflops();
    }
    expectUsableMaps(out, f, engine.config().d_max, "profile " + profile + " (" + path + ")");
    std::cout << "[ measured ] profile " << profile << ": " << gflops[i] << " GFLOPs per 1242x375 frame ("
              << engine.config().name << ", " << path << ")\n";
    ++i;
  }
  EXPECT_LE(gflops[1], kFastGflopsBudget);
  EXPECT_LE(gflops[1], gflops[0] / 3) << "the fast profile costs about what the accurate one does";
}
