// The training loop in-process on tiny synthetic samples: an end-to-end run, stop + resume equal to
// an uninterrupted run, and the checkpoint errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "listereo/net/checkpoint.h"
#include "listereo/train/trainer.h"
#include "listereo/train/validation.h"
#include "train_test_util.h"

using namespace listereo;
using namespace listereo::train;
namespace fs = std::filesystem;

namespace {

TrainConfig tinyRun(const std::string& out_dir) {
  TrainConfig c;
  c.output_dir = out_dir;
  c.epochs = 2;
  c.batch_size = 2;
  c.crop_width = 256;
  c.crop_height = 64;
  c.los = 0.5;
  c.lr_milestones = {1};  // the schedule changes inside the run
  c.checkpoint_every = 2;
  c.log_every = 1;
  c.threads = 1;  // one thread: bit-identical reruns
  c.val_baselines = {"ip_basic"};
  return c;
}

TrainingData planes(const test::TempDir& dir, bool val_gt = true) {
  return {test::planeSet(dir / "train.samples", 6, false), test::planeSet(dir / (val_gt ? "val_gt.samples" : "val.samples"), 2, val_gt, 100),
          "6 synthetic planes"};
}

std::vector<StepRecord> losses(const std::string& out_dir) { return TrainingLog::readSteps(out_dir + "/train_log.csv"); }

}  // namespace

TEST(Trainer, RunsEndToEndAndWritesCheckpointLogsAndPlot) {
  test::TempDir dir("trainer_e2e");
  const TrainConfig config = tinyRun(dir / "out");
  std::ostringstream out;
  Trainer trainer(config, test::tinyModel(), planes(dir), out);
  EXPECT_EQ(trainer.stepsPerEpoch(), 3);
  const TrainOutcome outcome = trainer.run([] { return false; });
  EXPECT_EQ(outcome.status, TrainOutcome::Status::kFinished);
  EXPECT_EQ(outcome.steps, 6);

  const auto steps = losses(config.output_dir);
  ASSERT_EQ(steps.size(), 6u);
  for (const auto& s : steps) {
    EXPECT_TRUE(std::isfinite(s.total) && s.total > 0);
    EXPECT_GT(s.depth, 0);
    EXPECT_GT(s.photometric, 0);
    EXPECT_GT(s.smooth, 0);
    EXPECT_NEAR(s.total, s.depth + 0.5 * s.photometric + 0.01 * s.smooth, 1e-4 * s.total);
  }
  EXPECT_DOUBLE_EQ(steps[2].learning_rate, 1e-4);
  EXPECT_DOUBLE_EQ(steps[3].learning_rate, 5e-5);
  EXPECT_EQ(steps[3].epoch, 2);

  const auto vals = TrainingLog::readValidations(config.output_dir + "/val_log.csv");
  ASSERT_EQ(vals.size(), 4u);  // (listereo, ip_basic) after each epoch
  EXPECT_EQ(vals[0].method, "listereo");
  EXPECT_EQ(vals[0].protocol, "ground_truth");
  EXPECT_EQ(vals[0].frames, 2u);
  EXPECT_EQ(vals[1].method, "ip_basic");
  EXPECT_GT(vals[2].metrics.rmse_mm, 0);

  const TrainingCheckpoint ck = readTrainingCheckpoint(trainer.checkpointPath());
  EXPECT_EQ(ck.steps, 6);
  EXPECT_EQ(ck.samples, 6u);
  EXPECT_EQ(ck.config.differences(config), "");
  EXPECT_EQ(ck.model.differences(test::tinyModel()), "");
  net::CheckpointInfo info;
  net::loadModel(trainer.modelPath(), &info);  // the final model loads for inference ...
  EXPECT_FALSE(info.has_optimizer);
  EXPECT_THROW(readTrainingCheckpoint(trainer.modelPath()), net::CheckpointError);  // ... but is no resume point
  const cv::Mat plot = cv::imread(trainer.plotPath());
  EXPECT_FALSE(plot.empty());
  EXPECT_NE(out.str().find("validation after epoch 2"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("ETA"), std::string::npos) << out.str();
}

TEST(Trainer, StopAndResumeGivesTheLossesOfAnUninterruptedRun) {
  test::TempDir dir("trainer_resume");
  std::ostringstream out;
  const TrainConfig straight = tinyRun(dir / "straight");
  Trainer(straight, test::tinyModel(), planes(dir), out).run([] { return false; });

  // Interrupted during step 4 (mid-epoch 2, after the checkpoint of step 2): it finishes step 4,
  // checkpoints, stops; a new process-like trainer resumes from that checkpoint.
  const TrainConfig broken = tinyRun(dir / "broken");
  {
    Trainer first(broken, test::tinyModel(), planes(dir), out);
    const TrainOutcome o = first.run([&first] { return first.steps() >= 3; });
    EXPECT_EQ(o.status, TrainOutcome::Status::kStopped);
    EXPECT_EQ(o.steps, 4);
  }
  {
    Trainer second(broken, test::tinyModel(), planes(dir), out);
    second.resume(second.checkpointPath());
    EXPECT_EQ(second.steps(), 4);
    EXPECT_EQ(second.run([] { return false; }).status, TrainOutcome::Status::kFinished);
  }
  const auto a = losses(straight.output_dir), b = losses(broken.output_dir);
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i].step, a[i].step);
    EXPECT_NEAR(b[i].total, a[i].total, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(b[i].depth, a[i].depth, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(b[i].photometric, a[i].photometric, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(b[i].smooth, a[i].smooth, 1e-6) << "step " << a[i].step;
    EXPECT_EQ(b[i].learning_rate, a[i].learning_rate);
  }
  // And the weights at the end are the same.
  const net::LiStereoNet wa = net::loadModel(straight.output_dir + "/model.pt");
  const net::LiStereoNet wb = net::loadModel(broken.output_dir + "/model.pt");
  const auto pa = wa->parameters(), pb = wb->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::allclose(pa[i], pb[i], 1e-5, 1e-6)) << i;
}

