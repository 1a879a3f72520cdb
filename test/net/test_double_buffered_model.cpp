// DoubleBufferedModel: a thread hammering inference while another publishes weights never sees a copy
// with weights of two versions, and only the publisher ever waits.
#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "listereo/net/double_buffered_model.h"
#include "net_test_utils.h"

using namespace listereo::net;

namespace {

using test::tinyConfig;

LiStereoNet seeded(int seed) {
  torch::manual_seed(seed);
  return LiStereoNet(tinyConfig());
}

// Whether every parameter and buffer of `m` equals those of `ref`.
bool sameAs(LiStereoNet& m, LiStereoNet& ref) {
  const auto a = m->parameters(), b = ref->parameters();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!torch::equal(a[i], b[i])) return false;
  const auto c = m->buffers(), d = ref->buffers();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (!torch::equal(c[i], d[i])) return false;
  return true;
}

const InferenceLayout kLayout{true, Precision::float32};  // the Engine's default: BatchNorm folded, NHWC

}  // namespace

// The publisher alternates two weight sets (version odd = B, even = A) as fast as it can; the inference
// thread holds each lease over a forward pass and checks the copy before and after it.
TEST(DoubleBufferedModel, InferenceDuringSwapsNeverSeesMixedWeights) {
  LiStereoNet a = seeded(1), b = seeded(2);
  LiStereoNet ref_a = inferenceCopy(a, kLayout), ref_b = inferenceCopy(b, kLayout);
  ASSERT_FALSE(sameAs(ref_a, ref_b));
  DoubleBufferedModel buffers(a, kLayout);
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    for (int i = 1; i <= 80; ++i) buffers.publish(i % 2 ? b : a);
    done = true;
  });
  torch::NoGradGuard no_grad;
  const torch::Tensor l = torch::rand({1, 3, 32, 64}) * 2 - 1, r = torch::rand({1, 3, 32, 64}) * 2 - 1;
  const torch::Tensor s = torch::zeros({1, 1, 32, 64});
  int frames = 0, mixed = 0, wrong_version = 0;
  std::uint64_t first_version = 0, last_version = 0;
  // A publisher stuck on a copy that inference keeps using ends the loop at the deadline, not the test run.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((!done || frames < 20) && std::chrono::steady_clock::now() < deadline) {
    const DoubleBufferedModel::Lease lease = buffers.acquire();
    LiStereoNet& m = lease.model();
    LiStereoNet& expected = lease.version() % 2 ? ref_b : ref_a;
    const bool before = sameAs(m, expected);
    m->forward(l, r, s, 388.8);
    const bool after = sameAs(m, expected);
    mixed += !(before && after);
    wrong_version += !before && (lease.version() % 2 ? sameAs(m, ref_a) : sameAs(m, ref_b));
    if (frames++ == 0) first_version = lease.version();
    last_version = lease.version();
  }
  EXPECT_TRUE(done) << "the publisher did not finish while inference ran";
  publisher.join();
  EXPECT_EQ(mixed, 0) << "of " << frames << " frames";
  EXPECT_EQ(wrong_version, 0);
  EXPECT_EQ(buffers.version(), 80u);
  EXPECT_GT(last_version, first_version) << "no swap happened while inference ran";
  EXPECT_EQ(buffers.acquire().version(), 80u);
}

// A frame still running on the back copy holds up the publisher that wants to write it, never inference:
// acquire() meanwhile returns the front copy at once.
TEST(DoubleBufferedModel, OnlyThePublisherWaitsForAFrameOnTheBackCopy) {
  LiStereoNet a = seeded(1), b = seeded(2);
  DoubleBufferedModel buffers(a, kLayout);
  auto old_frame = std::make_unique<DoubleBufferedModel::Lease>(buffers.acquire());  // on copy 0, version 0
  buffers.publish(b);  // writes copy 1: nobody holds it
  EXPECT_EQ(buffers.acquire().version(), 1u);
  auto second = std::async(std::launch::async, [&] { buffers.publish(a); });  // needs copy 0
  EXPECT_EQ(second.wait_for(std::chrono::milliseconds(100)), std::future_status::timeout)
      << "the publisher overwrote a copy a frame was running on";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(buffers.acquire().version(), 1u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(50));
  LiStereoNet ref_a = inferenceCopy(a, kLayout);
  EXPECT_TRUE(sameAs(old_frame->model(), ref_a));
  old_frame.reset();  // the frame ends
  EXPECT_EQ(second.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  EXPECT_EQ(buffers.acquire().version(), 2u);
}
