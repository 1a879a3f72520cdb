// Engine on the bundled real KITTI frame (with an untrained lite model: shapes, units, invariants; with the
// shipped model: the fast layout and bfloat16 against the reference forward).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/kitti_object_frame.h"
#include "listereo/net/engine.h"
#include "net_test_utils.h"

using namespace listereo;
using namespace listereo::net;

namespace {

using listereo::test::KittiFrame;
const KittiFrame& kittiFrame() { return listereo::test::kittiObjectFrame(); }

LiStereoNet liteModel() {
  torch::manual_seed(0);
  return LiStereoNet(net::test::shippedConfig("lite"));
}

}  // namespace

TEST(Engine, RealKittiFrameGivesMapsInUnits) {
  const KittiFrame& f = kittiFrame();
  ASSERT_EQ(f.left.size(), cv::Size(1242, 375));
  Engine engine(liteModel(), EngineOptions{"cpu", 2});
  EXPECT_EQ(engine.threads(), 2);
  EXPECT_EQ(torch::get_num_threads(), 2);
  EXPECT_TRUE(engine.device().is_cpu());
  EngineOutput out;
  engine.infer(f.left, f.right, f.sparse, f.camera, out);
  for (const cv::Mat* m : {&out.depth, &out.disparity, &out.confidence}) {
    EXPECT_EQ(m->size(), f.left.size());
    EXPECT_EQ(m->type(), CV_32FC1);
    EXPECT_TRUE(cv::checkRange(*m));
  }
  double lo, hi;
  cv::minMaxLoc(out.confidence, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  cv::minMaxLoc(out.depth, &lo, &hi);
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(hi, 100.0 + 1e-3);
  cv::minMaxLoc(out.disparity, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 192.0 + 1e-3);
  // depth = f*B / disparity wherever the d_max ceiling is not reached.
  const double fb = f.camera.focalBaseline();
  for (int r = 0; r < out.depth.rows; r += 37)
    for (int c = 0; c < out.depth.cols; c += 41) {
      const float d = out.disparity.at<float>(r, c);
      if (d > fb / 100.0) EXPECT_NEAR(out.depth.at<float>(r, c) * d, fb, 1e-3 * fb);
    }
}

TEST(Engine, ReusesItsBuffersAndMatchesTheModel) {
  const KittiFrame& f = kittiFrame();
  LiStereoNet model = liteModel();
  EngineOptions network_alone{"cpu", 1};
  network_alone.anchoring.enabled = false;
  network_alone.precision = "float32";  // against the float32 model (bfloat16: its own test below)
  Engine engine(model, network_alone);
  EngineOutput out;
  engine.infer(f.left, f.right, f.sparse, f.camera, out);
  const void* depth_data = out.depth.data;
  const void* conf_data = out.confidence.data;
  const cv::Mat first = out.disparity.clone();
  engine.infer(f.left, f.right, f.sparse, f.camera, out);
  EXPECT_EQ(out.depth.data, depth_data) << "the output Mats must be reused";
  EXPECT_EQ(out.confidence.data, conf_data);
  EXPECT_EQ(cv::norm(first, out.disparity, cv::NORM_INF), 0.0) << "same frame, same result";

  // The Engine's preprocessing equals the documented one: RGB in [-1, 1] and the inverted depth.
  cv::Mat sparse = f.sparse.clone();
  torch::Tensor inv = torch::from_blob(sparse.data, {1, 1, sparse.rows, sparse.cols}).clone();
  inv = torch::where(inv > 0, 100.0 - inv.clamp_max(100.0), torch::zeros_like(inv));
  auto toTensor = [](const cv::Mat& bgr) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return torch::from_blob(rgb.data, {rgb.rows, rgb.cols, 3}, torch::kUInt8).permute({2, 0, 1}).unsqueeze(0).to(torch::kFloat32) /
               127.5 - 1.0;
  };
  torch::NoGradGuard no_grad;
  const NetOutput direct = model->forward(toTensor(f.left), toTensor(f.right), inv, f.camera.focalBaseline());
  const torch::Tensor engine_disp = torch::from_blob(out.disparity.data, {1, 1, out.disparity.rows, out.disparity.cols});
  // Not bit-equal: the Engine runs NHWC with BatchNorm folded, and oneDNN sums in another order.
  EXPECT_TRUE(torch::allclose(direct.disparity, engine_disp, 0.0, 0.05))
      << "max difference " << (direct.disparity - engine_disp).abs().max().item<float>() << " px";
}