TEST(Trainer, MismatchedOrCorruptCheckpointsAreClearErrors) {
  test::TempDir dir("trainer_bad_ckpt");
  std::ostringstream out;
  TrainConfig config = tinyRun(dir / "out");
  config.max_steps = 2;
  {
    Trainer t(config, test::tinyModel(), planes(dir), out);
    EXPECT_EQ(t.run([] { return false; }).status, TrainOutcome::Status::kStepLimit);
  }
  const std::string ckpt = config.output_dir + "/checkpoint.pt";
  const auto expectError = [&](const TrainConfig& c, const net::ModelConfig& m, const std::string& path,
                               const std::string& needle, TrainingData data) {
    Trainer t(c, m, std::move(data), out);
    try {
      t.resume(path);
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const net::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  TrainConfig other = config;
  other.batch_size = 3;
  expectError(other, test::tinyModel(), ckpt, "batch_size", planes(dir));
  net::ModelConfig wider = test::tinyModel();
  wider.fusion_channels = 24;
  expectError(config, wider, ckpt, "fusion_channels", planes(dir));
  expectError(config, test::tinyModel(), ckpt, "samples",
              {test::planeSet(dir / "more.samples", 8, false), {}, "8 planes"});
  // Run keys may change: more epochs, other threads.
  TrainConfig longer = config;
  longer.epochs = 3;
  longer.threads = 2;
  longer.max_steps = 0;
  Trainer(longer, test::tinyModel(), planes(dir), out).resume(ckpt);

  const std::string broken = dir / "broken.pt";
  fs::copy_file(ckpt, broken);
  fs::resize_file(broken, fs::file_size(broken) / 2);
  expectError(config, test::tinyModel(), broken, "corrupt", planes(dir));
  expectError(config, test::tinyModel(), dir / "missing.pt", "does not exist", planes(dir));
}

TEST(Trainer, AFailedSaveKeepsThePreviousCheckpoint) {
  test::TempDir dir("trainer_failed_save");
  std::ostringstream out;
  TrainConfig config = tinyRun(dir / "out");
  config.max_steps = 2;
  config.checkpoint_every = 0;
  Trainer(config, test::tinyModel(), planes(dir), out).run([] { return false; });
  const std::string ckpt = config.output_dir + "/checkpoint.pt";
  // The checkpoint is written next to its target and renamed: block that temporary name.
  fs::create_directories(ckpt + ".tmp." + std::to_string(::getpid()) + "/x");
  config.max_steps = 3;
  Trainer t(config, test::tinyModel(), planes(dir), out);
  t.resume(ckpt);
  EXPECT_THROW(t.run([] { return false; }), net::CheckpointError);
  EXPECT_EQ(readTrainingCheckpoint(ckpt).steps, 2) << "the previous checkpoint is intact";
}

TEST(Trainer, TooFewSamplesOrAnUnknownBaselineAreClearErrors) {
  test::TempDir dir("trainer_few");
  std::ostringstream out;
  TrainConfig config = tinyRun(dir / "out");
  config.val_baselines = {"ip_basics"};
  EXPECT_THROW(Trainer(config, test::tinyModel(), planes(dir), out), std::invalid_argument);
  config.val_baselines = {};
  config.batch_size = 8;
  try {
    Trainer(config, test::tinyModel(), planes(dir), out);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6 training samples"), std::string::npos) << e.what();
  }
}

TEST(Validation, HeldOutLidarWithoutGroundTruth) {
  test::TempDir dir("trainer_val");
  torch::manual_seed(3);
  net::LiStereoNet model(test::tinyModel());
  const data::SampleSet val = test::planeSet(dir / "val.samples", 2, false);
  ValidationOptions o;
  o.baselines = {"nearest"};
  o.threads = 1;
  const auto records = validate(model, val, o);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].method, "listereo");
  EXPECT_EQ(records[0].protocol, "held_out_lidar");
  EXPECT_EQ(records[1].method, "nearest");
  // Nearest-neighbour fill of a plane from 80 % of its returns is nearly exact on the other 20 %.
  EXPECT_LT(records[1].metrics.rmse_mm, 1.0);
  EXPECT_GT(records[0].metrics.rmse_mm, 0.0);
  EXPECT_TRUE(model->is_training()) << "validation leaves the model in train mode";
}

