#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <csignal>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "listereo/net/checkpoint.h"
#include "listereo/util/write_signals.h"
#include "net_test_utils.h"

using namespace listereo::net;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) { return testing::TempDir() + "/listereo_ckpt_" + name; }

using test::tinyConfig;

torch::Tensor outputOf(LiStereoNet& net) {
  torch::NoGradGuard no_grad;
  net->eval();
  torch::manual_seed(42);
  const torch::Tensor l = torch::rand({1, 3, 40, 72}) * 2 - 1, r = torch::rand({1, 3, 40, 72}) * 2 - 1;
  const torch::Tensor s = (torch::rand({1, 1, 40, 72}) < 0.05).to(torch::kFloat32) * 30.0;
  return net->forward(l, r, s, 388.8).disparity;
}

// Trains a few steps so that BatchNorm statistics and Adam moments are not at their defaults.
void train(LiStereoNet& net, torch::optim::Adam& adam, int steps) {
  net->train();
  for (int i = 0; i < steps; ++i) {
    adam.zero_grad();
    const NetOutput o = net->forward(torch::rand({2, 3, 32, 64}), torch::rand({2, 3, 32, 64}),
                                     torch::zeros({2, 1, 32, 64}), 388.8);
    o.disparity.mean().backward();
    adam.step();
  }
}

// The tiny network with its Adam (lr 1e-3), from seed 0, after `steps` training steps.
struct TrainedNet {
  explicit TrainedNet(int steps)
      : net([] {
          torch::manual_seed(0);
          return LiStereoNet(tinyConfig());
        }()),
        adam(net->parameters(), torch::optim::AdamOptions(1e-3)) {
    train(net, adam, steps);
  }
  LiStereoNet net;
  torch::optim::Adam adam;
};

int temporariesOf(const std::string& path);

torch::Tensor largestParameter(LiStereoNet& net) {
  torch::Tensor largest;
  for (const auto& p : net->parameters())
    if (!largest.defined() || p.numel() > largest.numel()) largest = p;
  return largest;
}

void expectError(const std::function<void()>& f, const std::string& expected) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing '" << expected << "'";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

}  // namespace


TEST(Checkpoint, RoundTripGivesBitIdenticalOutputs) {
  torch::manual_seed(0);
  LiStereoNet net(tinyConfig());
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  train(net, adam, 2);
  const std::string path = tempPath("roundtrip.pt");
  CheckpointMetadata meta;
  meta.data = "synthetic";
  meta.steps = 2;
  meta.epoch = 1;
  meta.revision = "test-rev";
  saveCheckpoint(path, net, meta, &adam);
  EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(::getpid()))) << "temporary file left behind";

  CheckpointInfo info;
  LiStereoNet loaded = loadModel(path, &info);
  EXPECT_TRUE(torch::equal(outputOf(net), outputOf(loaded)));
  EXPECT_TRUE(info.config.differences(net->config()).empty());
  EXPECT_EQ(info.metadata.data, "synthetic");
  EXPECT_EQ(info.metadata.steps, 2);
  EXPECT_EQ(info.metadata.epoch, 1);
  EXPECT_EQ(info.metadata.revision, "test-rev");
  EXPECT_EQ(info.metadata.date.size(), 20u) << info.metadata.date;  // 2024-01-02T03:04:05Z
  EXPECT_TRUE(info.has_optimizer);
  EXPECT_EQ(readCheckpointInfo(path).metadata.steps, 2);
  std::remove(path.c_str());
}