TEST(Engine, AnchoringMovesTheDepthTowardsTheLidarAndKeepsTheBuffers) {
  const KittiFrame& f = kittiFrame();
  LiStereoNet model = liteModel();
  EngineOptions network_alone{"cpu", 1};
  network_alone.anchoring.enabled = false;
  const EngineOutput raw = Engine(model, network_alone).infer(f.left, f.right, f.sparse, f.camera);
  Engine anchored_engine(model, EngineOptions{"cpu", 1});  // anchoring is on by default
  EngineOutput anchored;
  anchored_engine.infer(f.left, f.right, f.sparse, f.camera, anchored);
  const void* depth_data = anchored.depth.data;
  const void* disparity_data = anchored.disparity.data;
  anchored_engine.infer(f.left, f.right, f.sparse, f.camera, anchored);
  EXPECT_EQ(anchored.depth.data, depth_data) << "anchoring must write into the reused output Mats";
  EXPECT_EQ(anchored.disparity.data, disparity_data);
  // An untrained network is far off; anchored, it is much closer to the returns it was given.
  const cv::Mat lidar = f.sparse > 0;
  const double raw_error = cv::norm(raw.depth, f.sparse, cv::NORM_L1, lidar);
  const double anchored_error = cv::norm(anchored.depth, f.sparse, cv::NORM_L1, lidar);
  EXPECT_LT(anchored_error, 0.5 * raw_error);
  EXPECT_GT(anchored.timings.anchoring_ms, 0.0) << "the anchoring is timed (FusionStats::anchoring_ms)";
  EXPECT_EQ(raw.timings.anchoring_ms, 0.0) << "anchoring off: no anchoring time, although the frame has LiDAR";
  // No LiDAR input: nothing to anchor to, the network's output is returned as it is.
  const EngineOutput no_lidar = anchored_engine.infer(f.left, f.right, cv::Mat(), f.camera);
  const EngineOutput no_lidar_raw = Engine(model, network_alone).infer(f.left, f.right, cv::Mat(), f.camera);
  EXPECT_EQ(cv::norm(no_lidar.depth, no_lidar_raw.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(no_lidar.timings.anchoring_ms, 0.0);
}

// Each stage of infer is timed around itself: every one that ran took time, and together they take no
// longer than the call (FusionStats' per-stage fields; the network is no longer "the rest").
TEST(Engine, TimesEachStageOnItsOwn) {
  const KittiFrame& f = kittiFrame();
  Engine engine(liteModel(), EngineOptions{"cpu", 1});
  EngineOutput out;
  engine.infer(f.left, f.right, f.sparse, f.camera, out);  // warm-up: the buffers are allocated
  const auto t0 = std::chrono::steady_clock::now();
  engine.infer(f.left, f.right, f.sparse, f.camera, out);
  const double call_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const EngineTimings& t = out.timings;
  for (const double ms : {t.preprocessing_ms, t.network_ms, t.confidence_ms, t.output_ms, t.anchoring_ms})
    EXPECT_GT(ms, 0.0);
  EXPECT_LE(t.preprocessing_ms + t.network_ms + t.confidence_ms + t.output_ms + t.anchoring_ms, call_ms);
  // The forward pass is most of the call on this frame (the lite model: about 0.5 s on a core), the
  // conversions a small part of it.
  EXPECT_GT(t.network_ms, t.preprocessing_ms);
  EXPECT_GT(t.network_ms, t.output_ms);
}

TEST(Engine, LoadsACheckpointAndGivesTheSameMaps) {
  const KittiFrame& f = kittiFrame();
  LiStereoNet model = liteModel();
  const std::string path = testing::TempDir() + "/listereo_engine.pt";
  saveCheckpoint(path, model, CheckpointMetadata{"none (untrained)", 0, 0, "", "test"});
  Engine from_model(model, EngineOptions{"cpu", 2});
  Engine from_file(path, EngineOptions{"auto", 2});
  EXPECT_EQ(from_file.checkpoint().metadata.data, "none (untrained)");
  if (!torch::cuda::is_available()) EXPECT_TRUE(from_file.device().is_cpu());
  const EngineOutput a = from_model.infer(f.left, f.right, f.sparse, f.camera);
  const EngineOutput b = from_file.infer(f.left, f.right, f.sparse, f.camera);
  EXPECT_LE(cv::norm(a.depth, b.depth, cv::NORM_INF), 1e-4);
  std::remove(path.c_str());
}

TEST(Engine, OddSizesLiMonoAndNoLidar) {
  torch::manual_seed(0);
  ModelConfig c = net::test::shippedConfig("lite");
  c.stereo = false;
  Engine engine(LiStereoNet(c), EngineOptions{"cpu", 1});
  const cv::Mat left = kittiFrame().left(cv::Rect(3, 5, 301, 99)).clone();
  StereoCamera camera = kittiFrame().camera;
  camera.size = left.size();
  const EngineOutput out = engine.infer(left, cv::Mat(), cv::Mat(), camera);
  EXPECT_EQ(out.depth.size(), left.size());
  EXPECT_TRUE(cv::checkRange(out.depth));
}

TEST(Engine, RejectsBadInputsAndDevices) {
  const KittiFrame& f = kittiFrame();
  Engine engine(liteModel(), EngineOptions{"cpu", 1});
  cv::Mat gray;
  f.left.convertTo(gray, CV_32FC3);
  EXPECT_THROW(engine.infer(gray, f.right, f.sparse, f.camera), std::invalid_argument);
  EXPECT_THROW(engine.infer(f.left, f.right(cv::Rect(0, 0, 100, 100)), f.sparse, f.camera), std::invalid_argument);
  EXPECT_THROW(engine.infer(f.left, f.right, cv::Mat(10, 10, CV_32FC1), f.camera), std::invalid_argument);
  cv::Mat depth16;
  f.sparse.convertTo(depth16, CV_16UC1);
  EXPECT_THROW(engine.infer(f.left, f.right, depth16, f.camera), std::invalid_argument);
  StereoCamera no_baseline = f.camera;
  no_baseline.baseline = 0;
  EXPECT_THROW(engine.infer(f.left, f.right, f.sparse, no_baseline), std::invalid_argument);

  EXPECT_THROW(resolveDevice("gpu"), std::invalid_argument);
  EXPECT_TRUE(resolveDevice("cpu").is_cpu());
  if (torch::cuda::is_available()) {
    EXPECT_TRUE(resolveDevice("auto").is_cuda());
    EXPECT_TRUE(resolveDevice("cuda:0").is_cuda());
  } else {
    EXPECT_TRUE(resolveDevice("auto").is_cpu());
    EXPECT_THROW(resolveDevice("cuda"), std::invalid_argument);
  }
  EXPECT_THROW(Engine(liteModel(), EngineOptions{"cpu", -1}), std::invalid_argument);
  EXPECT_THROW(Engine("/nonexistent.pt"), CheckpointError);
}

namespace {

// |a - b| / b per pixel: its median and largest value.
std::pair<double, double> relativeDifference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat rel = cv::abs(a - b) / b;
  std::vector<float> v(rel.begin<float>(), rel.end<float>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const double median = v[v.size() / 2];
  return {median, *std::max_element(v.begin(), v.end())};
}

EngineOptions layout(const std::string& precision, bool channels_last, int threads = 2) {
  EngineOptions o{"cpu", threads};
  o.precision = precision;
  o.channels_last = channels_last;
  return o;
}

const std::string kShippedModel = std::string(LISTEREO_MODEL_DIR) + "/listereo_lite.pt";

}  // namespace

// The Engine's fast layout (NHWC, BatchNorm folded) against the reference forward (the network as trained:
// NCHW float32) with the shipped model on the real frame, anchored as the node runs it. Only the order
// of the sums differs: at most 0.01 % of the depth anywhere (measured 16 Dec: 7.6e-6). The confidence
// (the mass within +-1 bin of the soft argmax) jumps where the soft argmax crosses a bin's edge: 0.01.
// The shipped model is a weights-only file (no optimizer state) that keeps its training record, and
// writing it again with saveWeights gives bit-identical Engine maps (a 99x301 window of the real frame
// keeps it fast).
TEST(Engine, TheShippedModelIsAWeightsOnlyFile) {
  CheckpointInfo info;
  LiStereoNet shipped = loadModel(kShippedModel, &info);
  EXPECT_FALSE(info.has_optimizer) << "models/listereo_lite.pt must hold weights only";
  EXPECT_GT(info.metadata.steps, 0);
  EXPECT_NE(info.metadata.data.find("train_101.bag"), std::string::npos) << "what it was trained on is recorded";
  for (const char* real : {"kitti_object", "kitti_0023"})  // the bundled real bags (models/MODEL.md: none was used)
    EXPECT_EQ(info.metadata.data.find(real), std::string::npos) << real << " entered training";
  const std::string path = testing::TempDir() + "/listereo_weights_only.pt";
  saveWeights(path, shipped, info.metadata);
  const CheckpointInfo written = readCheckpointInfo(path);
  EXPECT_FALSE(written.has_optimizer);
  EXPECT_EQ(written.metadata.data, info.metadata.data);
  EXPECT_EQ(written.metadata.steps, info.metadata.steps);

  const cv::Rect window(400, 250, 301, 99);
  StereoCamera camera = kittiFrame().camera;
  camera.cx -= window.x;
  camera.cy -= window.y;
  camera.size = window.size();
  const cv::Mat left = kittiFrame().left(window).clone(), right = kittiFrame().right(window).clone(),
                sparse = kittiFrame().sparse(window).clone();
  Engine from_checkpoint(kShippedModel, layout("float32", false)), from_weights(path, layout("float32", false));
  const EngineOutput a = from_checkpoint.infer(left, right, sparse, camera);
  const EngineOutput b = from_weights.infer(left, right, sparse, camera);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.confidence, b.confidence, cv::NORM_INF), 0.0);
  std::remove(path.c_str());
}

