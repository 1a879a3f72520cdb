// Real stereo pairs (no LiDAR, no ground truth) mixed into training: the config keys, the cached
// samples, their batches and losses (L_depth exactly 0), the mix in the trainer, resume, and a few
// steps that lower the photometric loss on the pairs. Pairs are generated (common/stereo_pair_files.h).
#include <gtest/gtest.h>

#include <sstream>

#include "common/error_of.h"
#include "common/stereo_pair_files.h"
#include "listereo/net/checkpoint.h"
#include "listereo/train/data_parallel.h"
#include "listereo/train/real_pair_samples.h"
#include "listereo/train/trainer.h"
#include "train_test_util.h"

using namespace listereo;
using namespace listereo::train;
using listereo::test::errorOf;

namespace {

TrainConfig mixedRun(const std::string& out_dir, const std::string& pairs) {
  TrainConfig c;
  c.output_dir = out_dir;
  c.gt_topic = "/gt";  // supervised streets + self-supervised pairs: Supervision::kMixed
  c.real_pairs = {pairs};
  c.real_pair_share = 0.5;
  c.epochs = 2;
  c.batch_size = 2;
  c.crop_width = 256;
  c.crop_height = 64;
  c.checkpoint_every = 2;
  c.log_every = 100;
  c.threads = 1;  // bit-identical reruns
  c.val_baselines = {};
  return c;
}

data::SampleSet pairSet(const TrainConfig& c) {
  std::ostringstream quiet;
  return loadRealPairSamples(c, quiet, [] { return false; }).samples;
}

TrainingData streetsAndPairs(const test::TempDir& dir, const TrainConfig& c, int streets = 6) {
  return {test::planeSet(dir / "train.samples", streets, /*with_gt=*/true),
          test::planeSet(dir / "val.samples", 2, true, 100), "planes", pairSet(c)};
}

// The pairs alone, each cropped as in epoch 0, in one batch.
Batch pairBatch(const data::SampleSet& pairs, const TrainConfig& c) {
  std::vector<data::TrainingSample> samples;
  for (std::size_t i = 0; i < pairs.size(); ++i) samples.push_back(prepareSample(pairs.read(i), c, 0, 1000 + i));
  return makeBatch(samples, 100.f, supervisionOf(c));
}

}  // namespace

TEST(RealPairsConfig, KeysValidateAndMakeAMix) {
  TrainConfig c;
  c.set("real_pairs", "a,b");
  c.set("real_pair_share", "0.3");
  EXPECT_EQ(c.real_pairs, (std::vector<std::string>{"a", "b"}));
  EXPECT_FALSE(c.mixedSupervision());  // self-supervised streets: the pairs are just more self-supervised samples
  c.gt_topic = "/gt";
  EXPECT_TRUE(c.mixedSupervision());
  EXPECT_EQ(supervisionOf(c), Supervision::kMixed);
  EXPECT_NO_THROW(c.validate());
  c.real_pair_share = 1;
  EXPECT_NE(errorOf([&] { c.validate(); }).find("real_pair_share must be in (0, 1)"), std::string::npos);
  c.real_pair_share = 0.3;
  c.crop_width = c.crop_height = 0;
  EXPECT_NE(errorOf([&] { c.validate(); }).find("real_pairs need crops"), std::string::npos);
  EXPECT_NE(TrainConfig().toYaml().find("real_pair_share: 0.25"), std::string::npos);
  EXPECT_FALSE(TrainConfig::changeableOnResume("real_pairs"));
  EXPECT_FALSE(TrainConfig::changeableOnResume("real_pair_share"));

  test::TempDir dir("real_pairs_yaml");
  util::writeFileAtomically(dir / "train.yaml", "real_pairs: [pairs/rec]\n");
  EXPECT_EQ(loadTrainConfig(dir / "train.yaml").real_pairs, std::vector<std::string>{dir / "pairs/rec"});
}

