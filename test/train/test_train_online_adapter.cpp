// The online adapter (train/online_adapter.h) on tiny synthetic planes: its guard reverts a forced
// divergence and publishes the starting weights, its queue drops rather than blocks, it saves
// atomically (never to the model file; a failed save keeps the previous file) and leaves the
// process-wide thread count as it was.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>
#include <unistd.h>

#include "listereo/net/checkpoint.h"
#include "listereo/net/inference_copy.h"
#include "listereo/train/online_adapter.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/write_signals.h"
#include "train_test_util.h"
#include "weights_test_util.h"

using namespace listereo;
using namespace listereo::train;
using listereo::test::readAll;

namespace {

net::LiStereoNet tinyNet() {
  torch::manual_seed(3);
  return net::LiStereoNet(test::tinyModel());
}

data::TrainingSample plane(int i) { return test::planeSample(i, 8.0 + (i * 5) % 13, false); }

OnlineAdaptationOptions quick(double lr) {
  OnlineAdaptationOptions o;
  o.adaptation.train.learning_rate = lr;
  o.adaptation.train.threads = 0;
  o.adaptation.train.precision = "float32";
  o.period = 1;
  o.threads = 1;
  o.queue_size = 4;
  o.publish_every = 1;
  o.save_period_s = 0;
  return o;
}

// Polls `adapter` until `done(state)` or 60 s.
template <typename Pred>
OnlineAdapterState waitFor(const OnlineAdapter& adapter, Pred done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  OnlineAdapterState s = adapter.state();
  while (!done(s) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    s = adapter.state();
  }
  return s;
}

bool sameWeights(const net::LiStereoNet& a, const net::LiStereoNet& b) {
  return test::sameWeights(test::weightsOf(a), test::weightsOf(b));
}

}  // namespace

// A learning rate of 1e3 blows the weights up at the first step: the guard (L1 on the frame's own
// returns against the starting weights') reverts, says why and hands inference the starting weights.
TEST(OnlineAdapter, ForcedDivergenceRevertsAndPublishesTheStartingWeights) {
  net::LiStereoNet start = tinyNet();
  net::LiStereoNet reference = net::inferenceCopy(start, {false, net::Precision::float32});
  std::mutex m;
  std::vector<net::LiStereoNet> published;
  std::vector<std::string> log;
  OnlineAdapter adapter(
      start, quick(1e3),
      [&](const net::LiStereoNet& w) {
        std::lock_guard<std::mutex> lock(m);
        published.push_back(net::inferenceCopy(w, {false, net::Precision::float32}));
      },
      [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(m);
        log.push_back(line);
      });
  ASSERT_TRUE(adapter.offer(plane(0)));
  const OnlineAdapterState s = waitFor(adapter, [](const OnlineAdapterState& s) { return s.reverts > 0; });
  adapter.stop();
  EXPECT_EQ(s.steps, 1);
  ASSERT_EQ(s.reverts, 1);
  EXPECT_NE(s.last_revert.find("diverged at step 1"), std::string::npos) << s.last_revert;
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(published.size(), 1u) << "only the starting weights: the diverged ones never reach inference";
  EXPECT_TRUE(sameWeights(published.back(), reference));
  ASSERT_FALSE(log.empty());
  EXPECT_NE(log.back().find("reverted to the starting weights"), std::string::npos) << log.back();
  EXPECT_TRUE(sameWeights(start, reference)) << "the caller's network changed";
}

// While the adapter is busy (here: held in its publish), offer() returns at once; every period-th frame
// is taken, and those beyond the queue's size are dropped and counted.
TEST(OnlineAdapter, AFullQueueDropsFramesAndNeverBlocks) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  OnlineAdaptationOptions o = quick(1e-3);
  o.period = 2;
  o.queue_size = 2;
  OnlineAdapter adapter(tinyNet(), o, [&](const net::LiStereoNet&) { released.wait(); }, {});
  EXPECT_FALSE(adapter.offer(plane(0)));  // frame 1 of 2
  data::TrainingSample no_lidar = plane(1);
  no_lidar.sparse.setTo(0);
  EXPECT_FALSE(adapter.offer(no_lidar)) << "a frame without returns: the guard could not judge its step";
  EXPECT_EQ(adapter.state().without_lidar, 1);
  EXPECT_FALSE(adapter.offer(plane(0)));
  EXPECT_TRUE(adapter.offer(plane(1)));
  waitFor(adapter, [](const OnlineAdapterState& s) { return s.steps == 1; });  // now held in its publish
  const auto t0 = std::chrono::steady_clock::now();
  int queued = 0;
  for (int i = 2; i < 10; ++i) queued += adapter.offer(plane(i));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const OnlineAdapterState s = adapter.state();
  release.set_value();
  adapter.stop();
  EXPECT_EQ(queued, 2);
  EXPECT_EQ(s.offered, 12);
  EXPECT_EQ(s.dropped, 2);
  EXPECT_EQ(s.steps, 1);
  EXPECT_LT(ms, 1000) << "offer() waited for the adapter";
}

