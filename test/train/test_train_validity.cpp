// The validity head in training (#34): no-surface pixels (+Inf in a sample's ground truth) reach the batch as
// labels, train_only_validity moves the head's weights and nothing else, and validation reports the share of the
// sky given a depth below 30 m beside the RMSE (val_log.csv).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "listereo/train/batch.h"
#include "listereo/train/training_log.h"
#include "listereo/train/training_step.h"
#include "listereo/train/validation.h"
#include "train_test_util.h"
#include "weights_test_util.h"

using namespace listereo;
using namespace listereo::train;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A plane sample whose top `sky_rows` rows have no surface.
data::TrainingSample skySample(int seed, double depth, int sky_rows) {
  data::TrainingSample s = test::planeSample(seed, depth, true, 48, 96);
  s.gt.rowRange(0, sky_rows).setTo(kInf);
  return s;
}

net::ModelConfig withHead() {
  net::ModelConfig c = test::tinyModel();
  c.fill_fusion_channels = 4;
  c.validity_channels = 4;
  return c;
}

TrainConfig stepConfig(bool only_validity) {
  TrainConfig c;
  c.learning_rate = 1e-2;
  c.precision = "float32";
  c.gt_topic = "/gt";
  c.train_only_validity = only_validity;
  return c;
}

// Every parameter and buffer outside the validity head, by name.
std::vector<std::pair<std::string, torch::Tensor>> networkWeights(const net::LiStereoNet& m) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : m->named_parameters())
    if (p.key().rfind("validity_head.", 0) != 0) out.emplace_back(p.key(), p.value().detach().clone());
  for (const auto& b : m->named_buffers())
    if (b.key().rfind("validity_head.", 0) != 0) out.emplace_back(b.key(), b.value().detach().clone());
  return out;
}

// Names of the tensors of `before` that differ in `m` now.
std::vector<std::string> changed(const std::vector<std::pair<std::string, torch::Tensor>>& before,
                                 const net::LiStereoNet& m) {
  const auto now = networkWeights(m);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < before.size(); ++i)
    if (!torch::equal(before[i].second, now[i].second)) out.push_back(before[i].first);
  return out;
}

}  // namespace

TEST(ValidityBatch, NoSurfaceIsALabelAndNoTarget) {
  const Batch b = makeBatch({skySample(1, 10.0, 5)}, 100.f, Supervision::kGroundTruth);
  ASSERT_TRUE(b.no_surface.defined());
  EXPECT_EQ(b.no_surface.narrow(2, 0, 5).min().item<float>(), 1.f);
  EXPECT_EQ(b.no_surface.narrow(2, 5, 43).max().item<float>(), 0.f);
  EXPECT_EQ(b.depth_target.narrow(2, 0, 5).abs().max().item<float>(), 0.f);  // no L_depth target in the sky
  EXPECT_EQ(b.depth_target.narrow(2, 5, 43).min().item<float>(), 10.f);
}

TEST(TrainOnlyValidity, MovesTheHeadAndNothingElse) {
  torch::manual_seed(2);
  const Batch batch = makeBatch({skySample(1, 10.0, 16), skySample(2, 14.0, 16)}, 100.f, Supervision::kGroundTruth);
  DataParallel local(DataParallelOptions{});
  net::LiStereoNet model(withHead());
  model->train();
  const auto before = networkWeights(model);
  std::vector<torch::Tensor> head;
  for (const auto& p : model->validity_head->parameters()) head.push_back(p.detach().clone());
  TrainingStep step(model, stepConfig(true), local);
  for (int i = 0; i < 3; ++i) {
    const StepLosses l = step.computeGradients(batch);
    ASSERT_TRUE(std::isfinite(l.total));
    EXPECT_GT(l.validity, 0.0);
    EXPECT_DOUBLE_EQ(l.total, l.validity);  // what it optimises
    step.apply(1e-2);
  }
  const auto moved = changed(before, model);
  EXPECT_TRUE(moved.empty()) << moved.size() << " tensors outside the head changed, e.g. " << moved.front();
  std::size_t head_changed = 0, k = 0;
  for (const auto& p : model->validity_head->parameters()) head_changed += !torch::equal(head[k++], p);
  EXPECT_GT(head_changed, 0u);

  // The same comparison sees a normal step move the network (and with it the BatchNorm statistics).
  net::LiStereoNet other(withHead());
  other->train();
  const auto other_before = networkWeights(other);
  TrainingStep normal(other, stepConfig(false), local);
  const StepLosses l = normal.computeGradients(batch);
  EXPECT_GT(l.validity, 0.0);
  normal.apply(1e-2);
  EXPECT_GT(changed(other_before, other).size(), before.size() / 2);
}

TEST(TrainOnlyValidity, IsRefusedForAModelWithoutAHead) {
  DataParallel local(DataParallelOptions{});
  EXPECT_THROW(TrainingStep(net::LiStereoNet(test::tinyModel()), stepConfig(true), local), std::invalid_argument);
}

TEST(ValidationSkyShare, IsTheShareOfNoSurfaceGivenADepthBelow30m) {
  test::TempDir dir("validity_val");
  // d_max 20 m: every depth the network gives is <= 20 m, so every sky pixel counts.
  net::ModelConfig c = test::tinyModel();
  c.d_max = 20.f;
  net::LiStereoNet model(c);
  data::SampleSet sky, clear;
  sky.add(data::SampleCache::openOrBuild(dir / "sky.cache", "sky", [](const data::SampleCache::Sink& sink) {
    sink(skySample(1, 10.0, 12));
    sink(skySample(2, 12.0, 8));
  }));
  clear.add(data::SampleCache::openOrBuild(dir / "clear.cache", "clear", [](const data::SampleCache::Sink& sink) {
    sink(test::planeSample(1, 10.0, true, 48, 96));
  }));
  ValidationOptions o;
  o.threads = 1;
  const auto with_sky = validate(model, sky, o);
  ASSERT_EQ(with_sky.front().method, "listereo");
  EXPECT_DOUBLE_EQ(with_sky.front().no_surface_below_30m, 1.0);
  EXPECT_EQ(with_sky.front().frames, 2u);
  EXPECT_TRUE(std::isfinite(with_sky.front().metrics.rmse_mm)) << "the sky is no target of the RMSE";
  EXPECT_TRUE(std::isnan(validate(model, clear, o).front().no_surface_below_30m));
  // And val_log.csv keeps it.
  {
    TrainingLog log(dir.path.string(), -1);
    ValidationRecord r = with_sky.front();
    r.no_surface_below_30m = 0.25;
    log.add(r);
  }
  const auto back = TrainingLog::readValidations(dir / "val_log.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_DOUBLE_EQ(back.front().no_surface_below_30m, 0.25);
}
