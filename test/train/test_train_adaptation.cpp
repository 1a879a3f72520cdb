// The adapter (train/adaptation.h) on tiny synthetic planes: it learns, its guard reverts a forced
// divergence, listereo_eval's adaptation sees nothing of a frame's held-out returns or ground truth,
// and its file is never the starting one.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "listereo/eval/evaluator.h"
#include "listereo/net/checkpoint.h"
#include "listereo/train/adaptation.h"
#include "listereo/train/batch.h"
#include "listereo/train/data_parallel.h"
#include "listereo/train/training_step.h"
#include "train_test_util.h"
#include "weights_test_util.h"

using namespace listereo;
using namespace listereo::train;
using listereo::test::readAll;
using listereo::test::sameWeights;
using listereo::test::weightsOf;

namespace {

net::LiStereoNet tinyNet() {
  torch::manual_seed(3);
  return net::LiStereoNet(test::tinyModel());
}

std::vector<data::TrainingSample> planes(int n) {
  std::vector<data::TrainingSample> s;
  for (int i = 0; i < n; ++i) s.push_back(test::planeSample(i, 8.0 + (i * 5) % 13, false));
  return s;
}

AdaptationOptions quick(std::int64_t steps, double lr) {
  AdaptationOptions o;
  o.steps = steps;
  o.check_every = 2;
  o.train.learning_rate = lr;
  o.train.threads = 1;  // one thread: the same sums in the same order on every run
  o.train.precision = "float32";
  return o;
}

}  // namespace

// Self-supervised steps lower the L1 on the frames' own returns; the clamped crop and batch are reported.
TEST(Adaptation, LowersTheErrorOnTheFramesOwnLidar) {
  std::ostringstream log;
  Adapter adapter(tinyNet(), AdaptationData::inMemory(planes(3), "planes"), quick(16, 1e-3), log);
  EXPECT_EQ(adapter.options().train.crop_width, 288);  // the paper's 1024x256 clamped to the 288x72 images
  EXPECT_EQ(adapter.options().train.crop_height, 72);
  const AdaptationOutcome o = adapter.run();
  EXPECT_EQ(o.steps, 16);
  EXPECT_FALSE(o.reverted) << log.str();
  EXPECT_LT(o.final_l1_m, 0.9 * o.start_l1_m) << log.str();
  EXPECT_GT(o.secondsPerStep(), 0);
  EXPECT_NE(log.str().find("s/step"), std::string::npos) << log.str();
}

// A learning rate of 1e3 blows the weights up: the guard notices on the frames' own LiDAR returns
// (anchoring off), puts the starting weights back bit for bit, stops and says why.
// The guard's verdict, shared by listereo_adapt and the online adapter: above the ratio or not finite is a
// divergence (with the step and both errors in the message); at the ratio, or against an unknown start, it is not.
TEST(Adaptation, DivergenceIsAboveTheRatioOrNotFinite) {
  EXPECT_FALSE(divergence(3, 1.5, 1.0, 1.5));
  EXPECT_FALSE(divergence(3, 0.2, std::nan(""), 1.5));
  const auto why = divergence(7, 1.6, 1.0, 1.5);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "diverged at step 7: L1 on the frames' own LiDAR returns 1.6 m > 1.5 x the starting weights' 1 m");
  EXPECT_TRUE(divergence(7, std::numeric_limits<double>::infinity(), 1.0, 1.5));
  EXPECT_TRUE(divergence(7, std::nan(""), 1.0, 1.5));
}

TEST(Adaptation, ForcedDivergenceIsRevertedToTheStartingWeights) {
  net::LiStereoNet model = tinyNet();
  const std::vector<torch::Tensor> start = weightsOf(model);
  std::ostringstream log;
  AdaptationOptions options = quick(20, 1e3);
  options.check_every = 1;
  Adapter adapter(model, AdaptationData::inMemory(planes(2), "planes"), options, log);
  const AdaptationOutcome o = adapter.run();
  EXPECT_TRUE(o.reverted) << log.str();
  EXPECT_EQ(o.steps, 1) << "it should stop at the first check";
  EXPECT_EQ(o.kept_step, 0);
  EXPECT_NE(o.reason.find("diverged at step 1: L1 on the frames' own LiDAR returns"), std::string::npos) << o.reason;
  EXPECT_NE(log.str().find("reverted to the weights of step 0"), std::string::npos) << log.str();
  EXPECT_TRUE(sameWeights(weightsOf(adapter.model()), start));
  EXPECT_DOUBLE_EQ(o.final_l1_m, o.start_l1_m);
  EXPECT_DOUBLE_EQ(adapter.probeError(), o.start_l1_m);
}

// freeze_fill_fusion keeps a fill fusion's weights as loaded while the network below it learns; a key the user
// sets (AdaptationOptions::overrides) wins over the scheme a fill-fusion model adapts with.
TEST(Adaptation, AFrozenFillFusionKeepsItsWeightsWhileTheNetworkLearns) {
  net::ModelConfig config = test::tinyModel();
  config.fill_fusion_channels = 4;
  config.validate();
  const auto stageOf = [](net::LiStereoNet& m) {
    std::vector<torch::Tensor> w;
    for (const auto& p : m->fill_fusion->parameters()) w.push_back(p.detach().clone());
    return w;
  };
  for (const bool freeze : {true, false}) {
    torch::manual_seed(3);
    net::LiStereoNet model(config);
    const std::vector<torch::Tensor> start = weightsOf(model), stage = stageOf(model);
    AdaptationOptions options = quick(4, 1e-3);
    options.overrides = {{"freeze_fill_fusion", freeze ? "true" : "false"}};
    std::ostringstream log;
    Adapter adapter(model, AdaptationData::inMemory(planes(3), "planes"), options, log);
    const AdaptationOutcome o = adapter.run();
    ASSERT_FALSE(o.reverted) << log.str();
    EXPECT_FALSE(sameWeights(weightsOf(adapter.model()), start)) << "the network did not learn";
    EXPECT_EQ(sameWeights(stageOf(adapter.model()), stage), freeze) << "freeze_fill_fusion " << freeze;
  }
}