TEST(Engine, ChannelsLastFoldedForwardMatchesTheReferenceOnTheRealFrame) {
  const KittiFrame& f = kittiFrame();
  Engine reference(kShippedModel, layout("float32", false));
  Engine fast(kShippedModel, layout("float32", true));
  EXPECT_FALSE(reference.channelsLast());
  EXPECT_TRUE(fast.channelsLast());
  const EngineOutput a = reference.infer(f.left, f.right, f.sparse, f.camera);
  const EngineOutput b = fast.infer(f.left, f.right, f.sparse, f.camera);
  const auto [median, largest] = relativeDifference(b.depth, a.depth);
  EXPECT_LE(largest, 1e-4) << "median " << median;
  EXPECT_LE(cv::norm(a.confidence, b.confidence, cv::NORM_INF), 0.01);
  std::cout << "[ measured ] NHWC folded vs NCHW reference, depth: median relative difference " << median
            << ", largest " << largest << "\n";
}

// bfloat16 layers (forced: emulated, and slow, where the CPU has no bf16), on a crop of the real frame to
// keep the test short; 189 x 509, not multiples of 8, so the network pads its bfloat16 inputs as it does
// KITTI's 375 rows (LibTorch's CPU replication pad has no bfloat16 kernel). The distribution and soft
// argmax stay float32; the layers' 8-bit mantissa moves the depth by a median 1 % and at most 8 % (measured
// 17 Dec with the fill fusion, whose weights blend candidates up to metres apart: 0.66 % and 5.1 % on vm2,
// 0.67 % and 5.1 % on vm3; 0.05 % and 1.75 % without it, 16 Dec).
TEST(Engine, Bfloat16ForwardStaysCloseToFloat32OnTheRealFrame) {
  const KittiFrame& f = kittiFrame();
  const cv::Rect crop(400, 375 - 189, 509, 189);
  const cv::Mat left = f.left(crop).clone(), right = f.right(crop).clone(), sparse = f.sparse(crop).clone();
  StereoCamera camera = f.camera;
  camera.size = crop.size();
  camera.cx -= crop.x;
  camera.cy -= crop.y;
  EngineOptions alone = layout("float32", false);
  alone.anchoring.enabled = false;  // the network's own error, not hidden by the anchoring
  Engine reference(kShippedModel, alone);
  alone.precision = "bfloat16";
  alone.channels_last = true;
  Engine bf16(kShippedModel, alone);
  EXPECT_EQ(bf16.precision(), Precision::bfloat16);
  const EngineOutput a = reference.infer(left, right, sparse, camera);
  const EngineOutput b = bf16.infer(left, right, sparse, camera);
  EXPECT_TRUE(cv::checkRange(b.depth));
  const auto [median, largest] = relativeDifference(b.depth, a.depth);
  EXPECT_LE(median, 0.01) << "largest " << largest;
  EXPECT_LE(largest, 0.08) << "median " << median;
  std::cout << "[ measured ] bfloat16 vs float32 reference, network alone, depth: median relative difference "
            << median << ", largest " << largest << "\n";
}

