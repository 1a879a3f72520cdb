#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/ip_basic.h"
#include "listereo/eval/evaluator.h"
#include "listereo/eval/report.h"

using namespace listereo;
using namespace listereo::eval;
namespace fs = std::filesystem;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";

struct RealFrame {
  StereoLidarFrame frame;
  StereoLidarRig rig;
};

const RealFrame& realFrame() {
  static const RealFrame f = [] {
    RealFrame r;
    r.frame.left = cv::imread(kFrame + "left.png");
    r.frame.right = cv::imread(kFrame + "right.png");
    r.rig = loadKittiObjectCalib(kFrame + "calib.txt", r.frame.left.size());
    r.frame.scan = readVelodyneBin(kFrame + "lidar.bin");
    return r;
  }();
  return f;
}

std::vector<std::unique_ptr<DepthMethod>> methods(std::initializer_list<const char*> names) {
  std::vector<std::unique_ptr<DepthMethod>> m;
  for (const char* n : names) m.push_back(makeBaseline(n));
  return m;
}

const MethodSummary& find(const std::vector<MethodSummary>& s, const std::string& method, double los) {
  for (const auto& x : s)
    if (x.method == method && x.los == los) return x;
  throw std::runtime_error("no summary for " + method);
}

}  // namespace

TEST(Evaluator, RealFrameHeldOutLidarAllBaselines) {
  EvalOptions opt;
  opt.los = {1.0, 0.1};
  Evaluator ev(methods({"nearest", "ip_basic", "ip_basic_noextrap", "sgbm"}), opt);
  ev.addFrame(realFrame().frame, realFrame().rig);
  ASSERT_EQ(ev.protocols(), std::vector<Protocol>{Protocol::HeldOutLidar});
  EXPECT_EQ(ev.records().size(), 8u);
  const auto s = ev.summary();
  for (const auto& m : s) {
    EXPECT_TRUE(std::isfinite(m.mean.rmse_mm)) << m.method;
    EXPECT_GT(m.mean.pixels, 3000u) << m.method;  // ~20 % of ~17.8k LiDAR pixels
  }
  EXPECT_LT(find(s, "ip_basic", 1.0).mean.rmse_mm, find(s, "nearest", 1.0).mean.rmse_mm);
  // Fewer LiDAR pixels in, larger error out, for the LiDAR-only methods.
  EXPECT_GT(find(s, "ip_basic", 0.1).mean.rmse_mm, find(s, "ip_basic", 1.0).mean.rmse_mm);
  // SGBM does not see the LiDAR: LoS does not change it.
  EXPECT_DOUBLE_EQ(find(s, "sgbm", 0.1).mean.rmse_mm, find(s, "sgbm", 1.0).mean.rmse_mm);
}

TEST(Evaluator, GroundTruthProtocolScoresTheGroundTruth) {
  StereoLidarFrame f = realFrame().frame;
  const cv::Mat sparse = projectToSparseDepth(PointBuffer::fromFloats(f.scan.xyzi.data(), f.scan.size()),
                                              realFrame().rig.T_cam_lidar, realFrame().rig.camera)
                             .depth;
  f.depth_gt = sparse.clone();  // the scan itself as "ground truth": nearest fill is then exact on it
  Evaluator ev(methods({"nearest"}), {});
  ev.addFrame(f, realFrame().rig);
  EXPECT_EQ(ev.protocols(), std::vector<Protocol>{Protocol::GroundTruth});
  EXPECT_NEAR(ev.summary()[0].mean.rmse_mm, 0.0, 1e-6);
  EXPECT_EQ(ev.summary()[0].mean.pixels, static_cast<std::size_t>(cv::countNonZero(sparse)));
}

TEST(Evaluator, GapBinsPartitionTheScoredPixelsByDistanceToTheInput) {
  // Dense "ground truth" from nearest fill of the scan: every pixel is scored, at every gap.
  StereoLidarFrame f = realFrame().frame;
  const cv::Mat sparse = projectToSparseDepth(PointBuffer::fromFloats(f.scan.xyzi.data(), f.scan.size()),
                                              realFrame().rig.T_cam_lidar, realFrame().rig.camera)
                             .depth;
  f.depth_gt = ipBasicComplete(sparse);
  EvalOptions opt;
  opt.los = {0.3};  // a sparser input makes the far gaps populated
  Evaluator ev(methods({"nearest"}), opt);
  ev.addFrame(f, realFrame().rig);
  const MethodSummary& s = ev.summary()[0];
  ASSERT_EQ(s.gap_bins.size(), opt.gap_bins.size());
  std::size_t pixels = 0;
  for (const auto& g : s.gap_bins) {
    EXPECT_GT(g.pixels, 0u);
    pixels += g.pixels;
  }
  EXPECT_EQ(pixels, s.mean.pixels) << "each scored pixel is in exactly one gap bin";
  // Nearest fill copies its input: exact on the input pixels, worse the farther it has to reach.
  EXPECT_LT(s.gap_bins.front().rmse_mm, 1.0);
  EXPECT_GT(s.gap_bins.back().rmse_mm, s.gap_bins[1].rmse_mm);
}