// saveWeights: config, weights and BatchNorm statistics, no optimizer state anywhere in the archive;
// it loads for inference and as init_weights (loadCheckpoint without an optimizer), never for a resume.
TEST(Checkpoint, WeightsOnlyFileRoundTripsWithoutOptimizerState) {
  TrainedNet trained(2);
  const std::string checkpoint = tempPath("with_adam.pt"), weights = tempPath("weights_only.pt");
  CheckpointMetadata meta;
  meta.data = "adapted";
  meta.steps = 2;
  saveCheckpoint(checkpoint, trained.net, meta, &trained.adam);
  saveWeights(weights, trained.net, meta);
  EXPECT_EQ(temporariesOf(weights), 0);

  torch::serialize::InputArchive archive;
  archive.load_from(weights);
  torch::Tensor bytes;
  EXPECT_FALSE(archive.try_read("optimizer_state", bytes));
  c10::IValue v;
  EXPECT_FALSE(archive.try_read("optimizer_digest", v));
  EXPECT_LT(fs::file_size(weights), fs::file_size(checkpoint));

  CheckpointInfo info;
  LiStereoNet loaded = loadModel(weights, &info);
  EXPECT_FALSE(info.has_optimizer);
  EXPECT_EQ(info.metadata.data, "adapted");
  EXPECT_EQ(info.metadata.steps, 2);
  EXPECT_TRUE(torch::equal(outputOf(trained.net), outputOf(loaded)));
  for (const auto& b : loaded->named_buffers())  // BatchNorm's running statistics came along
    EXPECT_TRUE(torch::equal(b.value(), trained.net->named_buffers()[b.key()])) << b.key();

  LiStereoNet fine_tuned(tinyConfig());
  EXPECT_NO_THROW(loadCheckpoint(weights, fine_tuned));
  EXPECT_TRUE(torch::equal(outputOf(fine_tuned), outputOf(loaded)));
  torch::optim::Adam adam(fine_tuned->parameters());
  expectError([&] { loadCheckpoint(weights, fine_tuned, &adam); }, "no optimizer state");
  for (const auto& p : {checkpoint, weights}) std::remove(p.c_str());
}

TEST(Checkpoint, OptimizerStateResumesTheSameTrajectory) {
  TrainedNet trained(2);
  LiStereoNet& net = trained.net;
  torch::optim::Adam& adam = trained.adam;
  const std::string path = tempPath("resume.pt");
  saveCheckpoint(path, net, {}, &adam);

  torch::manual_seed(7);
  train(net, adam, 1);  // continue in place

  torch::manual_seed(123);
  LiStereoNet resumed(tinyConfig());
  torch::optim::Adam adam2(resumed->parameters(), torch::optim::AdamOptions(1e-3));
  loadCheckpoint(path, resumed, &adam2);
  torch::manual_seed(7);
  train(resumed, adam2, 1);  // the same step after loading
  EXPECT_TRUE(torch::equal(outputOf(net), outputOf(resumed)));
  std::remove(path.c_str());
}

TEST(Checkpoint, BadFilesRaiseErrorsThatSayWhich) {
  torch::manual_seed(0);
  LiStereoNet net(tinyConfig());
  const std::string good = tempPath("good.pt");
  saveCheckpoint(good, net, {});
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 10000u);
  auto write = [](const std::string& path, const std::string& content) {
    std::ofstream(path, std::ios::binary) << content;
  };

  expectError([] { loadModel("/nonexistent/model.pt"); }, "does not exist");

  const std::string truncated = tempPath("truncated.pt");
  write(truncated, bytes.substr(0, bytes.size() / 2));
  expectError([&] { loadModel(truncated); }, "truncated or corrupt");

  const std::string garbage = tempPath("garbage.pt");
  write(garbage, std::string(5000, 'x'));
  expectError([&] { loadModel(garbage); }, "truncated or corrupt");

  // One flipped byte inside the weights: found by the raw bytes of the largest parameter, which the
  // archive stores as they are in memory.
  const torch::Tensor largest = largestParameter(net);
  const std::string record(static_cast<const char*>(largest.contiguous().data_ptr()), 64);
  const std::size_t at = bytes.find(record);
  ASSERT_NE(at, std::string::npos);
  const std::string flipped = tempPath("flipped.pt");
  std::string f = bytes;
  f[at + 9] = static_cast<char>(f[at + 9] ^ 0x40);
  write(flipped, f);
  expectError([&] { loadModel(flipped); }, "do not match their stored digest");

  const std::string foreign = tempPath("foreign.pt");
  torch::save(torch::ones({3}), foreign);
  expectError([&] { loadModel(foreign); }, "not a listereo checkpoint");

  ModelConfig other = tinyConfig();
  other.disparity_bins = 25;
  LiStereoNet different(other);
  expectError([&] { loadCheckpoint(good, different); }, "disparity_bins=25 vs 49");

  expectError([&] {
    torch::optim::Adam adam(net->parameters());
    loadCheckpoint(good, net, &adam);
  }, "no optimizer state");

  for (const auto& p : {good, truncated, garbage, flipped, foreign}) std::remove(p.c_str());
}