TEST(RealPairSamples, LoadIntoTheCacheAndRefuseAPairSmallerThanTheCrop) {
  test::TempDir dir("real_pairs_cache");
  test::writePairFolder(dir / "rec", 3);
  TrainConfig c = mixedRun(dir / "out", dir / "rec");
  std::ostringstream out;
  const RealPairSamples loaded = loadRealPairSamples(c, out, [] { return false; });
  ASSERT_EQ(loaded.samples.size(), 3u);
  EXPECT_EQ(loaded.description, "real pairs: rec (3 pairs)");
  EXPECT_NE(out.str().find("decoding the stereo pairs"), std::string::npos) << out.str();
  const data::TrainingSample s = loaded.samples.read(2);
  EXPECT_DOUBLE_EQ(s.focalBaseline(), test::kPairFocalBaseline);
  EXPECT_EQ(cv::countNonZero(s.sparse), 0);
  EXPECT_FALSE(s.hasGroundTruth());
  std::ostringstream again;
  EXPECT_EQ(loadRealPairSamples(c, again, [] { return false; }).samples.size(), 3u);
  EXPECT_EQ(again.str().find("decoding"), std::string::npos) << "the second load reads the cache";

  c.crop_width = 300;
  const std::string e = errorOf([&] { pairSet(c); });
  EXPECT_NE(e.find("rec/left/pair_0.png is 288x72, smaller than the training crop 300x64"), std::string::npos) << e;
}

TEST(RealPairSamples, APairOnlyBatchHasFiniteLossesAndADepthTermOfExactlyZero) {
  test::TempDir dir("real_pairs_loss");
  test::writePairFolder(dir / "rec", 2);
  const TrainConfig c = mixedRun(dir / "out", dir / "rec");
  const data::SampleSet pairs = pairSet(c);
  const Batch batch = pairBatch(pairs, c);
  EXPECT_EQ(batch.sparse_inverted.count_nonzero().item<std::int64_t>(), 0) << "no LiDAR input";
  EXPECT_EQ(batch.depth_target.count_nonzero().item<std::int64_t>(), 0) << "no L_depth target";
  std::vector<data::TrainingSample> one{prepareSample(pairs.read(0), c, 0, 0)};
  EXPECT_NE(errorOf([&] { makeBatch(one, 100.f, Supervision::kGroundTruth); }).find("has no ground truth"),
            std::string::npos);

  torch::manual_seed(3);
  DataParallel single{DataParallelOptions{}};
  TrainingStep step(net::LiStereoNet(test::tinyModel()), c, single);
  step.model()->train();
  const StepLosses l = step.computeGradients(batch);
  EXPECT_EQ(l.depth, 0.0);
  EXPECT_TRUE(std::isfinite(l.total) && std::isfinite(l.photometric) && std::isfinite(l.smooth));
  EXPECT_GT(l.photometric, 0);
  EXPECT_GT(l.smooth, 0);
  EXPECT_NEAR(l.total, 0.5 * l.photometric + 0.01 * l.smooth, 1e-6 * l.total);  // the mix's gamma: self-supervised
  bool any_gradient = false;
  for (const auto& p : step.model()->parameters())
    if (p.grad().defined()) {
      EXPECT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
      any_gradient = any_gradient || p.grad().abs().sum().item<double>() > 0;
    }
  EXPECT_TRUE(any_gradient);
}

TEST(Trainer, MixesThePairsIntoEachBatchAndNeverValidatesThem) {
  test::TempDir dir("real_pairs_mix");
  test::writePairFolder(dir / "rec", 3);
  const TrainConfig c = mixedRun(dir / "out", dir / "rec");
  std::ostringstream out;
  Trainer trainer(c, test::tinyModel(), streetsAndPairs(dir, c), out);
  EXPECT_EQ(trainer.stepsPerEpoch(), 6) << "6 streets, one per batch of 2 beside one pair";
  EXPECT_NE(out.str().find("3 real stereo pairs"), std::string::npos) << out.str();
  for (int t = 0; t < 6; ++t) {
    const Batch b = trainer.loadBatch(0, t);
    ASSERT_EQ(b.size(), 2u);
    EXPECT_GT(b.depth_target[0].count_nonzero().item<std::int64_t>(), 0) << "a street with its ground truth";
    EXPECT_EQ(b.depth_target[1].count_nonzero().item<std::int64_t>(), 0) << "a pair";
    EXPECT_EQ(b.sparse_inverted[1].count_nonzero().item<std::int64_t>(), 0);
    EXPECT_DOUBLE_EQ(b.focal_baseline[1].item<double>(), test::kPairFocalBaseline);
  }
  TrainConfig one_epoch = c;
  one_epoch.epochs = 1;
  Trainer short_run(one_epoch, test::tinyModel(), streetsAndPairs(dir, c), out);
  ASSERT_EQ(short_run.run([] { return false; }).status, TrainOutcome::Status::kFinished);
  const auto vals = TrainingLog::readValidations(c.output_dir + "/val_log.csv");
  ASSERT_EQ(vals.size(), 1u);
  EXPECT_EQ(vals[0].frames, 2u) << "the validation streets only, never the pairs";
  EXPECT_EQ(vals[0].protocol, "ground_truth");
  const auto steps = TrainingLog::readSteps(c.output_dir + "/train_log.csv");
  for (const auto& s : steps) EXPECT_GT(s.depth, 0) << "the streets' L_depth is still there";
}

