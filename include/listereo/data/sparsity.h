#pragma once
/// @file Level of sparsity (LoS) subsampling and the held-out-LiDAR split.
///
/// Both decide per pixel with a hash of (seed, row, column), not with a running random stream,
/// so a pixel's fate does not depend on how many other pixels are valid or on the order of
/// evaluation, and results are identical on every platform.

#include <cstdint>

#include <opencv2/core.hpp>

namespace listereo::data {

/// Uniform in [0,1) from (seed, row, col): splitmix64 of the packed key.
double pixelHash(std::uint64_t seed, int row, int col);

/// LoS (the paper's Fig. 4b): keeps each valid sparse pixel with probability `keep` in [0,1].
/// @param sparse CV_32FC1 [m], 0 = none @return a copy with the dropped pixels set to 0
cv::Mat subsampleSparse(const cv::Mat& sparse, double keep, std::uint64_t seed);

/// The held-out-LiDAR protocol for data without ground truth: a fixed `held_fraction` of the
/// valid sparse pixels is withheld from the input and used as the target.
struct HeldOutSplit {
  cv::Mat input;   ///< CV_32FC1 [m]: the pixels the method may see
  cv::Mat target;  ///< CV_32FC1 [m]: the withheld pixels, 0 elsewhere
};
HeldOutSplit holdOutSparse(const cv::Mat& sparse, double held_fraction = 0.2, std::uint64_t seed = 20181001);

}  // namespace listereo::data
