// listereo_train as a user runs it: on tiny bags written at test time, as a subprocess (SIGINT and
// --resume included), with its cache and its errors.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include "listereo/net/checkpoint.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/conversions.h"
#include "listereo/train/training_log.h"
#include "train_test_util.h"

using namespace listereo;
namespace fs = std::filesystem;
const listereo::rosio::BagNames& names = listereo::rosio::kKitti2BagNames;

namespace {

struct ToolRun {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

/// Runs the tool; with `interrupt_at` set, sends SIGINT once a line containing it was printed;
/// with `file_size_limit` [bytes], no file it writes may grow beyond that (RLIMIT_FSIZE). SIGXFSZ is
/// left as it is: the tool itself must turn it into EFBIG (ignoreWriteSignals), or it dies of it.
ToolRun runTool(const std::vector<std::string>& args, const std::string& interrupt_at = "",
                rlim_t file_size_limit = 0, const char* tool = LISTEREO_TRAIN_TOOL) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    if (file_size_limit > 0) {
      ::signal(SIGXFSZ, SIG_DFL);  // as from a shell: a signal ignored here would be inherited through exec
      const rlimit lim{file_size_limit, file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    std::vector<char*> argv{const_cast<char*>(tool)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(tool, argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ToolRun run;
  bool sent = false;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) {
    run.output.append(buf, static_cast<std::size_t>(n));
    if (!interrupt_at.empty() && !sent && run.output.find(interrupt_at) != std::string::npos) {
      ::kill(pid, SIGINT);
      sent = true;
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return run;
}

StereoLidarRig rigOf(const data::TrainingSample& s) {
  StereoLidarRig rig;
  rig.camera = s.camera;  // T_cam_lidar = identity: the scan is given in the camera's axes
  return rig;
}

/// The plane's LiDAR returns as a scan: the sparse pixels back-projected.
LidarScan scanOf(const data::TrainingSample& s) {
  LidarScan scan;
  for (int r = 0; r < s.sparse.rows; ++r)
    for (int c = 0; c < s.sparse.cols; ++c)
      if (const float z = s.sparse.at<float>(r, c); z > 0)
        scan.xyzi.insert(scan.xyzi.end(), {static_cast<float>((c - s.camera.cx) * z / s.camera.fx),
                                           static_cast<float>((r - s.camera.cy) * z / s.camera.fy), z, 0.5f});
  return scan;
}

StereoLidarFrame frameOf(const data::TrainingSample& s) {
  StereoLidarFrame f;
  f.stamp_ns = s.stamp_ns;
  f.left = s.left;
  f.right = s.right;
  f.scan = scanOf(s);
  f.depth_gt = s.gt;
  return f;
}

void writePlaneBag(const std::string& path, int frames, bool with_gt, int first_seed) {
  const data::TrainingSample first = test::planeSample(first_seed, 8.0, with_gt);
  rosio::BagWriter writer(path, rigOf(first));
  for (int i = 0; i < frames; ++i) writer.write(frameOf(test::planeSample(first_seed + i, 8.0 + (i * 5) % 13, with_gt)));
  writer.close();
}

/// A bag whose clouds come 40 ms after the images: nothing synchronizes within 10 ms.
void writeUnsyncedBag(const std::string& path) {
  const data::TrainingSample s = test::planeSample(0, 10.0, false);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage tf;
  const ros::Time t0 = rosio::rosTimeFromNs(s.stamp_ns);
  tf.transforms.push_back(rosio::transformMsg(Eigen::Isometry3d::Identity(), names.left_frame, names.lidar_frame, t0));
  bag.write(names.tf_static, t0, tf);
  for (int i = 0; i < 3; ++i) {
    std_msgs::Header h;
    h.stamp = rosio::rosTimeFromNs(s.stamp_ns + i * 100'000'000LL);
    h.frame_id = names.left_frame;
    bag.write(names.left_image, h.stamp, rosio::colorImageToMsg(s.left, h));
    bag.write(names.left_info, h.stamp, rosio::cameraInfoFromStereo(s.camera, false, h));
    bag.write(names.right_image, h.stamp, rosio::colorImageToMsg(s.right, h));
    bag.write(names.right_info, h.stamp, rosio::cameraInfoFromStereo(s.camera, true, h));
    std_msgs::Header late = h;
    late.stamp = rosio::rosTimeFromNs(s.stamp_ns + i * 100'000'000LL + 40'000'000LL);
    late.frame_id = names.lidar_frame;
    bag.write(names.cloud, late.stamp, rosio::cloudFromLidarScan(scanOf(s), late));
  }
  bag.close();
}

class TrainTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("train_tool");
    writePlaneBag(*dir_ / "train.bag", 6, false, 0);
    writePlaneBag(*dir_ / "val.bag", 2, true, 50);
    std::ofstream(*dir_ / "tiny.yaml") << test::tinyModel().toYaml();
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string path(const std::string& name) { return *dir_ / name; }
  /// A small run: 3 steps per epoch of 2 samples, 3 epochs, validation on val.bag.
  static std::vector<std::string> smallRun(const std::string& out) {
    return {path("train.bag"), "--val-bags", path("val.bag"), "--model-config", path("tiny.yaml"), "--batch-size", "2",
            "--crop-width", "256", "--crop-height", "64", "--epochs", "3", "--lr-milestones", "2", "--threads", "1",
            "--log-every", "1", "--checkpoint-every", "0", "--output-dir", path(out), "--cache-dir", path("cache")};
  }
  static test::TempDir* dir_;
};
test::TempDir* TrainTool::dir_ = nullptr;

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

}  // namespace

TEST_F(TrainTool, TrainsFromBagsAndIsResumableAfterSigint) {
  const ToolRun straight = runTool(smallRun("straight"));
  ASSERT_EQ(straight.exit_code, 0) << straight.output;
  EXPECT_NE(straight.output.find("decoding " + path("train.bag")), std::string::npos) << straight.output;
  for (const char* f : {"checkpoint.pt", "model.pt", "train_log.csv", "val_log.csv", "curves.png", "train_config.yaml"})
    EXPECT_TRUE(fs::exists(path("straight/") + f)) << f;
  EXPECT_NE(straight.output.find("validation after epoch 3 (2 frames, ground_truth)"), std::string::npos)
      << straight.output;

  // Ctrl-C during epoch 1: a checkpoint, exit 130; --resume continues with the same losses.
  const ToolRun broken = runTool(smallRun("broken"), "step 2/3 (2/9)");
  ASSERT_EQ(broken.exit_code, 130) << broken.output;
  EXPECT_NE(broken.output.find("stopped at step"), std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find("using the cache of " + path("train.bag")), std::string::npos)
      << "the second run reads the cache, not the bag: " << broken.output;
  const auto stopped = train::TrainingLog::readSteps(path("broken/train_log.csv"));
  ASSERT_LT(stopped.size(), 9u);
  const ToolRun resumed = runTool({"--resume", path("broken/checkpoint.pt"), "--threads", "1"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed from"), std::string::npos) << resumed.output;

  const auto a = train::TrainingLog::readSteps(path("straight/train_log.csv"));
  const auto b = train::TrainingLog::readSteps(path("broken/train_log.csv"));
  ASSERT_EQ(a.size(), 9u);
  ASSERT_EQ(b.size(), 9u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].step, b[i].step);
    EXPECT_NEAR(a[i].total, b[i].total, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(a[i].depth, b[i].depth, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(a[i].photometric, b[i].photometric, 1e-6) << "step " << a[i].step;
    EXPECT_NEAR(a[i].smooth, b[i].smooth, 1e-6) << "step " << a[i].step;
    EXPECT_EQ(a[i].learning_rate, b[i].learning_rate) << "step " << a[i].step;
  }
  EXPECT_DOUBLE_EQ(a[5].learning_rate, 1e-4);
  EXPECT_DOUBLE_EQ(a[6].learning_rate, 5e-5);

  // Resuming with another data order is refused, naming the key.
  const ToolRun changed = runTool({"--resume", path("broken/checkpoint.pt"), "--seed", "2"});
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(changed.output.find("seed: 1 -> 2"), std::string::npos) << changed.output;
}

TEST_F(TrainTool, CacheFollowsTheSettingsAndTheModesWork) {
  const ToolRun first = runTool(with(smallRun("range"), {"--max-steps", "1", "--max-range", "50"}));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const ToolRun again = runTool(with(smallRun("range"), {"--max-steps", "1", "--max-range", "50"}));
  EXPECT_NE(again.output.find("using the cache of " + path("train.bag")), std::string::npos) << again.output;
  const ToolRun other = runTool(with(smallRun("range"), {"--max-steps", "1", "--max-range", "40"}));
  EXPECT_NE(other.output.find("decoding " + path("train.bag")), std::string::npos)
      << "a projection setting changed: the bag is decoded again: " << other.output;

  // KEY=VALUE (a launch file's args) works like --KEY VALUE.
  const ToolRun sup = runTool({path("val.bag"), "gt_topic=" + std::string(names.depth_gt), "--model-config", path("tiny.yaml"),
                               "--batch-size", "2", "--crop-width", "256", "--crop-height", "64", "--max-steps", "1",
                               "--threads", "1", "--output-dir", path("sup")});
  ASSERT_EQ(sup.exit_code, 0) << sup.output;
  EXPECT_NE(sup.output.find("supervised on " + std::string(names.depth_gt)), std::string::npos) << sup.output;
  EXPECT_NE(sup.output.find("gamma 0.001"), std::string::npos) << sup.output;
  // Supervised val.bag (it has a ground truth) mixed with train.bag self-supervised (it has none).
  const ToolRun mix = runTool({path("val.bag"), "gt_topic=" + std::string(names.depth_gt), "--self-supervised-bags",
                               path("train.bag"), "--model-config", path("tiny.yaml"), "--batch-size", "2", "--crop-width",
                               "256", "--crop-height", "64", "--max-steps", "1", "--threads", "1", "--output-dir",
                               path("mix"), "--cache-dir", path("cache")});
  ASSERT_EQ(mix.exit_code, 0) << mix.output;
  EXPECT_NE(mix.output.find("mixed with self-supervised bags, 8 training samples"), std::string::npos) << mix.output;
  EXPECT_NE(mix.output.find("gamma 0.01;"), std::string::npos) << mix.output;
  const ToolRun limono = runTool(with(smallRun("limono"), {"--limono", "true", "--max-steps", "1"}));
  ASSERT_EQ(limono.exit_code, 0) << limono.output;
  EXPECT_NE(limono.output.find("LiMono"), std::string::npos) << limono.output;
  // A training bag without ground truth cannot train supervised.
  const ToolRun none = runTool(with(smallRun("nogt"), {"--gt-topic", names.depth_gt, "--max-steps", "1"}));
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.output.find("has a ground truth"), std::string::npos) << none.output;
}

TEST_F(TrainTool, BadBagsAndOptionsAreClearErrors) {
  const ToolRun topics = runTool(with(smallRun("bad1"), {"--lidar-input", "cloud", "--cloud-topic", "/velodyne_points"}));
  EXPECT_EQ(topics.exit_code, 1);
  EXPECT_NE(topics.output.find("topic /velodyne_points (sensor_msgs/PointCloud2) is absent"), std::string::npos)
      << topics.output;
  EXPECT_NE(topics.output.find(path("train.bag")), std::string::npos) << topics.output;

  writeUnsyncedBag(path("unsynced.bag"));
  const ToolRun unsynced = runTool({path("unsynced.bag"), "--max-interval", "0.01", "--output-dir", path("bad2")});
  EXPECT_EQ(unsynced.exit_code, 1);
  EXPECT_NE(unsynced.output.find("no synchronized frames"), std::string::npos) << unsynced.output;
  EXPECT_NE(unsynced.output.find(path("unsynced.bag")), std::string::npos) << unsynced.output;

  const ToolRun missing = runTool({path("nope.bag"), "--output-dir", path("bad3")});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("does not exist"), std::string::npos) << missing.output;

  // The distributed options, spelled as torch.distributed spells them.
  const ToolRun dist = runTool({"--print-config", "--world-size", "2", "--rank", "1", "--master-addr", "10.0.0.1",
                                "--master-port", "29777"});
  EXPECT_EQ(dist.exit_code, 0) << dist.output;
  for (const char* line : {"world_size: 2\n", "rank: 1\n", "master_addr: \"10.0.0.1\"\n", "master_port: 29777\n"})
    EXPECT_NE(dist.output.find(line), std::string::npos) << line << " in " << dist.output;

  // The YAML's own spelling of an option still works, with a one-line note; --help lists every key.
  const ToolRun old = runTool({"--print-config", "--max_steps", "3"});
  EXPECT_EQ(old.exit_code, 0) << old.output;
  EXPECT_NE(old.output.find("max_steps: 3\n"), std::string::npos) << old.output;
  EXPECT_NE(old.output.find("listereo_train: --max_steps is deprecated, use --max-steps\n"), std::string::npos) << old.output;
  const ToolRun help = runTool({"--help"});
  EXPECT_EQ(help.exit_code, 0) << help.output;
  for (const char* line : {"usage: listereo_train", "--resume [CHECKPOINT]", "--val-bags VALUE", "--epochs VALUE",
                           "(default: 12)", "--aug-stereo-difference VALUE", "--dist-timeout VALUE"})
    EXPECT_NE(help.output.find(line), std::string::npos) << line << " in " << help.output;

  const ToolRun option = runTool({path("train.bag"), "--epoch", "3"});
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_NE(option.output.find("unknown option --epoch"), std::string::npos) << option.output;

  const ToolRun few = runTool(with(smallRun("bad4"), {"--batch-size", "7"}));
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_NE(few.output.find("6 training samples are fewer than batch 7"), std::string::npos) << few.output;

  const ToolRun missing_resume = runTool({"--resume", path("train.bag.ckpt")});
  EXPECT_EQ(missing_resume.exit_code, 1);
  EXPECT_NE(missing_resume.output.find("does not exist"), std::string::npos) << missing_resume.output;
}

// A save that fails part-way (a file-size limit of half a checkpoint) is reported and training
// goes on; the final save, which nothing could replace, ends the run with the error; no
// temporary is left. A truncated checkpoint is refused on resume.
TEST_F(TrainTool, FailedSavesAreReportedAndCorruptCheckpointsRefused) {
  // A link planted at train_config.yaml is replaced (the policy for a target that is a link), its
  // target untouched (before, the configuration was written through it).
  fs::create_directories(path("saves"));
  std::ofstream(path("victim.txt")) << "precious";
  fs::create_symlink(path("victim.txt"), path("saves/train_config.yaml"));
  const ToolRun first = runTool(with(smallRun("saves"), {"--max-steps", "1"}));  // also fills the cache
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_EQ(readAll(path("victim.txt")), "precious");
  EXPECT_FALSE(fs::is_symlink(path("saves/train_config.yaml")));
  const std::string checkpoint = path("saves/checkpoint.pt");
  const auto size = fs::file_size(checkpoint);

  const ToolRun full = runTool(with(smallRun("full"), {"--max-steps", "3", "--checkpoint-every", "1"}), "", size / 2);
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_NE(full.output.find("checkpoint at step 1 FAILED: checkpoint not saved: cannot write " +
                             path("full/checkpoint.pt") + ": writing " + path("full/checkpoint.pt.tmp.")),
            std::string::npos)
      << full.output;
  EXPECT_NE(full.output.find("File too large; " + path("full/checkpoint.pt") + " is unchanged; training continues"),
            std::string::npos)
      << full.output;
  EXPECT_NE(full.output.find("checkpoint at step 2 FAILED"), std::string::npos) << full.output;
  EXPECT_NE(full.output.find("listereo_train: checkpoint not saved"), std::string::npos) << full.output;
  EXPECT_EQ(train::TrainingLog::readSteps(path("full/train_log.csv")).size(), 3u) << "training stopped at the failure";
  for (const auto& e : fs::directory_iterator(path("full")))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();

  // Resumed under the limit: every save fails, the run ends with exit 1, the checkpoint it resumed from
  // is intact and no temporary is left (before, SIGXFSZ killed it with a truncated checkpoint.pt.tmp.<pid>),
  // nor the one a killed run had left.
  const std::string saved = readAll(checkpoint);
  const pid_t dead = ::fork();  // a pid no process has: the temporary of a run killed with kill -9
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  std::ofstream(checkpoint + ".tmp." + std::to_string(dead)) << "truncated";
  const ToolRun limited = runTool({"--resume", checkpoint, "--max-steps", "3", "--checkpoint-every", "1"}, "", size / 2);
  EXPECT_EQ(limited.exit_code, 1) << limited.output;
  EXPECT_NE(limited.output.find("listereo_train: checkpoint not saved: cannot write " + checkpoint + ": writing " +
                                checkpoint + ".tmp."),
            std::string::npos)
      << limited.output;
  EXPECT_NE(limited.output.find("File too large"), std::string::npos) << limited.output;
  EXPECT_EQ(readAll(checkpoint), saved) << "the checkpoint resumed from was damaged";
  for (const auto& e : fs::directory_iterator(path("saves")))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();

  std::string bytes;
  {
    std::ifstream in(checkpoint, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(path("truncated.pt"), std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  const ToolRun corrupt_resume = runTool({"--resume", path("truncated.pt"), "--threads", "1"});
  EXPECT_EQ(corrupt_resume.exit_code, 1) << corrupt_resume.output;
  EXPECT_NE(corrupt_resume.output.find("checkpoint " + path("truncated.pt") + " is truncated or corrupt"),
            std::string::npos)
      << corrupt_resume.output;
}

// listereo_adapt on a bag: a weights-only file that says what was done, the starting file untouched and
// never the output; a save that fails part-way (a file-size limit below the file's size) leaves the
// previous adapted file intact and no temporary.
TEST_F(TrainTool, AdaptToolWritesAtomicallyAndNeverOverTheStartingWeights) {
  torch::manual_seed(5);
  net::LiStereoNet model(test::tinyModel());
  const std::string init = path("adapt_init.pt"), out = path("adapted.pt");
  net::saveWeights(init, model, {"tiny", 0, 0, "", "test"});
  const std::string init_bytes = readAll(init);
  const std::vector<std::string> run = {path("train.bag"), "--init", init, "--out", out, "--steps", "2",
                                        "--check-every", "1", "--set", "threads=1"};
  const ToolRun first = runTool(run, "", 0, LISTEREO_ADAPT_TOOL);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("adaptation: 2 steps in"), std::string::npos) << first.output;
  const net::CheckpointInfo info = net::readCheckpointInfo(out);
  EXPECT_FALSE(info.has_optimizer);
  EXPECT_EQ(info.metadata.data.rfind("adapted from adapt_init.pt on train.bag", 0), 0u) << info.metadata.data;
  EXPECT_EQ(readAll(init), init_bytes);

  const std::string adapted = readAll(out);
  const ToolRun limited = runTool(with(run, {"--steps", "1"}), "", adapted.size() / 2, LISTEREO_ADAPT_TOOL);
  EXPECT_EQ(limited.exit_code, 1) << limited.output;
  EXPECT_NE(limited.output.find("checkpoint not saved: cannot write " + out), std::string::npos) << limited.output;
  EXPECT_NE(limited.output.find(out + " is unchanged"), std::string::npos) << limited.output;
  EXPECT_EQ(readAll(out), adapted);
  for (const auto& e : fs::directory_iterator(path("")))
    EXPECT_EQ(e.path().filename().string().find("adapted.pt.tmp."), std::string::npos) << "left behind: " << e.path();

  const ToolRun same = runTool({path("train.bag"), "--init", init, "--out", init}, "", 0, LISTEREO_ADAPT_TOOL);
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_NE(same.output.find("would overwrite the starting weights"), std::string::npos) << same.output;
  EXPECT_EQ(readAll(init), init_bytes);
  const ToolRun help = runTool({"--help"}, "", 0, LISTEREO_ADAPT_TOOL);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("usage: listereo_adapt"), std::string::npos) << help.output;
}