TEST(Trainer, ResumeWithPairsContinuesTheSameRunAndRefusesOtherPairs) {
  test::TempDir dir("real_pairs_resume");
  test::writePairFolder(dir / "rec", 3);
  std::ostringstream out;
  const TrainConfig straight = mixedRun(dir / "straight", dir / "rec");
  Trainer(straight, test::tinyModel(), streetsAndPairs(dir, straight, 4), out).run([] { return false; });
  const TrainConfig broken = mixedRun(dir / "broken", dir / "rec");
  {
    Trainer first(broken, test::tinyModel(), streetsAndPairs(dir, broken, 4), out);
    EXPECT_EQ(first.run([&first] { return first.steps() >= 2; }).steps, 3);
  }
  {
    Trainer second(broken, test::tinyModel(), streetsAndPairs(dir, broken, 4), out);
    second.resume(second.checkpointPath());
    second.run([] { return false; });
  }
  const auto a = TrainingLog::readSteps(straight.output_dir + "/train_log.csv");
  const auto b = TrainingLog::readSteps(broken.output_dir + "/train_log.csv");
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(b[i].total, a[i].total, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(b[i].photometric, a[i].photometric, 1e-6) << "step " << a[i].step;
  }

  // Other pairs (one more) or another share: not the same run.
  test::writePairFolder(dir / "rec4", 4);
  TrainingData other = streetsAndPairs(dir, broken, 4);  // the config names the same folder ...
  other.real_pairs = pairSet(mixedRun(dir / "broken", dir / "rec4"));  // ... but it now holds 4 pairs
  Trainer third(broken, test::tinyModel(), std::move(other), out);
  std::string e = errorOf([&] { third.resume(third.checkpointPath()); });
  EXPECT_NE(e.find("3 real stereo pairs, real_pairs now give 4"), std::string::npos) << e;
  TrainConfig share = broken;
  share.real_pair_share = 0.25;
  Trainer fourth(share, test::tinyModel(), streetsAndPairs(dir, share, 4), out);
  e = errorOf([&] { fourth.resume(fourth.checkpointPath()); });
  EXPECT_NE(e.find("real_pair_share"), std::string::npos) << e;
}

TEST(Trainer, AFewMixedStepsLowerThePhotometricLossOnThePairs) {
  test::TempDir dir("real_pairs_learn");
  test::writePairFolder(dir / "rec", 2, 40);
  TrainConfig c = mixedRun(dir / "out", dir / "rec");
  c.batch_size = 4;
  c.real_pair_share = 0.5;
  c.learning_rate = 1e-3;
  c.epochs = 40;
  c.max_steps = 30;
  c.lr_milestones = {};
  c.val_max_frames = 1;
  std::ostringstream out;
  TrainingData data = streetsAndPairs(dir, c, 4);
  const Batch pairs = pairBatch(data.real_pairs, c);
  Trainer trainer(c, test::tinyModel(), std::move(data), out);
  const double before = trainer.trainingStep().computeGradients(pairs).photometric;
  ASSERT_EQ(trainer.run([] { return false; }).steps, 30);
  const double after = trainer.trainingStep().computeGradients(pairs).photometric;
  RecordProperty("photometric_before", std::to_string(before));
  RecordProperty("photometric_after", std::to_string(after));
  EXPECT_LT(after, 0.9 * before) << "photometric loss on the pairs: " << before << " -> " << after;
}
