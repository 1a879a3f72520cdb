#pragma once
/// @file LiDAR anchoring: corrects a dense depth prediction towards the LiDAR returns it was given.
///
/// Not in the paper. A network's depth is rarely exact at the LiDAR pixels it saw (the lite model's
/// output is a 1/4-resolution distribution), and its error there is spatially smooth: a scale or
/// offset over a surface. The log-ratio r = log(lidar / predicted) at every LiDAR pixel is spread
/// over the image by normalised convolution at two scales, and the prediction is multiplied by
/// exp(r̄). Pixels far from any return keep the prediction (a prior weight pulls r̄ to 0 there); the
/// shape between returns is still the network's. It is a pipeline setting, not part of a model: on by default for
/// every model the node loads (`lidar_anchoring` in config/pipeline.yaml); see docs/network.md.

#include <opencv2/core.hpp>

namespace listereo {

struct LidarAnchoringOptions {
  bool enabled = true;
  // Chosen on synthetic streets 999 and 1001 with an earlier lite model, before the shipped one, and not
  // re-tuned since (docs/network.md); neither the held-out street 1000 nor the real frames were used.
  double sigma_near = 2.0;      ///< [px] Gaussian scale of the local correction (LiDAR rows are 2-5 px apart)
  double sigma_far = 24.0;      ///< [px] scale of the fallback correction, where local returns are missing
  double far_weight = 0.5;      ///< weight of the far scale relative to the near one
  double prior_weight = 1e-3;   ///< weight of "no correction": r̄ fades to 0 where returns are this sparse
  double max_log_ratio = 3.0;   ///< |r| above this (a factor of 20) is a broken return, not a bias
};

/// @param predicted CV_32FC1 [m], > 0 where predicted (0 or non-finite pixels are left as they are)
/// @param sparse    CV_32FC1 [m], 0 = no return; the same size
/// @return CV_32FC1 [m], the anchored prediction (a copy of `predicted` when disabled or without returns)
/// @throws std::invalid_argument for other types or sizes
cv::Mat anchorToLidar(const cv::Mat& predicted, const cv::Mat& sparse, const LidarAnchoringOptions& options = {});

}  // namespace listereo