TEST(Engine, PrecisionIsResolvedAtRunTimeAndTheCallersModelIsLeftAsItIs) {
  EXPECT_EQ(resolvePrecision("float32", torch::kCPU), Precision::float32);
  EXPECT_EQ(resolvePrecision("bfloat16", torch::kCPU), Precision::bfloat16);
  EXPECT_EQ(resolvePrecision("auto", torch::kCPU) == Precision::bfloat16, cpuHasBfloat16());
  EXPECT_EQ(resolvePrecision("auto", torch::Device(torch::kCUDA)), Precision::float32);
  EXPECT_THROW(resolvePrecision("fp16", torch::kCPU), std::invalid_argument);
  EXPECT_THROW(Engine(liteModel(), layout("half", true)), std::invalid_argument);

  LiStereoNet model = liteModel();
  torch::manual_seed(7);
  const torch::Tensor expected = torch::rand({4});
  torch::manual_seed(7);
  Engine engine(model, layout("auto", true));
  EXPECT_TRUE(torch::equal(torch::rand({4}), expected)) << "building the Engine's copy must not draw from the RNG";
  EXPECT_TRUE(model->image_branch->stem->bn) << "the caller's module keeps its BatchNorm (the checkpoint's layout)";
  EXPECT_TRUE(model->image_branch->stem->conv->weight.is_contiguous());
  EXPECT_FALSE(engine.model()->image_branch->stem->bn);
  EXPECT_TRUE(engine.model()->image_branch->stem->conv->weight.is_contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_EQ(engine.model()->bins().scalar_type(), torch::kFloat32);
}

namespace {

LiStereoNet tinySeeded(int seed) {
  torch::manual_seed(seed);
  return LiStereoNet(net::test::tinyConfig());
}

struct TinyFrame {
  cv::Mat left, right, sparse;
  StereoCamera camera;
};

TinyFrame tinyFrame() {
  TinyFrame f;
  cv::RNG rng(7);
  f.left.create(32, 64, CV_8UC3);
  f.right.create(32, 64, CV_8UC3);
  rng.fill(f.left, cv::RNG::UNIFORM, 0, 255);
  rng.fill(f.right, cv::RNG::UNIFORM, 0, 255);
  f.sparse = cv::Mat::zeros(32, 64, CV_32FC1);
  for (int i = 0; i < 100; ++i) f.sparse.at<float>(rng.uniform(0, 32), rng.uniform(0, 64)) = rng.uniform(2.f, 40.f);
  f.camera.fx = f.camera.fy = 60;
  f.camera.cx = 32;
  f.camera.cy = 16;
  f.camera.baseline = 0.54;
  return f;
}

bool sameBits(const EngineOutput& a, const EngineOutput& b) {
  return cv::norm(a.depth, b.depth, cv::NORM_INF) == 0 && cv::norm(a.confidence, b.confidence, cv::NORM_INF) == 0;
}

}  // namespace

// Double buffered and not give the same bits on the same weights; a publish reaches the next frame, and
// only a double-buffered Engine takes one. In both precisions and layouts whatever this CPU resolves
// "auto" to (bfloat16 without folding once crashed in BatchNorm on a bf16 CPU).
TEST(Engine, DoubleBufferedGivesTheSameBitsAndPublishedWeightsReachTheNextFrame) {
  const TinyFrame f = tinyFrame();
  LiStereoNet a = tinySeeded(1), b = tinySeeded(2);
  for (const char* precision : {"float32", "bfloat16"}) {
    for (const bool channels_last : {true, false}) {
      SCOPED_TRACE(std::string(precision) + (channels_last ? ", NHWC folded" : ", NCHW"));
      EngineOptions options{"cpu", 1};
      options.precision = precision;
      options.channels_last = channels_last;
      Engine plain_a(a, options), plain_b(b, options);
      options.double_buffered = true;
      Engine buffered(a, options);
      const EngineOutput ref_a = plain_a.infer(f.left, f.right, f.sparse, f.camera);
      const EngineOutput ref_b = plain_b.infer(f.left, f.right, f.sparse, f.camera);
      ASSERT_FALSE(sameBits(ref_a, ref_b));
      EXPECT_TRUE(sameBits(buffered.infer(f.left, f.right, f.sparse, f.camera), ref_a));
      buffered.publish(b);
      EXPECT_EQ(buffered.weightsVersion(), 1u);
      EXPECT_TRUE(sameBits(buffered.infer(f.left, f.right, f.sparse, f.camera), ref_b));
      EXPECT_THROW(plain_a.publish(b), std::logic_error);
      EXPECT_EQ(plain_a.weightsVersion(), 0u);
    }
  }
}

// A thread publishing two weight sets in turn while frames run: every frame is one set's, bit for bit.
TEST(Engine, InferenceDuringPublishesNeverGivesAFrameOfMixedWeights) {
  const TinyFrame f = tinyFrame();
  LiStereoNet a = tinySeeded(1), b = tinySeeded(2);
  EngineOptions options{"cpu", 1};
  Engine plain_a(a, options), plain_b(b, options);
  const EngineOutput ref_a = plain_a.infer(f.left, f.right, f.sparse, f.camera);
  const EngineOutput ref_b = plain_b.infer(f.left, f.right, f.sparse, f.camera);
  options.double_buffered = true;
  Engine engine(a, options);
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    for (int i = 1; i <= 40; ++i) engine.publish(i % 2 ? b : a);
    done = true;
  });
  int frames = 0, mixed = 0, of_b = 0;
  EngineOutput out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((!done || frames < 10) && std::chrono::steady_clock::now() < deadline) {
    engine.infer(f.left, f.right, f.sparse, f.camera, out);
    const bool is_a = sameBits(out, ref_a), is_b = sameBits(out, ref_b);
    mixed += !is_a && !is_b;
    of_b += is_b;
    ++frames;
  }
  publisher.join();
  EXPECT_TRUE(done);
  EXPECT_EQ(mixed, 0) << "of " << frames << " frames";
  EXPECT_GT(of_b, 0) << "no frame ran on the published weights";
  EXPECT_EQ(engine.weightsVersion(), 40u);
}
