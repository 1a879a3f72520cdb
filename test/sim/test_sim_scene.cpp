// What a street holds, the rig presets, and the clear errors of bad settings.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "listereo/core/kitti/calib.h"
#include "listereo/sim/generator.h"
#include "listereo/sim/sim_command_line.h"
#include "common/error_of.h"

using listereo::test::errorOf;

using namespace listereo;
using namespace listereo::sim;

namespace {

std::vector<std::string> words(std::initializer_list<const char*> list) { return {list.begin(), list.end()}; }

}  // namespace

TEST(SimScene, StreetHoldsEveryKindOfObjectAndTheHardCases) {
  const StreetScene s = generateStreet(4, StreetOptions{});
  EXPECT_GT(s.buildings, 10);
  EXPECT_GT(s.parked_cars, 10);
  EXPECT_GT(s.moving_cars, 2);
  std::set<Pattern> patterns;
  for (const Material& m : s.materials) patterns.insert(m.pattern);
  for (const Pattern p : {Pattern::Asphalt, Pattern::Paving, Pattern::Paint, Pattern::Glass, Pattern::Rubber,
                          Pattern::Metal, Pattern::Sign})
    EXPECT_TRUE(patterns.count(p)) << "pattern " << static_cast<int>(p) << " missing";
  int thin = 0, left = 0, right = 0, moving = 0;
  for (const Primitive& p : s.primitives) {
    thin += p.shape == Shape::Cylinder && p.radius < 0.05;  // fence bars, sign posts
    if (p.shape == Shape::Box && p.hi.z() > 5) (p.lo.y() > 0 ? left : right)++;  // façades on both sides
    moving += !s.object_velocity.at(p.object).isZero();
  }
  EXPECT_GT(thin, 10);
  EXPECT_GT(left, 5);
  EXPECT_GT(right, 5);
  EXPECT_GT(moving, 10);
  EXPECT_FALSE(s.road.crosswalks.empty());
  EXPECT_LT(s.ego_lane_y, 0);  // right-hand traffic
}

TEST(SimScene, StreetOptionsAreChecked) {
  StreetOptions o;
  o.x_end = o.x_begin + 10;
  EXPECT_NE(errorOf([&] { generateStreet(1, o); }).find("longer than 50 m"), std::string::npos);
  o = StreetOptions{};
  o.ego_speed = 0;
  EXPECT_NE(errorOf([&] { generateStreet(1, o); }).find("ego_speed"), std::string::npos);
}