// The adapted file is written at stop() with its metadata; it may not be the model file; a save that
// fails part-way (a file-size limit: EFBIG, as a full disk gives ENOSPC) keeps the previous file whole.
TEST(OnlineAdapter, SavesAtStopNeverOverTheModelAndAFailedSaveKeepsThePreviousFile) {
  test::TempDir dir("online_adapter");
  const std::string model = dir / "model.pt", out = dir / "adapted.pt";
  net::LiStereoNet start = tinyNet();
  net::saveWeights(model, start, {"tiny planes", 7, 1, "", "test"});
  OnlineAdaptationOptions o = quick(1e-3);
  o.model_path = model;
  o.output = model;
  EXPECT_THROW(OnlineAdapter(start, o, {}, {}), std::invalid_argument);
  o.output = out;
  o.metadata.data = "tiny planes";
  {
    OnlineAdapter adapter(start, o, {}, {});
    adapter.offer(plane(0));
    adapter.offer(plane(1));
    waitFor(adapter, [](const OnlineAdapterState& s) { return s.steps == 2; });
    adapter.stop();
    EXPECT_EQ(adapter.state().saves, 1) << adapter.state().last_error;
  }
  const net::CheckpointInfo info = net::readCheckpointInfo(out);
  EXPECT_EQ(info.metadata.data.rfind("adapted online: 2 steps, 0 reverts", 0), 0u) << info.metadata.data;
  EXPECT_NE(info.metadata.data.find("\ntiny planes"), std::string::npos);
  const std::string before = readAll(out);

  OnlineAdapter adapter(start, o, {}, {});
  adapter.offer(plane(2));
  waitFor(adapter, [](const OnlineAdapterState& s) { return s.steps == 1; });
  util::ignoreWriteSignals();  // as the nodelet does when it is loaded: a write past the limit is EFBIG, not SIGXFSZ
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  const rlimit limited{before.size() / 2, old.rlim_max};
  ::setrlimit(RLIMIT_FSIZE, &limited);
  adapter.stop();
  ::setrlimit(RLIMIT_FSIZE, &old);
  const OnlineAdapterState s = adapter.state();
  EXPECT_EQ(s.saves, 0);
  EXPECT_NE(s.last_error.find("not saved"), std::string::npos) << s.last_error;
  EXPECT_EQ(readAll(out), before) << "the previous adapted file was damaged";
  int temporaries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path))
    temporaries += e.path().filename().string().rfind("adapted.pt.tmp", 0) == 0;
  EXPECT_EQ(temporaries, 0);
}

// An output that cannot be written is refused when the adapter starts (the nodelet's FATAL at start-up),
// not at the first save minutes later: a missing folder, a read-only one (root ignores mode bits, so
// there sysfs, which refuses new files to root too), a folder that is a file.
TEST(OnlineAdapter, AnUnwritableOutputIsRefusedAtStartUp) {
  test::TempDir dir("online_adapter_unwritable");
  { std::ofstream(dir / "file") << ""; }
  std::string read_only = "/sys";
  if (::geteuid() != 0) {
    read_only = dir / "ro";
    std::filesystem::create_directories(read_only);
    std::filesystem::permissions(read_only, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  }
  for (const auto& [output, why] : {std::pair{dir / "missing/adapted.pt", std::string(": No such file or directory")},
                                    std::pair{read_only + "/adapted.pt", std::string("cannot create ")},
                                    std::pair{dir / "file/adapted.pt", std::string(" is not a folder")}}) {
    OnlineAdaptationOptions o = quick(1e-3);
    o.output = output;
    try {
      OnlineAdapter adapter(tinyNet(), o, {}, {});
      ADD_FAILURE() << "accepted " << output;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("online adaptation: the output " + output + " cannot be written"), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << msg;
    }
  }
  OnlineAdaptationOptions o = quick(1e-3);
  o.output = dir / "adapted.pt";
  { OnlineAdapter adapter(tinyNet(), o, {}, {}); }
  EXPECT_FALSE(std::filesystem::exists(dir / "adapted.pt")) << "the probe leaves nothing behind";
  EXPECT_FALSE(std::filesystem::exists(util::temporaryPathOf(dir / "adapted.pt")));
}

// The adapter thread's intra-op count is its own: the process-wide count (the Engine's) is put back.
TEST(OnlineAdapter, LeavesTheProcessWideThreadCountAsItWas) {
  torch::set_num_threads(2);
  OnlineAdaptationOptions o = quick(1e-3);
  o.threads = 1;
  OnlineAdapter adapter(tinyNet(), o, {}, {});
  EXPECT_EQ(torch::get_num_threads(), 2);
  int fresh_thread = 0;
  std::thread([&] { fresh_thread = torch::get_num_threads(); }).join();
  EXPECT_EQ(fresh_thread, 2) << "a thread that starts later (a ROS callback) gets the adapter's count";
  EXPECT_THROW(OnlineAdapter(tinyNet(), [] { auto b = quick(1e-3); b.period = 0; return b; }(), {}, {}),
               std::invalid_argument);
}
