#pragma once
/// @file LiDAR-only depth completion with classical image processing: the "fast" IP-Basic
/// algorithm (Ku, Harakeh, Waslander, "In Defense of Classical Image Processing: Fast Depth
/// Completion on the CPU", CRV 2018). A baseline the LiStereo network must beat.

#include <opencv2/core.hpp>

namespace listereo {

struct IpBasicOptions {
  float max_depth = 100.f;        ///< D_max of the depth inversion [m]
  bool extrapolate = true;        ///< extend the top LiDAR row to the top of the image, then a 31x31 fill
  enum class Blur { Bilateral, Gaussian } blur = Blur::Bilateral;
};

/// Dense depth [m] (CV_32FC1; 0 where nothing could be filled) from a sparse depth map
/// (CV_32FC1 [m], 0 = none). Steps, on inverted depth so that dilation prefers near points:
/// diamond 5x5 dilation, 5x5 closing, 7x7 fill of holes, optional extrapolation and 31x31 fill,
/// 5x5 median blur, bilateral (or Gaussian) blur, and inversion back.
cv::Mat ipBasicComplete(const cv::Mat& sparse_depth, const IpBasicOptions& options = {});

}  // namespace listereo
