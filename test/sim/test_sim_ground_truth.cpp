// The generator's outputs agree with each other: the LiDAR scan with the dense depth (through the
// rig calibration), the right image with the left one (through the ground-truth disparity), and
// the semi-dense ground truth with the LiDAR's field of view.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include <opencv2/imgproc.hpp>

#include "listereo/core/projection.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/sim/generator.h"

using namespace listereo;
using namespace listereo::sim;

namespace {

SimFrame render(std::uint64_t seed, int index) {
  SimConfig c;
  c.seed = seed;
  c.frames = index + 1;
  return Generator(c).frame(index);
}

/// Pixels whose 3x3 neighbourhood is valid and changes depth by at most `tol` [m] from the centre.
cv::Mat smoothDepth(const cv::Mat& depth, double tol) {
  cv::Mat ok = cv::Mat::zeros(depth.size(), CV_8U);
  for (int r = 1; r + 1 < depth.rows; ++r)
    for (int c = 1; c + 1 < depth.cols; ++c) {
      const float d = depth.at<float>(r, c);
      bool good = d > 0;
      for (int dr = -1; dr <= 1 && good; ++dr)
        for (int dc = -1; dc <= 1 && good; ++dc) {
          const float n = depth.at<float>(r + dr, c + dc);
          good = n > 0 && std::abs(n - d) <= tol;
        }
      ok.at<std::uint8_t>(r, c) = good;
    }
  return ok;
}

struct LidarAgreement {
  int checked = 0, matched = 0, in_semi_dense = 0;
};

LidarAgreement compareScan(const SimFrame& f, const StereoLidarRig& rig, double tol) {
  const SparseDepth sparse = projectToSparseDepth(PointBuffer::fromFloats(f.frame.scan.xyzi.data(), f.frame.scan.size()),
                                                  rig.T_cam_lidar, rig.camera);
  const cv::Mat smooth = smoothDepth(f.depth_dense, tol);
  LidarAgreement a;
  for (int r = 0; r < sparse.depth.rows; ++r)
    for (int c = 0; c < sparse.depth.cols; ++c) {
      const float z = sparse.depth.at<float>(r, c);
      if (!(z > 0) || !smooth.at<std::uint8_t>(r, c)) continue;
      ++a.checked;
      a.matched += std::abs(z - f.depth_dense.at<float>(r, c)) <= tol;
      a.in_semi_dense += f.depth_semi_dense.at<float>(r, c) > 0;
    }
  return a;
}

}  // namespace

TEST(SimGroundTruth, LidarReturnsMatchTheDenseDepthThroughTheRigCalibration) {
  SimConfig c;
  c.seed = 7;
  c.frames = 6;
  const Generator g(c);
  const SimFrame f = g.frame(5);
  const double tol = 0.05 + 3 * c.lidar.range_sigma;  // 5 cm + 3 sigma
  const LidarAgreement a = compareScan(f, g.rig(), tol);
  ASSERT_GT(a.checked, 10000);
  EXPECT_GE(a.matched, 0.99 * a.checked) << a.matched << " of " << a.checked;
  std::cout << "hdl64: " << a.matched << " of " << a.checked << " returns away from depth edges within "
            << tol << " m of the dense depth\n";
  // Every such return lies where the semi-dense (LiDAR field of view) ground truth exists.
  EXPECT_GE(a.in_semi_dense, 0.999 * a.checked);
  // The projected scan the generator stores is the same projection.
  const SparseDepth sparse = projectToSparseDepth(PointBuffer::fromFloats(f.frame.scan.xyzi.data(), f.frame.scan.size()),
                                                  g.rig().T_cam_lidar, g.rig().camera);
  EXPECT_EQ(cv::norm(sparse.depth, f.frame.depth_sparse, cv::NORM_INF), 0.0);
}

TEST(SimGroundTruth, CheapLidarPresetsAgreeToo) {
  for (const char* name : {"vlp16", "hdl32"}) {
    SimConfig c;
    c.seed = 3;
    c.frames = 1;
    c.lidar = LidarModel::preset(name);
    const Generator g(c);
    const SimFrame f = g.frame(0);
    const LidarAgreement a = compareScan(f, g.rig(), 0.05 + 3 * c.lidar.range_sigma);
    ASSERT_GT(a.checked, 1000) << name;
    EXPECT_GE(a.matched, 0.99 * a.checked) << name << ": " << a.matched << " of " << a.checked;
    std::cout << name << ": " << a.matched << " of " << a.checked << " returns away from depth edges match\n";
    // Rings: one per point, all in range, every ring used.
    ASSERT_EQ(f.frame.scan.ring.size(), f.frame.scan.size());
    std::vector<int> per_ring(c.lidar.beams, 0);
    for (const auto ring : f.frame.scan.ring) {
      ASSERT_LT(ring, c.lidar.beams);
      ++per_ring[ring];
    }
    EXPECT_GT(*std::min_element(per_ring.begin(), per_ring.end()), 0) << name;
  }
}