// Weights that are no longer finite give a NaN loss and no gradient, not a crash (LibTorch's grid_sample
// backward segfaults on NaN coordinates): the trainer and the adapter then stop on the loss.
TEST(Adaptation, AStepOnDivergedWeightsReportsANanLoss) {
  net::LiStereoNet model = tinyNet();
  {
    torch::NoGradGuard no_grad;
    for (auto& p : model->parameters()) p.fill_(std::numeric_limits<float>::quiet_NaN());
  }
  model->train();
  DataParallel local(DataParallelOptions{});
  TrainingStep step(model, adaptationConfig(), local);
  const StepLosses losses = step.computeGradients(makeBatch(planes(1), 80.f, Supervision::kSelf));
  EXPECT_TRUE(std::isnan(losses.total));
  for (const auto& p : model->parameters()) EXPECT_FALSE(p.grad().defined() && p.grad().ne(0).any().item<bool>());
}

// listereo_eval --adapt builds its samples from the methods' input alone. Frame B is frame A with
// sentinels in every held-out return and a sentinel ground truth: the inputs, hence the adapted weights,
// are bit-identical. Handing the adapter B's whole scan instead changes the weights, so the check can fail.
TEST(Adaptation, NeverReadsHeldOutReturnsOrGroundTruth) {
  eval::EvalOptions options;
  options.holdout = eval::HoldoutSpec::parse("pixels:0.3");
  const data::TrainingSample plane = test::planeSample(0, 10.0, false);
  StereoLidarRig rig;
  rig.camera = plane.camera;
  StereoLidarFrame a;
  a.left = plane.left;
  a.right = plane.right;
  a.depth_sparse = plane.sparse.clone();
  StereoLidarFrame b = a;
  b.depth_sparse = plane.sparse.clone();
  const cv::Mat withheld = eval::holdOut(plane.sparse, *options.holdout).target > 0;
  ASSERT_GT(cv::countNonZero(withheld), 20);
  b.depth_sparse.setTo(3.0f, withheld);  // still returns (the split is by pixel), at another depth
  b.depth_gt = cv::Mat(plane.sparse.size(), CV_32FC1, cv::Scalar(5.0f));

  const auto adapted = [&](const StereoLidarFrame& f, bool whole_scan) {
    const cv::Mat input = whole_scan ? f.depth_sparse : eval::methodInput(f, rig, options);
    std::vector<data::TrainingSample> samples{adaptationSample({f.left, f.right, input, rig.camera})};
    EXPECT_TRUE(samples[0].gt.empty());
    EXPECT_TRUE(samples[0].sparse_target.empty());
    std::ostringstream log;
    Adapter adapter(tinyNet(), AdaptationData::inMemory(samples, "frame"), quick(3, 1e-3), log);
    adapter.run();
    return weightsOf(adapter.model());
  };
  const cv::Mat input_b = eval::methodInput(b, rig, options);
  EXPECT_EQ(cv::countNonZero(input_b == 3.0f), 0) << "a held-out sentinel reached the input";
  EXPECT_EQ(cv::norm(input_b, eval::methodInput(a, rig, options), cv::NORM_INF), 0.0);
  const auto from_a = adapted(a, false);
  EXPECT_TRUE(sameWeights(from_a, adapted(b, false)));
  EXPECT_FALSE(sameWeights(from_a, adapted(b, true))) << "the test could not see a leak";
}

// The file: weights only, metadata saying what was done, never over the starting file (a failing
// write is test_train_tool's AdaptToolWritesAtomically).
TEST(Adaptation, WritesAWeightsFileAndNeverTheStartingOne) {
  test::TempDir dir("adaptation");
  const std::string init = dir / "init.pt", out = dir / "adapted.pt";
  net::LiStereoNet model = tinyNet();
  net::saveWeights(init, model, {"tiny planes", 7, 1, "", "test"});
  const std::string init_bytes = readAll(init);
  std::ostringstream log;
  const auto data = AdaptationData::inMemory(planes(2), "2 planes");
  const AdaptationOutcome o = adaptCheckpoint(init, out, data, quick(2, 1e-3), "cpu", log);
  const net::CheckpointInfo info = net::readCheckpointInfo(out);
  EXPECT_FALSE(info.has_optimizer);
  EXPECT_EQ(info.metadata.steps, 7 + o.kept_step);
  EXPECT_EQ(info.metadata.data.rfind("adapted from init.pt on 2 planes: 2 steps", 0), 0u) << info.metadata.data;
  EXPECT_NE(info.metadata.data.find("\ntiny planes"), std::string::npos) << info.metadata.data;

  EXPECT_THROW(adaptCheckpoint(init, init, data, quick(2, 1e-3), "cpu", log), std::invalid_argument);
  EXPECT_THROW(adaptCheckpoint(init, dir / "./init.pt", data, quick(2, 1e-3), "cpu", log), std::invalid_argument);
  EXPECT_EQ(readAll(init), init_bytes);
}
