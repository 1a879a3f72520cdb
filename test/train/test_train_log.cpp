#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "listereo/train/progress.h"
#include "listereo/train/stop_signal.h"
#include "listereo/train/training_log.h"

using namespace listereo;
using namespace listereo::train;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("listereo_log_test_" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

StepRecord step(std::int64_t s) {
  return {s, static_cast<int>((s - 1) / 4 + 1), 1e-4, 1.0 / s, 0.5 / s, 0.123456789 + s, 1e-3 * s, 9.5, 2.0 * s};
}

ValidationRecord validation(std::int64_t s, const std::string& method, double rmse) {
  ValidationRecord v;
  v.step = s;
  v.epoch = static_cast<int>(s / 4);
  v.method = method;
  v.protocol = "ground_truth";
  v.frames = 3;
  v.metrics.rmse_mm = rmse;
  v.metrics.mae_mm = rmse / 2;
  return v;
}

}  // namespace

TEST(TrainingLog, WritesEveryTermAndReadsItBack) {
  TempDir dir;
  {
    TrainingLog log(dir.path.string(), -1);
    for (int s = 1; s <= 8; ++s) log.add(step(s));
    log.add(validation(4, "listereo", 3000));
    log.add(validation(4, "ip_basic", 2500));
    log.add(validation(8, "listereo", 2000));
    log.writePlot((dir.path / "curves.png").string());
  }
  const auto steps = TrainingLog::readSteps((dir.path / "train_log.csv").string());
  ASSERT_EQ(steps.size(), 8u);
  EXPECT_EQ(steps[6].step, 7);
  EXPECT_EQ(steps[6].epoch, 2);
  EXPECT_NEAR(steps[6].photometric, 0.123456789 + 7, 1e-7);  // 9 significant digits: float round trip
  EXPECT_NEAR(steps[6].total, 1.0 / 7, 1e-9);
  EXPECT_DOUBLE_EQ(steps[6].smooth, 7e-3);
  const auto vals = TrainingLog::readValidations((dir.path / "val_log.csv").string());
  ASSERT_EQ(vals.size(), 3u);
  EXPECT_EQ(vals[1].method, "ip_basic");
  EXPECT_DOUBLE_EQ(vals[2].metrics.rmse_mm, 2000);
  const cv::Mat plot = cv::imread((dir.path / "curves.png").string());
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.cols, 3 * 640);
  EXPECT_EQ(plot.rows, 2 * 400);
}

TEST(TrainingLog, ResumeDropsRowsAfterTheCheckpointAndAppends) {
  TempDir dir;
  {
    TrainingLog log(dir.path.string(), -1);
    for (int s = 1; s <= 7; ++s) log.add(step(s));  // the run died at step 7, its checkpoint is at 4
    log.add(validation(4, "listereo", 3000));
    log.add(validation(6, "listereo", 2800));
  }
  {
    TrainingLog log(dir.path.string(), 4);
    EXPECT_EQ(log.steps().size(), 4u);
    EXPECT_EQ(log.validations().size(), 1u);
    log.add(step(5));
  }
  const auto steps = TrainingLog::readSteps((dir.path / "train_log.csv").string());
  ASSERT_EQ(steps.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(steps[i].step, static_cast<std::int64_t>(i + 1));
  EXPECT_EQ(TrainingLog::readValidations((dir.path / "val_log.csv").string()).size(), 1u);
  // A fresh run starts new files.
  { TrainingLog log(dir.path.string(), -1); }
  EXPECT_TRUE(TrainingLog::readSteps((dir.path / "train_log.csv").string()).empty());
}

// The logs' temporaries had a fixed name (train_log.csv.tmp): a link planted there had its target
// truncated and overwritten. A link at that name or at the one used now is left alone, its target intact.
TEST(TrainingLog, APlantedSymlinkIsNotWrittenThrough) {
  TempDir dir;
  const fs::path victim = dir.path / "victim.txt";
  std::ofstream(victim) << "precious";
  fs::create_symlink(victim, dir.path / "train_log.csv.tmp");
  { TrainingLog log(dir.path.string(), -1); log.add(step(1)); }
  fs::create_symlink(victim, dir.path / ("val_log.csv.tmp." + std::to_string(::getpid())));
  EXPECT_THROW(TrainingLog(dir.path.string(), -1), std::runtime_error);
  std::ifstream in(victim);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious");
  EXPECT_TRUE(fs::is_symlink(dir.path / "train_log.csv.tmp"));
  EXPECT_EQ(TrainingLog::readSteps((dir.path / "train_log.csv").string()).size(), 0u) << "rewritten by the second log";
}

TEST(TrainingLog, ForeignFileIsAnError) {
  TempDir dir;
  std::ofstream(dir.path / "train_log.csv") << "a,b,c\n1,2,3\n";
  EXPECT_THROW(TrainingLog(dir.path.string(), 5), std::runtime_error);
}

TEST(Progress, LineHasEveryTermThroughputAndEta) {
  Progress p(100, 4, 25, 10);
  for (int i = 0; i < 10; ++i) p.addStep(2.0);  // 5 samples/s, 0.5 steps/s
  EXPECT_DOUBLE_EQ(p.samplesPerSecond(), 5.0);
  StepRecord r = step(30);
  r.epoch = 2;
  const std::string line = p.line(r);
  for (const char* part : {"epoch 2/4", "step 5/25", "(30/100)", "depth", "photo", "smooth", "5.00 samples/s",
                           "ETA 2:20"})
    EXPECT_NE(line.find(part), std::string::npos) << part << " in: " << line;
  EXPECT_EQ(formatDuration(3725), "1:02:05");
  EXPECT_EQ(formatDuration(65), "1:05");
  EXPECT_EQ(formatDuration(-1), "?");
}

TEST(StopSignal, SigintAndSigtermBecomeAStopRequest) {
  StopSignal::reset();
  StopSignal::install();
  EXPECT_FALSE(StopSignal::requested());
  std::raise(SIGINT);
  EXPECT_TRUE(StopSignal::requested());
  EXPECT_EQ(StopSignal::signal(), SIGINT);
  // The handler has re-armed the default action: a second Ctrl-C would kill the process.
  struct sigaction current {};
  sigaction(SIGINT, nullptr, &current);
  EXPECT_EQ(current.sa_handler, SIG_DFL);
  StopSignal::reset();
  StopSignal::install();
  std::raise(SIGTERM);
  EXPECT_TRUE(StopSignal::requested());
  EXPECT_EQ(StopSignal::signal(), SIGTERM);
  StopSignal::reset();
  StopSignal::request();
  EXPECT_TRUE(StopSignal::requested());
  EXPECT_EQ(StopSignal::signal(), 0);
  StopSignal::uninstall();
  StopSignal::reset();
}