TEST(SimGroundTruth, RightImageWarpsOntoTheLeftWithTheGroundTruthDisparity) {
  SimConfig c;
  c.seed = 11;
  c.frames = 4;
  const Generator g(c);
  const SimFrame f = g.frame(3);
  const double fB = g.rig().camera.focalBaseline();
  cv::Mat left, right;
  cv::cvtColor(f.frame.left, left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(f.frame.right, right, cv::COLOR_BGR2GRAY);
  left.convertTo(left, CV_32F);
  right.convertTo(right, CV_32F);
  const cv::Mat& depth = f.depth_dense;
  const cv::Mat flat = smoothDepth(depth, 1e9);  // valid 3x3 neighbourhood; the 3 % test is below
  // Occluded in the right view: a nearer left pixel lands on the same right pixel.
  cv::Mat occluded = cv::Mat::zeros(depth.size(), CV_8U);
  for (int r = 0; r < depth.rows; ++r) {
    std::vector<float> front(depth.cols, 0.f);  // largest disparity landing on each right column
    for (int pass = 0; pass < 2; ++pass)
      for (int x = 0; x < depth.cols; ++x) {
        const float z = depth.at<float>(r, x);
        if (!(z > 0)) continue;
        const float d = static_cast<float>(fB / z);
        const int xr = static_cast<int>(std::lround(x - d));
        for (int k = std::max(0, xr - 1); k <= std::min(depth.cols - 1, xr + 1); ++k) {
          if (pass == 0) front[k] = std::max(front[k], d);
          else if (k == xr && front[k] > d + 0.5f) occluded.at<std::uint8_t>(r, x) = 1;
        }
      }
  }
  // Mean |left - right warped by the disparity|, and by the disparity + 2 px, per surface class.
  double err[4] = {}, err_off[4] = {};
  int n[4] = {};
  for (int r = 1; r + 1 < depth.rows; ++r)
    for (int x = 1; x + 1 < depth.cols; ++x) {
      const float z = depth.at<float>(r, x);
      if (!flat.at<std::uint8_t>(r, x) || occluded.at<std::uint8_t>(r, x)) continue;
      bool smooth = true;  // away from depth edges: the 3x3 neighbourhood within 3 %
      for (int dr = -1; dr <= 1 && smooth; ++dr)
        for (int dc = -1; dc <= 1 && smooth; ++dc) smooth = std::abs(depth.at<float>(r + dr, x + dc) - z) <= 0.03f * z;
      const double xs = x - fB / z;
      if (!smooth || xs - 2 < 0 || xs + 1 >= depth.cols) continue;
      auto sample = [&](double q) {
        const int x0 = static_cast<int>(std::floor(q));
        const double a = q - x0;
        return (1 - a) * right.at<float>(r, x0) + a * right.at<float>(r, x0 + 1);
      };
      const int k = f.surface_class.at<std::uint8_t>(r, x);
      err[k] += std::abs(left.at<float>(r, x) - sample(xs));
      err_off[k] += std::abs(left.at<float>(r, x) - sample(xs - 2));
      ++n[k];
    }
  const int textured = static_cast<int>(SurfaceClass::Textured), glossy = static_cast<int>(SurfaceClass::Glossy),
            plain = static_cast<int>(SurfaceClass::TextureLess);
  ASSERT_GT(n[textured], 100000);
  ASSERT_GT(n[glossy], 2000);  // the hard cases are in the picture
  ASSERT_GT(n[plain], 2000);
  const int matte_n = n[textured] + n[plain];
  const double matte = (err[textured] + err[plain]) / matte_n, matte_off = (err_off[textured] + err_off[plain]) / matte_n;
  std::cout << "mean |L - warped R| [grey levels], true disparity / 2 px off: textured " << err[textured] / n[textured]
            << " / " << err_off[textured] / n[textured] << " (" << n[textured] << " px), texture-less "
            << err[plain] / n[plain] << " / " << err_off[plain] / n[plain] << " (" << n[plain] << "), glossy "
            << err[glossy] / n[glossy] << " / " << err_off[glossy] / n[glossy] << " (" << n[glossy] << ")\n";
  // Matte surfaces: brightness constancy up to noise and interpolation, and a wrong disparity shows.
  EXPECT_LT(matte, 2.0);
  EXPECT_GT(matte_off, 3.0 * matte);
  EXPECT_GT(err_off[textured] / n[textured], 3.5 * err[textured] / n[textured]);
  // All non-occluded pixels together, glossy ones included, still favour the true disparity.
  const int all_n = matte_n + n[glossy];
  EXPECT_GT((err_off[textured] + err_off[plain] + err_off[glossy]) / all_n,
            2.0 * (err[textured] + err[plain] + err[glossy]) / all_n);
  // Glossy surfaces break brightness constancy on purpose (view-dependent reflections).
  EXPECT_GT(err[glossy] / n[glossy], 2.0 * matte);
}

TEST(SimGroundTruth, SemiDenseIsTheDenseDepthInsideTheLidarFieldOfView) {
  const SimFrame f = render(5, 0);
  const cv::Mat& dense = f.depth_dense;
  const cv::Mat& semi = f.depth_semi_dense;
  int kept = 0, dense_n = 0, top_semi = 0, top_dense = 0;
  for (int r = 0; r < dense.rows; ++r)
    for (int c = 0; c < dense.cols; ++c) {
      const float s = semi.at<float>(r, c), d = dense.at<float>(r, c);
      if (s > 0) ASSERT_EQ(s, d) << "semi-dense differs from dense at " << c << "," << r;
      kept += s > 0;
      dense_n += d > 0;
      if (r < 40) {  // well above the highest beam (+2 deg): façades and trees, no LiDAR
        top_semi += s > 0;
        top_dense += d > 0;
      }
    }
  EXPECT_GT(top_dense, 1000);
  EXPECT_EQ(top_semi, 0);
  EXPECT_GT(kept, 0.3 * dense.total());
  EXPECT_LT(kept, dense_n);
  // The default puts the semi-dense one on depth_gt.
  EXPECT_EQ(f.frame.depth_gt.data, semi.data);
}

TEST(SimGroundTruth, TheNoSurfaceMaskIsTheSkyAndOnlyTheSky) {
  // "No surface" is explicit (#34): the pixels whose ray met nothing, which depth_gt alone cannot tell from
  // "no ground truth" (0 in both). A street has sky above, and surfaces below the horizon.
  const SimFrame f = render(5, 0);
  ASSERT_EQ(f.frame.no_surface.type(), CV_8UC1);
  ASSERT_EQ(f.frame.no_surface.size(), f.depth_dense.size());
  EXPECT_EQ(cv::countNonZero(f.frame.no_surface != (f.depth_dense == 0)), 0);
  EXPECT_GT(cv::countNonZero(f.frame.no_surface.rowRange(0, 20)), 1000);
  EXPECT_EQ(cv::countNonZero(f.frame.no_surface.rowRange(f.depth_dense.rows - 40, f.depth_dense.rows)), 0);
}

TEST(SimGroundTruth, TheMaskAboveTheScanHidesNoGroundTruthButTheRowsAboveIt) {
  // The nodelet's mask (core/scan_coverage.h, default options) against the generator's semi-dense
  // ground truth, which covers the LiDAR's field of view plus half a ring step. The VLP-16's +15 deg
  // reaches above the image: nothing is beyond its scan there, only the ground truth is checked.
  for (const char* name : {"hdl64", "vlp16"}) {
    const bool scan_below_image_top = std::string(name) == "hdl64";
    SimConfig c;
    c.seed = 5;
    c.frames = 1;
    c.lidar = LidarModel::preset(name);
    const SimFrame f = Generator(c).frame(0);
    const cv::Mat mask = aboveScanMask(f.frame.depth_sparse);
    int truth = 0, truth_hidden = 0, beyond = 0, beyond_hidden = 0;
    for (int r = 0; r < mask.rows; ++r)
      for (int col = 0; col < mask.cols; ++col) {
        const bool hidden = mask.at<std::uint8_t>(r, col) != 0;
        if (f.depth_semi_dense.at<float>(r, col) > 0) {
          ++truth;
          truth_hidden += hidden;
        } else if (f.depth_dense.at<float>(r, col) > 0 && r < 40) {  // surfaces well above the highest beam
          ++beyond;
          beyond_hidden += hidden;
        }
      }
    EXPECT_LE(truth_hidden, 0.001 * truth) << name << ": " << truth_hidden << " of " << truth;
    if (scan_below_image_top) {
      ASSERT_GT(beyond, 1000) << name;
      EXPECT_GE(beyond_hidden, 0.95 * beyond) << name << ": " << beyond_hidden << " of " << beyond;
    }
    std::cout << name << ": mask hides " << truth_hidden << " of " << truth << " ground-truth pixels, " << beyond_hidden
              << " of " << beyond << " surface pixels in rows 0-39\n";
  }
}
