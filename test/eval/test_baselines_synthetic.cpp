// The baselines on a synthetic street with ground truth: a sanity check that catches a broken
// baseline. Nearest-neighbour fill of the sparse input is the floor a LiDAR completion must reach.
#include <gtest/gtest.h>

#include <cmath>

#include "listereo/core/metrics.h"
#include "listereo/eval/evaluator.h"
#include "common/synthetic_street.h"
#include "listereo/sim/generator.h"

using namespace listereo;
using namespace listereo::eval;

namespace {

const sim::Generator& street() { return test::syntheticStreet(11, 2).generator; }

const sim::SimFrame& frame(int i) { return test::syntheticStreet(11, 2).frames.at(i); }

// A method and the floor, both scored on the ground-truth pixels the method predicts: misses
// are by design for some (SGBM's occlusions, IP-Basic without extrapolation above the scan).
struct OwnPixels {
  DepthMetrics method, floor;
  double coverage = 0;
};

OwnPixels onOwnPixels(const std::string& name, int i) {
  const sim::SimFrame& f = frame(i);
  const MethodInput in{f.frame.left, f.frame.right, f.frame.depth_sparse, street().rig().camera};
  const cv::Mat pred = makeBaseline(name)->complete(in), nearest = makeBaseline("nearest")->complete(in);
  cv::Mat gt = f.frame.depth_gt.clone();
  gt.setTo(0, ~(pred > 0));
  return {computeDepthMetrics(pred, gt), computeDepthMetrics(nearest, gt),
          computeDepthMetrics(pred, f.frame.depth_gt).coverage};
}

}  // namespace

TEST(SyntheticBaselines, EveryErrorIsFiniteAndScoredOnTheGroundTruth) {
  std::vector<std::unique_ptr<DepthMethod>> methods;
  for (const auto& n : baselineNames()) methods.push_back(makeBaseline(n));
  Evaluator ev(std::move(methods), {});
  for (int i = 0; i < 2; ++i) ev.addFrame(frame(i).frame, street().rig());
  EXPECT_EQ(ev.protocols(), std::vector<Protocol>{Protocol::GroundTruth});
  ASSERT_EQ(ev.summary().size(), baselineNames().size());
  for (const auto& m : ev.summary()) {
    EXPECT_EQ(m.frames, 2u) << m.method;
    EXPECT_TRUE(std::isfinite(m.mean.rmse_mm)) << m.method;
    EXPECT_GT(m.mean.rmse_mm, 0.0) << m.method;
    EXPECT_GT(m.mean.pixels, 50000u) << m.method;  // semi-dense: far more pixels than the scan's
  }
}

// Measured (seed 11): IP-Basic 2.54 m vs the floor's 2.52 m RMSE over both frames; the 5 %
// margin is "matches": a broken completion (shifted, flipped, unfilled) misses it by far.
TEST(SyntheticBaselines, LidarCompletionsReachTheNearestNeighbourFloor) {
  for (const char* name : {"ip_basic", "ip_basic_noextrap"})
    for (int i = 0; i < 2; ++i) {
      const OwnPixels p = onOwnPixels(name, i);
      EXPECT_GT(p.coverage, 0.98) << name;
      EXPECT_LE(p.method.rmse_mm, 1.05 * p.floor.rmse_mm) << name << " frame " << i;
      EXPECT_LE(p.method.mae_mm, 1.05 * p.floor.mae_mm) << name << " frame " << i;
    }
}

// SGBM sees no LiDAR: it cannot reach a LiDAR floor (its misses and far-range quantisation), but
// where it predicts most pixels are within 25 % of the truth; a wrong f*B or a flipped pair
// leaves almost none there.
TEST(SyntheticBaselines, SgbmIsRightWhereItPredicts) {
  for (int i = 0; i < 2; ++i) {
    const OwnPixels p = onOwnPixels("sgbm", i);
    EXPECT_GT(p.coverage, 0.5) << "frame " << i;
    EXPECT_GT(p.method.delta1, 0.85) << "frame " << i;
  }
}