TEST(Checkpoint, OverwritingReplacesTheFileWhole) {
  torch::manual_seed(0);
  const std::string path = tempPath("overwrite.pt");
  LiStereoNet a(tinyConfig());
  saveCheckpoint(path, a, {});
  ModelConfig c = tinyConfig();
  c.stereo = false;
  LiStereoNet b(c);
  CheckpointMetadata m;
  m.steps = 5;
  saveCheckpoint(path, b, m);
  const CheckpointInfo info = readCheckpointInfo(path);
  EXPECT_FALSE(info.config.stereo);
  EXPECT_EQ(info.metadata.steps, 5);
  expectError([&] { saveCheckpoint("/nonexistent/dir/model.pt", a, {}); }, "cannot create /nonexistent/dir/model.pt.tmp.");
  std::remove(path.c_str());
}

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& path, const std::string& content) { std::ofstream(path, std::ios::binary) << content; }

// Files in the folder of `path` whose name starts with its name + ".tmp.".
int temporariesOf(const std::string& path) {
  const std::string prefix = fs::path(path).filename().string() + ".tmp.";
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    n += e.path().filename().string().rfind(prefix, 0) == 0;
  return n;
}

// In a death test's child: saves under a file-size limit and exits 0 after a CheckpointError that left
// no temporary (its message on stderr), 2 when one is left, 1 when the save succeeded.
[[noreturn]] void saveUnderFileSizeLimit(const std::string& path, LiStereoNet& net, const CheckpointMetadata& meta,
                                         const torch::optim::Adam& adam, rlim_t limit) {
  listereo::util::ignoreWriteSignals();  // as every tool and the nodelet: a write past the limit fails with EFBIG
  const rlimit lim{limit, limit};
  ::setrlimit(RLIMIT_FSIZE, &lim);
  try {
    saveCheckpoint(path, net, meta, &adam);
  } catch (const CheckpointError& e) {
    std::cerr << e.what() << "\n";
    std::exit(temporariesOf(path) == 0 ? 0 : 2);
  }
  std::exit(1);
}

}  // namespace

// A write that fails part-way (here a file-size limit: EFBIG from the second write; a full disk
// gives ENOSPC the same way) is a CheckpointError, the temporary is gone, the old file intact.
TEST(Checkpoint, AWriteFailingMidStreamKeepsThePreviousCheckpoint) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the child re-executes this test: no fork of torch's threads
  TrainedNet trained(1);
  LiStereoNet& net = trained.net;
  torch::optim::Adam& adam = trained.adam;
  const std::string path = tempPath("limited.pt");
  CheckpointMetadata first;
  first.steps = 1;
  saveCheckpoint(path, net, first, &adam);
  const std::string before = readAll(path);
  train(net, adam, 1);
  CheckpointMetadata second;
  second.steps = 2;
  EXPECT_EXIT(saveUnderFileSizeLimit(path, net, second, adam, before.size() / 2),
      ::testing::ExitedWithCode(0),
      "checkpoint not saved: cannot write .*limited\\.pt: writing .*limited\\.pt\\.tmp\\.[0-9]+ failed after "
      "[0-9]+ of [0-9]+ bytes: File too large; .*limited\\.pt is unchanged");
  EXPECT_EQ(temporariesOf(path), 0);
  LiStereoNet resumed(tinyConfig());
  torch::optim::Adam adam2(resumed->parameters(), torch::optim::AdamOptions(1e-3));
  EXPECT_EQ(loadCheckpoint(path, resumed, &adam2).metadata.steps, 1) << "the previous checkpoint was damaged";
  std::remove(path.c_str());
}