TEST(Evaluator, ReportFilesDecodeAndParse) {
  EvalOptions opt;
  opt.los = {1.0, 0.3};
  opt.visualize_frames = 1;
  Evaluator ev(methods({"nearest", "ip_basic"}), opt);
  ev.addFrame(realFrame().frame, realFrame().rig);
  ev.addFrame(realFrame().frame, realFrame().rig);
  const std::string dir = ::testing::TempDir() + "listereo_report";
  fs::remove_all(dir);
  writeReport(dir, ev, "test frames");
  std::ifstream js(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["frames"], 2);
  EXPECT_EQ(j["results"].size(), 4u);
  EXPECT_EQ(j["results"][0]["bins"].size(), 4u);
  EXPECT_EQ(j["results"][0]["gap_bins"].size(), 4u);
  EXPECT_EQ(j["protocols"][0], "held_out_lidar");
  EXPECT_EQ(j["frame_list"].size(), 2u);
  EXPECT_TRUE(j["results"][0].contains("mean_strict"));
  for (const char* png : {"rmse_vs_los.png", "rmse_vs_distance.png", "frame_0000.png"})
    EXPECT_FALSE(cv::imread(dir + "/" + png).empty()) << png;
  EXPECT_FALSE(fs::exists(dir + "/frame_0001.png"));  // only the first N frames get panels
  std::ifstream csv(dir + "/frames.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 2 * 2 * 2);
  std::ifstream md(dir + "/summary.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("| ip_basic |"), std::string::npos);
  EXPECT_NE(text.find("| held_out_lidar | pixels:0.2 |"), std::string::npos);
  EXPECT_NE(text.find("RMSE mm, miss = error"), std::string::npos);
  EXPECT_NE(text.find("interpolateBackground"), std::string::npos);
  EXPECT_NE(text.find("distance to the nearest LiDAR input pixel"), std::string::npos);
  EXPECT_NE(text.find("## Mean signed error [mm] (prediction - ground truth) per ground-truth distance"),
            std::string::npos);
  EXPECT_NE(text.find("## Share of the scored pixels [%] per distance to the nearest LiDAR input pixel (LoS 1)"),
            std::string::npos);
  EXPECT_NE(text.find("## RMSE [mm] per distance to the nearest LiDAR input pixel (LoS 0.3)"), std::string::npos);
  EXPECT_TRUE(j["results"][0]["mean"].contains("bias_mm")) << j["results"][0].dump();
}

TEST(Evaluator, RingHoldOutOnTheRealScanScoresTheWithheldRings) {
  // rings:4 and input-rings:4 on the real HDL-64 scan: the target is the withheld rings, the input the others;
  // nearest fill has to reach across a ring now, so it does worse than with pixels withheld at random.
  double nearest_rmse[3] = {};
  const char* specs[3] = {"pixels:0.2", "rings:4", "input-rings:4"};
  for (int i = 0; i < 3; ++i) {
    EvalOptions opt;
    opt.holdout = HoldoutSpec::parse(specs[i]);
    opt.seen_in_training = {"kitti_object.bag"};
    Evaluator ev(methods({"nearest", "sgbm"}), opt);
    ev.addFrame(realFrame().frame, realFrame().rig, {"kitti_object.bag", 0});
    ASSERT_EQ(ev.frameInfos().size(), 1u);
    const FrameInfo& f = ev.frameInfos()[0];
    EXPECT_EQ(f.holdout.str(), specs[i]);
    EXPECT_TRUE(f.seen_in_training);
    EXPECT_EQ(f.protocol, Protocol::HeldOutLidar);
    if (f.holdout.needsScan()) {
      EXPECT_GE(f.rings.rings, 60);
      EXPECT_EQ(f.rings.source, data::RingSource::kScanOrder);
    }
    const auto s = ev.summary();
    nearest_rmse[i] = find(s, "nearest", 1.0).mean.rmse_mm;
    // Devkit scoring fills SGBM's holes; the miss-as-error figure is kept beside it.
    const MethodSummary& sgbm = find(s, "sgbm", 1.0);
    EXPECT_LT(sgbm.mean.rmse_mm, sgbm.mean_strict.rmse_mm);
    EXPECT_LT(sgbm.mean.coverage, 1.0);
    EXPECT_EQ(sgbm.mean.coverage, sgbm.mean_strict.coverage);
  }
  // Between the rings, and from a 16-beam input, is harder than beside a return on the same ring.
  EXPECT_GT(nearest_rmse[1], 1.1 * nearest_rmse[0]);
  EXPECT_GT(nearest_rmse[2], 1.1 * nearest_rmse[0]);
  std::cout << "nearest fill RMSE [mm]: pixels:0.2 " << nearest_rmse[0] << ", rings:4 " << nearest_rmse[1]
            << ", input-rings:4 " << nearest_rmse[2] << std::endl;
}

TEST(Evaluator, HoldOutOnFramesWithGroundTruthThinsTheInputAndScoresTheGroundTruth) {
  StereoLidarFrame f = realFrame().frame;
  const cv::Mat sparse = projectToSparseDepth(PointBuffer::fromFloats(f.scan.xyzi.data(), f.scan.size()),
                                              realFrame().rig.T_cam_lidar, realFrame().rig.camera)
                             .depth;
  f.depth_gt = sparse.clone();
  EvalOptions opt;
  opt.holdout = HoldoutSpec::parse("rings:2");
  Evaluator ev(methods({"nearest"}), opt);
  ev.addFrame(f, realFrame().rig);
  EXPECT_EQ(ev.frameInfos()[0].protocol, Protocol::GroundTruth);
  EXPECT_EQ(ev.frameInfos()[0].target_pixels, static_cast<std::size_t>(cv::countNonZero(sparse)));
  EXPECT_GT(ev.summary()[0].mean.rmse_mm, 100.0);  // no longer exact: half of the rings are not in the input
  // rows:K needs no scan; ring hold-outs do.
  StereoLidarFrame image_only = f;
  image_only.scan = {};
  image_only.depth_sparse = sparse;
  EXPECT_THROW(ev.addFrame(image_only, realFrame().rig), std::invalid_argument);
  EvalOptions rows;
  rows.holdout = HoldoutSpec::parse("rows:4");
  image_only.depth_gt = cv::Mat();
  Evaluator ev_rows(methods({"nearest"}), rows);
  ev_rows.addFrame(image_only, realFrame().rig);
  EXPECT_GT(ev_rows.frameInfos()[0].target_pixels, 2000u);
}

TEST(Evaluator, BadInputIsAClearError) {
  EXPECT_THROW(Evaluator({}, {}), std::invalid_argument);
  EvalOptions bad_los;
  bad_los.los = {0.0};
  EXPECT_THROW(Evaluator(methods({"nearest"}), bad_los), std::invalid_argument);
  EXPECT_THROW(makeBaseline("psmnet"), std::invalid_argument);
  EXPECT_THROW(Evaluator(methods({"nearest", "ip_basic", "nearest"}), {}), std::invalid_argument);
  Evaluator ev(methods({"nearest"}), {});
  StereoLidarFrame no_lidar = realFrame().frame;
  no_lidar.scan = {};
  EXPECT_THROW(ev.addFrame(no_lidar, realFrame().rig), std::invalid_argument);
  StereoLidarFrame small = realFrame().frame;
  small.left = cv::Mat(10, 10, CV_8UC3);
  EXPECT_THROW(ev.addFrame(small, realFrame().rig), std::invalid_argument);
}

namespace {

// A fusion-like method on a constructed frame: 10 m everywhere, its "network" candidate weighted 0.2 above
// row 30 and 0.8 from there down.
class ConstantFusion : public DepthMethod {
 public:
  std::string name() const override { return "constant_fusion"; }
  std::string description() const override { return "10 m everywhere, with weights"; }
  cv::Mat complete(const MethodInput& in) override {
    cv::Mat network(in.sparse.size(), CV_32FC1, cv::Scalar(0.2f));
    network.rowRange(30, network.rows).setTo(0.8f);
    weights_ = {{"network", "fill"}, {network, 1.0 - network}};
    return cv::Mat(in.sparse.size(), CV_32FC1, cv::Scalar(10.f));
  }
  CandidateWeights candidateWeights() const override { return weights_; }

 private:
  CandidateWeights weights_;
};

// 60x40 px, fy = 100, principal point row 20: rows 0-19 sky, 20-29 ground truth 5 m, 30-39 15 m; returns
// only on the ground-truth rows (none supports a point above the lens).
struct ConstructedFrame {
  StereoLidarFrame frame;
  StereoLidarRig rig;
};
ConstructedFrame constructedFrame() {
  ConstructedFrame c;
  ProjectionMatrix Pl, Pr;
  Pl << 100, 0, 30, 0, 0, 100, 20, 0, 0, 0, 1, 0;
  Pr = Pl;
  Pr(0, 3) = -100 * 0.5;
  c.rig.camera = StereoCamera::fromProjections(Pl, Pr, cv::Size(60, 40), cv::Size(60, 40));
  StereoLidarFrame& f = c.frame;
  f.left = cv::Mat(40, 60, CV_8UC3, cv::Scalar::all(128));
  f.right = f.left.clone();
  f.depth_gt = cv::Mat::zeros(40, 60, CV_32FC1);
  f.depth_gt.rowRange(20, 30).setTo(5.f);
  f.depth_gt.rowRange(30, 40).setTo(15.f);
  f.depth_sparse = cv::Mat::zeros(40, 60, CV_32FC1);
  for (int r = 21; r < 40; r += 4) f.depth_sparse.row(r).setTo(f.depth_gt.at<float>(r, 0));
  f.no_surface = cv::Mat::zeros(40, 60, CV_8UC1);
  f.no_surface.rowRange(0, 20).setTo(255);
  return c;
}

}  // namespace

TEST(Evaluator, ReportsAFusionStagesWeightsPerBandAndTheGeometryItInvents) {
  const ConstructedFrame c = constructedFrame();
  std::vector<std::unique_ptr<DepthMethod>> m;
  m.push_back(std::make_unique<ConstantFusion>());
  m.push_back(makeBaseline("nearest"));
  Evaluator ev(std::move(m), {});
  ev.addFrame(c.frame, c.rig);
  const auto summary = ev.summary();
  const MethodSummary& s = find(summary, "constant_fusion", 1.0);
  ASSERT_EQ(s.candidates, (std::vector<std::string>{"network", "fill"}));
  ASSERT_EQ(s.weight_bins.size(), 4u);
  ASSERT_EQ(s.weight_bins[0].size(), 2u);
  EXPECT_NEAR(s.weight_bins[0][0], 0.2, 1e-6);  // 0-10 m: the 5-m rows
  EXPECT_NEAR(s.weight_bins[1][0], 0.8, 1e-6);  // 10-20 m: the 15-m rows
  EXPECT_NEAR(s.weight_bins[1][1], 0.2, 1e-6);
  EXPECT_TRUE(s.weight_bins[2].empty());         // no pixel at 20-40 m
  // By distance to the input: the returns themselves (gap 0-2 px) lie on both kinds of rows.
  EXPECT_GT(s.weight_gap_bins[0][0], 0.2);
  EXPECT_LT(s.weight_gap_bins[0][0], 0.8);
  EXPECT_TRUE(find(summary, "nearest", 1.0).candidates.empty());
  // The sky: 20 rows x 60 px, all given 10 m: a depth, below 15 m and below 30 m.
  EXPECT_EQ(s.no_surface.pixels, 20u * 60u);
  EXPECT_EQ(s.no_surface.finite, 20u * 60u);
  EXPECT_EQ(s.no_surface.below_15m, 20u * 60u);
  EXPECT_EQ(s.no_surface_frames, 1u);
  // 10 m in rows 0-9 is more than 1 m above the lens: every 2nd row and column of them, 5 x 30 points.
  EXPECT_EQ(s.unsupported_points, 5u * 30u);
  EXPECT_EQ(ev.records().front().unsupported_points, 5u * 30u);
  EXPECT_EQ(find(summary, "nearest", 1.0).no_surface.below_15m, 20u * 60u);  // the sky takes row 21's 5 m

  const std::string dir = ::testing::TempDir() + "listereo_report_fusion";
  fs::remove_all(dir);
  writeReport(dir, ev, "constructed frame");
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& r = j["results"][0];
  EXPECT_EQ(r["fill_weights"]["candidates"][0], "network");
  EXPECT_NEAR(r["fill_weights"]["bins"][1]["network"].get<double>(), 0.8, 1e-6);
  EXPECT_TRUE(r["fill_weights"]["bins"][2].is_null());
  EXPECT_DOUBLE_EQ(r["invented_geometry"]["no_surface_below_30m"].get<double>(), 1.0);
  EXPECT_EQ(r["invented_geometry"]["unsupported_points_ahead"], 150);
  EXPECT_FALSE(j["results"][1].contains("fill_weights"));
  EXPECT_TRUE(r["bins"][0].contains("bias_mm"));  // the mean signed error per band, for every method
  std::ifstream md(dir + "/summary.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("## Mean fill-fusion weight per ground-truth distance (LoS 1)"), std::string::npos);
  EXPECT_NE(text.find("| constant_fusion | network | 0.200 | 0.800 | – | – |"), std::string::npos) << text;
  EXPECT_NE(text.find("## Invented geometry (LoS 1)"), std::string::npos);
  EXPECT_NE(text.find("| constant_fusion | 1200 | 100.0 | 100.0 | 100.0 | 150.0 | 150 |"), std::string::npos) << text;
}
