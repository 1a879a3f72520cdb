// Real-data check of the whole geometry chain (calib.txt -> StereoCamera + T_cam_lidar ->
// projection -> disparity): a LiDAR point that lands on left pixel (u, v) with depth z must see
// the same surface at (u - f*B/z, v) in the right image. If the baseline sign, the extrinsic or
// the camera offsets were wrong, another horizontal offset would match better.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/projection.h"

using namespace listereo;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";

struct Frame {
  cv::Mat left, right;  // CV_32FC1 grey [0,255]
  StereoLidarRig rig;
  LidarScan scan;
};

const Frame& frame() {
  static const Frame f = [] {
    Frame fr;
    cv::Mat l = cv::imread(kFrame + "left.png", cv::IMREAD_GRAYSCALE), r = cv::imread(kFrame + "right.png", cv::IMREAD_GRAYSCALE);
    l.convertTo(fr.left, CV_32F);
    r.convertTo(fr.right, CV_32F);
    fr.rig = loadKittiObjectCalib(kFrame + "calib.txt", l.size());
    fr.scan = readVelodyneBin(kFrame + "lidar.bin");
    return fr;
  }();
  return f;
}

float bilinear(const cv::Mat& img, float x, int row) {
  const int x0 = static_cast<int>(std::floor(x));
  const float a = x - x0;
  const float* p = img.ptr<float>(row);
  return (1 - a) * p[x0] + a * p[x0 + 1];
}

struct Profile {
  std::map<int, double> error;  // offset [px] -> mean |I_L - I_R| over the warped LiDAR pixels
  std::size_t pixels = 0;       // LiDAR pixels in the left image
};

Profile photometricProfile(const StereoCamera& cam, const Eigen::Isometry3d& T_cam_lidar) {
  const Frame& f = frame();
  const SparseDepth sparse =
      projectToSparseDepth(PointBuffer::fromFloats(f.scan.xyzi.data(), f.scan.size()), T_cam_lidar, cam);
  Profile p;
  p.pixels = sparse.counts.in_image;
  for (int offset = -3; offset <= 3; ++offset) {
    double sum = 0;
    std::size_t n = 0;
    for (int r = 0; r < sparse.depth.rows; ++r)
      for (int c = 0; c < sparse.depth.cols; ++c) {
        const float z = sparse.depth.at<float>(r, c);
        if (z <= 0) continue;
        const float xr = c - static_cast<float>(cam.focalBaseline() / z) - static_cast<float>(cam.doffs) + offset;
        if (xr < 0 || xr >= f.right.cols - 1) continue;
        sum += std::abs(f.left.at<float>(r, c) - bilinear(f.right, xr, r));
        ++n;
      }
    p.error[offset] = n ? sum / n : 1e9;
  }
  return p;
}

// The calibration is right when 0 px is the best offset, clearly better than +-3 px, over the
// ~17k scan points that fall in the image (SOURCE.md: 17,382 inside both images).
::testing::AssertionResult geometryConsistent(const StereoCamera& cam, const Eigen::Isometry3d& T_cam_lidar) {
  const Profile p = photometricProfile(cam, T_cam_lidar);
  std::ostringstream s;
  s << p.pixels << " LiDAR pixels; error by offset:";
  for (const auto& [o, e] : p.error) s << " " << o << ":" << e;
  if (p.pixels < 15000) return ::testing::AssertionFailure() << "too few points in the image: " << s.str();
  for (const auto& [o, e] : p.error)
    if (o != 0 && e <= p.error.at(0)) return ::testing::AssertionFailure() << "offset " << o << " beats 0: " << s.str();
  if (!(p.error.at(0) < 0.85 * std::min(p.error.at(-3), p.error.at(3))))
    return ::testing::AssertionFailure() << "0 px is not clearly better than +-3 px: " << s.str();
  return ::testing::AssertionSuccess() << s.str();
}

}  // namespace

TEST(RealGeometry, ObjectFrameWarpsBestAtZeroOffset) {
  const auto& c = frame().rig;
  const auto result = geometryConsistent(c.camera, c.T_cam_lidar);
  EXPECT_TRUE(result);
  std::cout << result.message() << std::endl;
}

TEST(RealGeometry, FlippedBaselineSignIsDetected) {
  StereoCamera flipped = frame().rig.camera;
  flipped.baseline = -flipped.baseline;
  EXPECT_FALSE(geometryConsistent(flipped, frame().rig.T_cam_lidar));
}

TEST(RealGeometry, TransposedExtrinsicIsDetected) {
  Eigen::Isometry3d T = frame().rig.T_cam_lidar;
  T.linear() = T.linear().transpose().eval();
  EXPECT_FALSE(geometryConsistent(frame().rig.camera, T));
}
