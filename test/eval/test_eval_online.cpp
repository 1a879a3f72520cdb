// Offline and online evaluation agree: listereo_eval's Evaluator on the bag, and the report that
// listereo_eval_node wrote after the same bag went through the live nodelet (eval_online.test).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <ros/ros.h>

#include "listereo/core/pipeline_options.h"
#include "listereo/eval/evaluator.h"
#include "listereo/eval/listereo_method.h"
#include "listereo/rosio/bag_frame_reader.h"

namespace fs = std::filesystem;
using namespace listereo;

namespace {
std::string param(const std::string& name) {
  std::string v;
  if (!ros::param::get("~" + name, v)) throw std::runtime_error("missing parameter ~" + name);
  return v;
}
}  // namespace

TEST(EvalOnline, OfflineAndOnlineAgreeWithinOnePercent) {
  const std::string bag = param("bag"), out = param("out"), model = param("model");
  // The evaluator writes its report once no depth image has come for its idle timeout.
  const std::string summary = out + "/summary.json";
  fs::remove(summary);  // a report of an earlier run; this one comes at the end of the replay (> 30 s)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (!fs::exists(summary) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(fs::exists(summary)) << "the online evaluator wrote no report in " << out;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // written in full
  std::ifstream in(summary);
  const nlohmann::json online = nlohmann::json::parse(in);

  // Offline as listereo_eval runs it: the node's pipeline file, its anchoring and its mask.
  eval::EvalOptions options;
  options.pipeline = loadPipelineOptions(std::string(LISTEREO_CONFIG_DIR) + "/pipeline.yaml");
  std::vector<std::unique_ptr<eval::DepthMethod>> methods;
  eval::LiStereoMethodOptions method;
  method.device = "cpu";
  method.frame.pipeline = options.pipeline;
  methods.push_back(eval::makeLiStereoMethod(model, method));
  eval::Evaluator offline(std::move(methods), options);
  const listereo::rosio::BagFrameReader reader;
  reader.read(bag, [&](const StereoLidarFrame& f, const StereoLidarRig& rig) { offline.addFrame(f, rig); });
  ASSERT_EQ(offline.protocols(), std::vector<eval::Protocol>{eval::Protocol::GroundTruth});
  const eval::MethodSummary s = offline.summary().at(0);

  EXPECT_EQ(online["frames_scored"].get<std::size_t>(), offline.frames()) << "the nodelet dropped or missed frames";
  EXPECT_EQ(online["frames_dropped_by_node"].get<std::size_t>(), 0u);
  const double rmse_online = online["mean"]["rmse_mm"], mae_online = online["mean"]["mae_mm"];
  EXPECT_GT(s.mean.rmse_mm, 0.0);
  EXPECT_NEAR(rmse_online, s.mean.rmse_mm, 0.01 * s.mean.rmse_mm);
  EXPECT_NEAR(mae_online, s.mean.mae_mm, 0.01 * s.mean.mae_mm);
  EXPECT_EQ(online["mean"]["pixels"].get<std::size_t>(), s.mean.pixels);

  // frames.csv: each scored frame's error with its wall time; their mean is the report's.
  std::ifstream csv(out + "/frames.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "stamp_s,wall_s,rmse_mm,mae_mm");
  std::size_t rows = 0;
  double rmse_sum = 0, last_wall = -1;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    double stamp, wall, rmse;
    char comma;
    ASSERT_TRUE(row >> stamp >> comma >> wall >> comma >> rmse) << line;
    EXPECT_GE(wall, last_wall) << "frames in the order they were scored";
    last_wall = wall;
    rmse_sum += rmse;
    ++rows;
  }
  EXPECT_EQ(rows, offline.frames());
  if (rows) EXPECT_NEAR(rmse_sum / rows, rmse_online, 1e-3 * rmse_online);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_eval_online");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
