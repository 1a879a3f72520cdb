#include <gtest/gtest.h>

#include "listereo/pipeline/pipeline_health.h"

using namespace listereo::pipeline;
using Clock = PipelineHealth::Clock;

namespace {

Clock::time_point at(double s) {
  return Clock::time_point{} + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// min/max rate [Hz], warn/error drop ratio, warn/error latency [s], window [s]
HealthThresholds thresholds() { return {1.0, 20.0, 0.2, 0.5, 0.5, 2.0, 10.0}; }

}  // namespace

// The window is wall time from the node's start: 5 frames in the first 2 s are 2.5 Hz, not the
// 0 Hz FrequencyStatus reports while ROS time under /clock still reads 0.
TEST(PipelineHealth, RateOverWallTimeSinceStart) {
  PipelineHealth h(thresholds(), at(100));
  for (int i = 0; i < 5; ++i) h.published(0.1, at(100 + 0.4 * i));
  const HealthStatus s = h.assess(0, true, "", at(102));
  EXPECT_NEAR(s.rate, 2.5, 1e-9);
  EXPECT_EQ(s.level, 0) << s.message;
  EXPECT_EQ(s.message, "running");
}

TEST(PipelineHealth, WaitingIsOk) {
  PipelineHealth h(thresholds(), at(0));
  const HealthStatus s = h.assess(0, true, "", at(30));
  EXPECT_EQ(s.level, 0);
  EXPECT_EQ(s.message, "waiting for input");
}

TEST(PipelineHealth, DropRatioWarnsThenErrors) {
  PipelineHealth h(thresholds(), at(0));
  for (int i = 0; i < 10; ++i) h.published(0.1, at(0.5 * i));
  HealthStatus s = h.assess(3, true, "", at(5));  // 3 of 13
  EXPECT_NEAR(s.drop_ratio, 3.0 / 13, 1e-9);
  EXPECT_EQ(s.level, 1) << s.message;
  EXPECT_NE(s.message.find("dropped"), std::string::npos);
  s = h.assess(13, true, "", at(5.5));  // 13 of 23
  EXPECT_EQ(s.level, 2) << s.message;
}

// Drops older than the window no longer count: a slow start does not alarm forever.
TEST(PipelineHealth, OldDropsLeaveTheWindow) {
  PipelineHealth h(thresholds(), at(0));
  h.published(0.1, at(1));
  EXPECT_EQ(h.assess(50, true, "", at(2)).level, 2);
  for (int i = 0; i < 20; ++i) h.published(0.1, at(13 + 0.5 * i));
  const HealthStatus s = h.assess(50, true, "", at(23));
  EXPECT_DOUBLE_EQ(s.drop_ratio, 0.0);
  EXPECT_EQ(s.level, 0) << s.message;
}

TEST(PipelineHealth, LatencyThresholds) {
  PipelineHealth h(thresholds(), at(0));
  h.published(1.0, at(1));
  EXPECT_EQ(h.assess(0, true, "", at(1.5)).level, 1);
  h.published(5.0, at(2));
  const HealthStatus s = h.assess(0, true, "", at(2.5));
  EXPECT_NEAR(s.latency, 3.0, 1e-9);
  EXPECT_EQ(s.level, 2) << s.message;
}

TEST(PipelineHealth, LowRateWarnsOnlyWithAFullWindowAndListeners) {
  PipelineHealth h(thresholds(), at(0));
  h.published(0.1, at(1));
  EXPECT_EQ(h.assess(0, true, "", at(5)).level, 0);    // window not yet full
  EXPECT_EQ(h.assess(0, false, "", at(20)).level, 0);  // nobody listens: no output expected
  const HealthStatus s = h.assess(0, true, "", at(20));
  EXPECT_EQ(s.level, 1);
  EXPECT_NE(s.message.find("below"), std::string::npos) << s.message;
}

TEST(PipelineHealth, ConfigurationWarningIsReported) {
  PipelineHealth h(thresholds(), at(0));
  const HealthStatus s = h.assess(0, true, "image_transport plugin 'compressed' is not installed", at(1));
  EXPECT_EQ(s.level, 1);
  EXPECT_NE(s.message.find("'compressed'"), std::string::npos);
}

// A missing input (the input watchdog's report) is what /diagnostics says while nothing is published:
// at its own level, first, instead of level 0 "waiting for input".
TEST(PipelineHealth, ProblemsAtTheirLevelFirst) {
  PipelineHealth h(thresholds(), at(0));
  HealthStatus s = h.assess(0, true, std::vector<HealthProblem>{{2, "missing input: right camera_info never arrived"},
                                                                {1, "no plugin"}, {0, "ignored"}, {1, ""}},
                            at(4));
  EXPECT_EQ(s.level, 2);
  EXPECT_EQ(s.message, "missing input: right camera_info never arrived; no plugin");
  s = h.assess(0, true, std::vector<HealthProblem>{{1, "no input: left image never arrived"}}, at(5));
  EXPECT_EQ(s.level, 1);
  EXPECT_EQ(s.message, "no input: left image never arrived");
  s = h.assess(0, true, std::vector<HealthProblem>{}, at(6));
  EXPECT_EQ(s.level, 0);
  EXPECT_EQ(s.message, "waiting for input");
}
