// Seeded fuzz test of the node's input path without a ROS master: randomised sensor_msgs
// headers and buffers (sizes near 2^32, products near 2^64) through the conversions and the
// projection, as DenseDepthNodelet::processSet runs them. Every message must either convert or
// be refused with std::invalid_argument; a crash, another exception or a view that reaches past
// its buffer fails. scripts/sanitize_fuzz.sh runs it under AddressSanitizer + UBSan.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <limits>
#include <random>

#include "listereo/core/projection.h"
#include "listereo/rosio/conversions.h"
#include "common/test_util.h"

using namespace listereo;
using namespace listereo::rosio;

namespace {

constexpr std::uint64_t kSeed = 22;
constexpr int kCases = 12000;

class Fuzzer {
 public:
  explicit Fuzzer(std::uint64_t seed) : rng_(seed) {}

  // A 32-bit size field: mostly small, often at the edges that overflow a 32- or 64-bit product.
  std::uint32_t size32() {
    static const std::uint32_t edges[] = {0,          1,          2,          3,          4,          12,
                                          16,         64,         1u << 15,   1u << 16,   1u << 30,   (1u << 31) - 1,
                                          1u << 31,   0xFFFFFFF0, 0xFFFFFFFC, 0xFFFFFFFE, 0xFFFFFFFF, 0x10000001};
    switch (pick(4)) {
      case 0: return edges[pick(sizeof edges / sizeof edges[0])];
      case 1: return edges[pick(sizeof edges / sizeof edges[0])] - static_cast<std::uint32_t>(pick(3));
      case 2: return static_cast<std::uint32_t>(rng_());
      default: return static_cast<std::uint32_t>(pick(40));
    }
  }
  std::size_t pick(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }
  bool coin() { return rng_() & 1u; }

  std::vector<std::uint8_t> bytes(std::size_t max) {
    std::vector<std::uint8_t> b(pick(max + 1));
    for (auto& x : b) x = static_cast<std::uint8_t>(rng_());
    return b;
  }

  // A cloud whose fields, steps and data are each either consistent or random.
  sensor_msgs::PointCloud2 cloud() {
    sensor_msgs::PointCloud2 c;
    c.header.frame_id = coin() ? "velodyne" : "";
    const bool plausible = pick(3) == 0;
    c.point_step = plausible ? 16 : size32();
    c.width = plausible ? static_cast<std::uint32_t>(pick(64)) : size32();
    c.height = plausible ? 1 + static_cast<std::uint32_t>(pick(2)) : size32();
    c.row_step = coin() ? c.width * c.point_step : size32();  // the 32-bit product wraps on purpose
    c.is_bigendian = pick(8) == 0;
    const char* names[] = {"x", "y", "z", "intensity", "ring"};
    for (int i = 0; i < 5; ++i) {
      if (i >= 3 && coin()) continue;
      sensor_msgs::PointField f;
      f.name = names[i];
      f.offset = plausible || coin() ? static_cast<std::uint32_t>(4 * i) : size32();
      f.datatype = i == 4 ? sensor_msgs::PointField::UINT16
                          : (pick(10) ? sensor_msgs::PointField::FLOAT32 : static_cast<std::uint8_t>(pick(9)));
      f.count = pick(10) ? 1 : size32();
      c.fields.push_back(f);
    }
    c.data = bytes(plausible ? 2048 : 256);
    return c;
  }

  sensor_msgs::Image image() {
    // The node's own and cv_bridge's conversions: 16-bit, bayer (debayered) and yuv422 too.
    static const char* encodings[] = {"bgr8", "rgb8", "mono8", "32FC1", "16UC1", "", "bayer_grbg16", "yuv422", "rgba16"};
    sensor_msgs::Image m;
    m.encoding = encodings[pick(9)];
    const bool plausible = pick(3) == 0;
    m.width = plausible ? static_cast<std::uint32_t>(pick(32)) : size32();
    m.height = plausible ? static_cast<std::uint32_t>(pick(32)) : size32();
    m.step = plausible ? m.width * static_cast<std::uint32_t>(1 + pick(4)) * (coin() ? 1 : 4) : size32();
    m.is_bigendian = pick(8) == 0;
    m.data = bytes(plausible ? 4096 : 256);
    // Half the plausible ones hold exactly step*height bytes, as a driver sends them.
    if (plausible && coin() && std::uint64_t{m.step} * m.height <= 4096) m.data.resize(std::size_t{m.step} * m.height);
    return m;
  }