TEST(SimRig, KittiGeometryByDefault) {
  const StereoLidarRig rig = kittiLikeRig(CameraOptions{});
  EXPECT_EQ(rig.camera.size, cv::Size(1242, 375));
  EXPECT_DOUBLE_EQ(rig.camera.fx, 721.5377);
  EXPECT_NEAR(rig.camera.baseline, 0.54, 1e-12);
  // The Velodyne sits where KITTI 2011_09_26 has it relative to the left colour camera.
  const std::string raw = std::string(LISTEREO_TEST_DATA) + "/kitti_raw/2011_09_26/";
  const StereoLidarRig kitti = loadKittiRawCalib(raw + "calib_cam_to_cam.txt", raw + "calib_velo_to_cam.txt");
  EXPECT_LT((rig.T_cam_lidar.translation() - kitti.T_cam_lidar.translation()).norm(), 0.005);
  const double angle = Eigen::AngleAxisd(rig.T_cam_lidar.linear().transpose() * kitti.T_cam_lidar.linear()).angle();
  EXPECT_LT(angle, 1e-4);  // [rad]
  // The drive: the camera 1.65 m above the road looking along the street; the LiDAR 8 cm higher.
  Trajectory t;
  t.sway_amplitude = 0;
  const Eigen::Isometry3d cam = t.cameraPose(2.0);
  EXPECT_NEAR(cam.translation().z(), 1.65, 1e-12);
  EXPECT_NEAR(cam.translation().x(), 2.0 * t.speed, 1e-12);
  EXPECT_NEAR((cam.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((cam * rig.T_cam_lidar).translation().z(), 1.65 + 0.076, 0.005);
  // Another image size keeps the field of view.
  const CameraOptions half = CameraOptions::kitti({621, 188});
  EXPECT_NEAR(half.fx, 721.5377 / 2, 1e-9);
  EXPECT_NEAR(half.cx, 609.5593 / 2, 1e-9);
}

TEST(SimRig, LidarPresets) {
  const LidarModel hdl64 = LidarModel::preset("hdl64");
  EXPECT_EQ(hdl64.beams, 64);
  EXPECT_NEAR(hdl64.elevation(0) * 180 / M_PI, -24.9, 1e-9);
  EXPECT_NEAR(hdl64.elevation(63) * 180 / M_PI, 2.0, 1e-9);
  EXPECT_NEAR(360.0 / hdl64.azimuth_steps, 0.09, 1e-9);
  EXPECT_EQ(hdl64.max_range, 120.0);
  EXPECT_EQ(hdl64.range_sigma, 0.02);
  EXPECT_EQ(LidarModel::preset("hdl32").beams, 32);
  EXPECT_EQ(LidarModel::preset("vlp16").beams, 16);
  EXPECT_NE(errorOf([] { LidarModel::preset("velodyne"); }).find("choose hdl64, hdl32 or vlp16"), std::string::npos);
  LidarModel bad = hdl64;
  bad.beams = 0;
  EXPECT_NE(errorOf([&] { bad.validate(); }).find("beams"), std::string::npos);
}

TEST(SimConfig, BadSettingsNameTheField) {
  SimConfig c;
  c.frames = 0;
  EXPECT_NE(errorOf([&] { Generator g(c); }).find("frames"), std::string::npos);
  c = SimConfig{};
  c.camera.size = {8, 8};
  EXPECT_NE(errorOf([&] { Generator g(c); }).find("at least 16x16"), std::string::npos);
  c = SimConfig{};
  c.camera.baseline = -0.5;
  EXPECT_NE(errorOf([&] { Generator g(c); }).find("baseline"), std::string::npos);
  c = SimConfig{};
  c.frames = 2;
  c.camera = CameraOptions::kitti({32, 16});
  const Generator g(c);
  EXPECT_THROW(g.frame(2), std::out_of_range);
  EXPECT_EQ(g.stamp(1) - g.stamp(0), 100000000);
}

TEST(SimCommandLine, DefaultsAndOptions) {
  const SimCommandLine d = parseSimCommandLine(words({"--out", "a.bag"}));
  EXPECT_EQ(d.bag_path, "a.bag");
  EXPECT_EQ(d.config.frames, 100);
  EXPECT_EQ(d.config.lidar.name, "hdl64");
  EXPECT_EQ(d.config.camera.size, cv::Size(1242, 375));
  EXPECT_EQ(d.config.ground_truth, GroundTruth::SemiDense);
  const SimCommandLine o = parseSimCommandLine(
      words({"--kitti-dir", "k", "--frames", "7", "--seed", "99", "--lidar", "vlp16", "--size", "621x188", "--gt",
             "dense", "--baseline", "0.3", "--threads", "1", "--compression", "lz4", "__name:=sim"}));
  EXPECT_TRUE(o.bag_path.empty());
  EXPECT_EQ(o.kitti_dir, "k");
  EXPECT_EQ(o.config.frames, 7);
  EXPECT_EQ(o.config.seed, 99u);
  EXPECT_EQ(o.config.lidar.beams, 16);
  EXPECT_EQ(o.config.camera.size, cv::Size(621, 188));
  EXPECT_NEAR(o.config.camera.fx, 721.5377 / 2, 1e-9);
  EXPECT_EQ(o.config.camera.baseline, 0.3);
  EXPECT_EQ(o.config.ground_truth, GroundTruth::Dense);
  EXPECT_EQ(o.compression, "lz4");
  EXPECT_TRUE(parseSimCommandLine(words({"--help"})).help);
}

TEST(SimCommandLine, BadOptionsAreNamed) {
  const auto err = [](std::initializer_list<const char*> a) { return errorOf([&] { parseSimCommandLine(words(a)); }); };
  EXPECT_NE(err({"--frames", "5"}).find("nothing to write"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--frames", "0"}).find("--frames 0"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--frames", "ten"}).find("expected an integer"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--lidar", "hdl128"}).find("hdl128"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--size", "1242"}).find("WIDTHxHEIGHT"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--size", "8x8"}).find("--size 8"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--gt", "sparse"}).find("semi or dense"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--baseline", "-1"}).find("baseline"), std::string::npos);
  EXPECT_NE(err({"--out", "a.bag", "--colour", "red"}).find("unknown option --colour"), std::string::npos);
  EXPECT_NE(err({"--out"}).find("--out: missing value"), std::string::npos);
  EXPECT_NE(err({"a.bag"}).find("unexpected argument"), std::string::npos);
}