// The digest covers the optimizer state: one flipped byte in an Adam moment is refused on resume
// (the run would silently diverge otherwise), while the weights still load for inference.
TEST(Checkpoint, CorruptedOptimizerStateIsRefusedOnResume) {
  TrainedNet trained(2);
  const std::string path = tempPath("optimizer.pt");
  saveCheckpoint(path, trained.net, {}, &trained.adam);
  const torch::Tensor largest = largestParameter(trained.net);
  const auto& state = static_cast<const torch::optim::AdamParamState&>(
      *trained.adam.state().at(c10::guts::to_string(largest.unsafeGetTensorImpl())));
  const torch::Tensor moment = state.exp_avg_sq().contiguous();
  std::string bytes = readAll(path);
  const std::size_t at = bytes.find(std::string(static_cast<const char*>(moment.data_ptr()), 64));
  ASSERT_NE(at, std::string::npos) << "the Adam moment is not stored as raw bytes";
  bytes[at + 13] = static_cast<char>(bytes[at + 13] ^ 0x08);
  const std::string flipped = tempPath("optimizer_flipped.pt");
  writeAll(flipped, bytes);

  LiStereoNet resumed(tinyConfig());
  torch::optim::Adam adam2(resumed->parameters(), torch::optim::AdamOptions(1e-3));
  expectError([&] { loadCheckpoint(flipped, resumed, &adam2); },
              "is corrupt: its optimizer state does not match its stored digest; resuming from it would not continue "
              "the same run");
  EXPECT_NO_THROW(loadModel(flipped));
  EXPECT_NO_THROW(loadCheckpoint(path, resumed, &adam2));
  for (const auto& p : {path, flipped}) std::remove(p.c_str());
}

// ... and the metadata resume reads (steps, epoch, training state): an edited step count is refused.
TEST(Checkpoint, EditedMetadataIsRefused) {
  torch::manual_seed(0);
  LiStereoNet net(tinyConfig());
  CheckpointMetadata meta;
  meta.data = "training state: samples 123456";
  const std::string path = tempPath("metadata.pt");
  saveCheckpoint(path, net, meta);
  std::string bytes = readAll(path);
  const std::size_t at = bytes.find("samples 123456");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 13] = '7';
  const std::string edited = tempPath("metadata_edited.pt");
  writeAll(edited, bytes);
  ASSERT_EQ(readCheckpointInfo(edited).metadata.data, "training state: samples 123457");
  expectError([&] { loadModel(edited); }, "is corrupt: its weights or metadata do not match their stored digest");
  for (const auto& p : {path, edited}) std::remove(p.c_str());
}

// Format 1 as it was written before format 2 (the shipped model until 16 Dec 2026): a digest over the
// weights' names and bytes only (64-bit FNV-1a, written out here independently of checkpoint.cpp),
// optimizer state as a nested archive. Such files keep loading, and a changed weight is still refused.
uint64_t formatOneDigest(const torch::nn::Module& m) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;
  };
  auto add = [&mix](const std::string& name, const torch::Tensor& t) {
    mix(name.data(), name.size());
    const torch::Tensor c = t.detach().contiguous();
    mix(c.data_ptr(), c.numel() * c.element_size());
  };
  for (const auto& p : m.named_parameters()) add(p.key(), p.value());
  for (const auto& b : m.named_buffers()) add(b.key(), b.value());
  return h;
}

std::string writeFormatOne(const std::string& name, LiStereoNet& net, uint64_t digest) {
  torch::serialize::OutputArchive a;
  a.write("format", c10::IValue(std::string("listereo-checkpoint")));
  a.write("format_version", c10::IValue(int64_t{1}));
  a.write("config", c10::IValue(net->config().toYaml()));
  for (const char* key : {"meta_data", "meta_date", "meta_revision"}) a.write(key, c10::IValue(std::string("v1")));
  a.write("meta_steps", c10::IValue(int64_t{7}));
  a.write("meta_epoch", c10::IValue(int64_t{1}));
  a.write("has_optimizer", c10::IValue(int64_t{0}));
  a.write("content_digest", c10::IValue(static_cast<int64_t>(digest)));
  torch::serialize::OutputArchive weights;
  net->save(weights);
  a.write("model", weights);
  const std::string path = tempPath(name);
  a.save_to(path);
  return path;
}

TEST(Checkpoint, FormatOneFilesStillLoad) {
  TrainedNet trained(2);
  const std::string path = writeFormatOne("format1.pt", trained.net, formatOneDigest(*trained.net));
  CheckpointInfo info;
  LiStereoNet loaded = loadModel(path, &info);
  EXPECT_EQ(info.metadata.steps, 7);
  EXPECT_FALSE(info.has_optimizer);
  EXPECT_TRUE(torch::equal(outputOf(trained.net), outputOf(loaded)));

  const std::string wrong = writeFormatOne("format1_wrong.pt", trained.net, formatOneDigest(*trained.net) ^ 1);
  expectError([&] { loadModel(wrong); }, "is corrupt: its weights do not match their stored digest");
  for (const auto& p : {path, wrong}) std::remove(p.c_str());
}