  sensor_msgs::CameraInfo info(const sensor_msgs::CameraInfo& good) {
    // Mostly one change at a time, so that both refused and accepted pairs occur.
    sensor_msgs::CameraInfo i = good;
    if (pick(4) == 0) i.width = size32();
    if (pick(4) == 0) i.height = size32();
    const double odd[] = {0.0, -1.0, 1e300, -1e300, std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::infinity(), 1e-300};
    for (auto& p : i.P)
      if (pick(48) == 0) p = odd[pick(7)];
    return i;
  }

 private:
  std::mt19937_64 rng_;
};

// Runs f; true when it succeeded, false when it refused the input with std::invalid_argument.
template <class F>
bool accepted(F&& f, const std::string& what, int i) {
  try {
    f();
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "case " << i << ", " << what << ": unexpected " << typeid(e).name() << ": " << e.what();
    return false;
  }
}

}  // namespace

TEST(MessageFuzz, ConversionAndProjectionRefuseOrHold) {
  const auto t0 = std::chrono::steady_clock::now();
  const StereoLidarRig rig = test::smallRig();
  const sensor_msgs::CameraInfo good_left = cameraInfoFromStereo(rig.camera, false, {});
  const sensor_msgs::CameraInfo good_right = cameraInfoFromStereo(rig.camera, true, {});
  Fuzzer fuzz(kSeed);
  int clouds_accepted = 0, images_accepted = 0, cameras_accepted = 0, points_projected = 0;
  SparseDepth sparse;
  for (int i = 0; i < kCases; ++i) {
    const sensor_msgs::Image image = fuzz.image();
    images_accepted += accepted([&] { colorImageFromMsg(image); }, "colour image", i);
    images_accepted += accepted([&] { depthImageFromMsg(image); }, "depth image", i);

    const sensor_msgs::CameraInfo left = fuzz.info(good_left), right = fuzz.info(good_right);
    StereoCamera camera;
    const bool camera_ok = accepted([&] { camera = stereoCameraFromInfos(left, right); }, "camera_info", i);
    cameras_accepted += camera_ok;

    const sensor_msgs::PointCloud2 cloud = fuzz.cloud();
    PointBuffer points;
    if (!accepted([&] { points = pointBufferFromCloud(cloud); }, "cloud", i)) continue;
    ++clouds_accepted;
    // The view must lie inside the message: count points of `stride` bytes.
    ASSERT_GT(points.stride, 0u) << "case " << i;
    ASSERT_LE(points.count, cloud.data.size() / points.stride) << "case " << i << ": view past the data";
    ASSERT_TRUE(accepted([&] { lidarScanFromCloud(cloud); }, "scan copy", i));
    const Eigen::Isometry3d T = rig.T_cam_lidar;
    ASSERT_TRUE(accepted([&] { projectToSparseDepth(points, T, rig.camera, {}, sparse); }, "projection", i));
    points_projected += static_cast<int>(sparse.counts.total);
    // The node projects with the camera of the infos only when it matches the images; keep it small here.
    if (camera_ok && std::int64_t{camera.size.width} * camera.size.height <= (1 << 20))
      accepted([&] { projectToSparseDepth(points, T, camera, {}, sparse); }, "projection (fuzzed camera)", i);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << kCases << " cases in " << seconds << " s: " << images_accepted << " image conversions, "
            << cameras_accepted << " camera pairs, " << clouds_accepted << " clouds (" << points_projected
            << " points) accepted\n";
  // The generator must reach both outcomes, or the test checks nothing.
  EXPECT_GT(clouds_accepted, 100);
  EXPECT_LT(clouds_accepted, kCases);
  EXPECT_GT(images_accepted, 100);
  EXPECT_GT(cameras_accepted, 100);
}

// The crafted cloud of the fault-injection report: width = height = 2^30, point_step 16,
// row_step 0, 64 bytes: width*height*point_step wraps to 0 in 64 bits and width*point_step to 0
// in 32 bits, so both old checks passed and the projection read 2^60 points.
TEST(MessageFuzz, WrappingCloudHeaderIsRefused) {
  sensor_msgs::PointCloud2 c = cloudFromLidarScan(LidarScan{std::vector<float>(16, 1.f), {}}, {});
  c.width = c.height = 1u << 30;
  c.row_step = 0;
  c.data.resize(64);
  const std::string msg = test::errorOf([&] { pointBufferFromCloud(c); });
  // The data check comes first: the header claims 2^60 points whatever its row_step says.
  EXPECT_NE(msg.find("data has 64 bytes, 4 points of point_step 16, but width*height = 1073741824*1073741824"),
            std::string::npos)
      << msg;
  c.height = 2;
  c.width = 2;
  c.data.resize(2 * 2 * 16);
  EXPECT_NE(test::errorOf([&] { pointBufferFromCloud(c); }).find("row_step 0 is less than width*point_step = 32"),
            std::string::npos);
  c.width = 1u << 30;
  c.row_step = 0;
  c.height = 1;  // row_step is not compared for one row: the data check must hold alone
  const std::string one_row = test::errorOf([&] { pointBufferFromCloud(c); });
  EXPECT_NE(one_row.find("data has 64 bytes, 4 points of point_step 16, but width*height = 1073741824*1 = 1073741824"),
            std::string::npos)
      << one_row;
  // A ring field at offset 2^32-1 must not wrap past the point either.
  sensor_msgs::PointCloud2 ring = cloudFromLidarScan(LidarScan{std::vector<float>(8, 1.f), {1, 2}}, {});
  ring.fields.back().offset = 0xFFFFFFFF;
  EXPECT_TRUE(lidarScanFromCloud(ring).ring.empty());
}

TEST(MessageFuzz, WrappingImageHeaderIsRefused) {
  sensor_msgs::Image m;
  m.encoding = "bgr8";
  m.width = 0x80000000u;  // > INT_MAX: cv::Mat's cols would be negative
  m.height = 2;
  m.step = 0xFFFFFFFF;
  m.data.resize(64);
  EXPECT_NE(test::errorOf([&] { colorImageFromMsg(m); }).find("larger than an image can be"), std::string::npos);
  m.width = 0x55555556u;  // width*3 wraps to 2 in 32 bits
  m.step = 2;
  EXPECT_NE(test::errorOf([&] { colorImageFromMsg(m); }).find("step 2 is less than width*3"), std::string::npos);
  m.width = 4;
  m.step = 0x80000000u;
  m.height = 0x80000000u / 2;  // step*height = 2^61, in 64 bits
  const std::string msg = test::errorOf([&] { colorImageFromMsg(m); });
  EXPECT_NE(msg.find("data has 64 bytes, expected step*height = 2305843009213693952"), std::string::npos) << msg;
}

// Tiny and degenerate image sizes through the node's checks (#31 item 1: a 1x1 pair passed them all
// and crashed the network): every pair is either refused with the reason or at least
// StereoCamera::kMinImageSide on each side, and its images then convert and project.
TEST(MessageFuzz, TinyAndDegenerateImageSizesAreRefusedBelowTheMinimum) {
  const StereoLidarRig rig = test::smallRig();
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> extra = {{1, 4000}, {4000, 1}, {16, 15}, {15, 16},
                                                                     {16, 4000}, {0, 16}, {16, 0}};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sizes = extra;
  for (std::uint32_t w = 0; w <= 20; ++w)
    for (std::uint32_t h = 0; h <= 20; ++h) sizes.emplace_back(w, h);
  int refused = 0, accepted_pairs = 0;
  for (const auto& [w, h] : sizes) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    StereoCamera camera = rig.camera;
    camera.size = cv::Size(static_cast<int>(w), static_cast<int>(h));
    sensor_msgs::CameraInfo left = cameraInfoFromStereo(camera, false, {}), right = cameraInfoFromStereo(camera, true, {});
    left.width = right.width = w;
    left.height = right.height = h;
    sensor_msgs::Image image;
    image.encoding = "bgr8";
    image.width = w;
    image.height = h;
    image.step = 3 * w;
    image.data.assign(std::size_t{image.step} * h, 128);
    StereoCamera checked;
    try {
      checked = stereoCameraFromInfos(left, right);
    } catch (const std::invalid_argument& e) {
      ++refused;
      const std::string m = e.what();
      EXPECT_TRUE(w < 16 || h < 16) << m;
      EXPECT_TRUE(m.find("no image size") != std::string::npos || m.find("below the smallest") != std::string::npos)
          << m;
      continue;
    }
    ++accepted_pairs;
    EXPECT_GE(checked.size.width, StereoCamera::kMinImageSide);
    EXPECT_GE(checked.size.height, StereoCamera::kMinImageSide);
    EXPECT_EQ(colorImageFromMsg(image).size(), checked.size);
    SparseDepth sparse;
    const std::vector<float> xyz = {5.f, 0.f, 0.f, 1.f, 10.f, 1.f, 0.5f, 1.f};
    const sensor_msgs::PointCloud2 cloud = cloudFromLidarScan(LidarScan{xyz, {}}, {});
    const PointBuffer points = pointBufferFromCloud(cloud);
    EXPECT_NO_THROW(projectToSparseDepth(points, rig.T_cam_lidar, checked, {}, sparse));
  }
  EXPECT_EQ(accepted_pairs, 5 * 5 + 1);  // 16..20 squared, and 16x4000
  EXPECT_EQ(refused, static_cast<int>(sizes.size()) - accepted_pairs);
}
