#include "listereo/data/stereo_flip.h"

#include <cmath>

#include "listereo/data/scan_rings.h"

namespace listereo::data {
namespace {

// Column of the left pixel c of depth z in the mirrored right image, or -1 outside.
int flippedColumn(int c, float z, const StereoCamera& camera, int width) {
  const double x_right = c - camera.focalBaseline() / z - camera.doffs;
  const long u = (width - 1) - std::lround(x_right);
  return u >= 0 && u < width ? static_cast<int>(u) : -1;
}

// Forward-warps `depth` (and, with it, CV_16UC1 `labels`: the rings) into the flipped frame.
void warpDepth(const cv::Mat& depth, const StereoCamera& camera, cv::Mat& out_depth, const cv::Mat* labels,
               cv::Mat* out_labels) {
  out_depth = cv::Mat::zeros(depth.size(), CV_32FC1);
  if (labels) *out_labels = cv::Mat(labels->size(), CV_16UC1, cv::Scalar(kNoRing));
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) {
      const float z = depth.at<float>(r, c);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const int u = flippedColumn(c, z, camera, depth.cols);
      if (u < 0) continue;
      float& slot = out_depth.at<float>(r, u);
      if (slot > 0 && slot <= z) continue;  // z-buffer: the nearer surface wins
      slot = z;
      if (labels) out_labels->at<std::uint16_t>(r, u) = labels->at<std::uint16_t>(r, c);
    }
}

cv::Mat warpDepth(const cv::Mat& depth, const StereoCamera& camera) {
  cv::Mat out;
  if (!depth.empty()) warpDepth(depth, camera, out, nullptr, nullptr);
  return out;
}

}  // namespace

TrainingSample flipStereo(const TrainingSample& sample) {
  TrainingSample s;
  s.stamp_ns = sample.stamp_ns;
  s.camera = sample.camera;
  const int w = sample.left.cols;
  // The new left camera is the old right one, mirrored: its principal point cx - doffs, mirrored.
  s.camera.cx = (w - 1) - (sample.camera.cx - sample.camera.doffs);
  cv::flip(sample.right, s.left, 1);
  cv::flip(sample.left, s.right, 1);
  if (sample.rings.empty()) {
    s.sparse = warpDepth(sample.sparse, sample.camera);
  } else {
    warpDepth(sample.sparse, sample.camera, s.sparse, &sample.rings, &s.rings);
  }
  s.gt = warpDepth(sample.gt, sample.camera);
  s.sparse_target = warpDepth(sample.sparse_target, sample.camera);
  return s;
}

}  // namespace listereo::data