TEST(Trainer, InitWeightsStartsAFreshRunFromACheckpointsWeights) {
  test::TempDir dir("trainer_init_weights");
  const TrainConfig first = tinyRun(dir / "first");
  std::ostringstream out;
  Trainer(first, test::tinyModel(), planes(dir), out).run([] { return false; });

  TrainConfig fine = tinyRun(dir / "fine");
  fine.init_weights = first.output_dir + "/model.pt";
  fine.epochs = 1;
  fine.seed = 99;  // another initialisation: the weights must come from the file, not the seed
  Trainer tuned(fine, test::tinyModel(), planes(dir), out);
  EXPECT_EQ(tuned.steps(), 0);
  EXPECT_NE(out.str().find("weights from " + fine.init_weights), std::string::npos) << out.str();
  // Step 0's loss is the first run's final model's, not that of a fresh network.
  tuned.run([] { return false; });
  const auto fine_steps = losses(fine.output_dir), first_steps = losses(first.output_dir);
  ASSERT_FALSE(fine_steps.empty());
  EXPECT_LT(fine_steps.front().depth, first_steps.front().depth);

  net::ModelConfig other = test::tinyModel();
  other.residual_blocks += 1;
  EXPECT_THROW(Trainer(fine, other, planes(dir), out), net::CheckpointError);
  fine.init_weights = dir / "missing.pt";
  EXPECT_THROW(Trainer(fine, test::tinyModel(), planes(dir), out), net::CheckpointError);
}

TEST(Trainer, AugmentationIsAppliedWhereSamplesBecomeBatches) {
  test::TempDir dir("trainer_augmentation");
  std::ostringstream out;
  const TrainConfig plain = tinyRun(dir / "plain");
  const Trainer off(plain, test::tinyModel(), planes(dir), out);
  TrainConfig flipped = plain;
  flipped.augmentation.flip = 1;
  const Trainer on(flipped, test::tinyModel(), planes(dir), out);
  const Batch a = off.loadBatch(0, 1), b = on.loadBatch(0, 1);
  // Every sample flipped: the new left image is the old right one, mirrored.
  EXPECT_TRUE(torch::equal(b.left, torch::flip(a.right, {3})));
  EXPECT_TRUE(torch::equal(b.right, torch::flip(a.left, {3})));
  EXPECT_TRUE(torch::equal(on.loadBatch(0, 1).left, b.left)) << "a function of (seed, epoch, sample)";
  EXPECT_NE(out.str().find("augmentation on"), std::string::npos) << out.str();
  TrainConfig bright = plain;
  bright.augmentation.image.brightness = 0.2;
  bright.augmentation.image.stereo_difference = 0.1;
  const Batch c = Trainer(bright, test::tinyModel(), planes(dir), out).loadBatch(0, 1);
  EXPECT_FALSE(torch::equal(c.left, a.left));
  EXPECT_TRUE(torch::equal(c.sparse_inverted, a.sparse_inverted)) << "image changes leave the LiDAR alone";
}
