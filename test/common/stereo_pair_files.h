#pragma once
// Real-stereo-pair folders for tests (data/stereo_pair_folder.h), generated: a textured
// fronto-parallel plane seen by a rectified rig (fx 200 px, B 0.5 m: f*B = 100 px*m), written as
// image files with a calibration YAML. Nothing is copied from shared data sets.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/util/atomic_file.h"
#include "listereo/util/image_file.h"

namespace listereo::test {

inline constexpr double kPairFocalBaseline = 100.0;  // [px*m]
inline const std::string kPairCalibration = "fx: 200\nbaseline: 0.5\nrectified: true\n";

/// Left and right BGR images of a plane at `depth` [m]: right(x - d) = left(x), d = 100 / depth px.
/// `vertical_shift` [px] moves the right image down: a pair that is not rectified.
inline std::pair<cv::Mat, cv::Mat> planePair(int seed, double depth, cv::Size size = {288, 72}, int vertical_shift = 0) {
  const int d = static_cast<int>(std::lround(kPairFocalBaseline / depth));
  cv::Mat noise(size.height / 4 + 4, (size.width + d) / 4 + 1, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed) + 7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat wide;
  cv::resize(noise, wide, cv::Size(size.width + d, size.height + 16), 0, 0, cv::INTER_LINEAR);
  const cv::Mat left = wide(cv::Rect(0, 8, size.width, size.height)).clone();
  const cv::Mat right = wide(cv::Rect(d, 8 - vertical_shift, size.width, size.height)).clone();
  return {left, right};
}

/// `n` pairs as DIR/left/pair_K.png + DIR/right/pair_K.png with DIR/stereo_pairs.yaml; depths 8..20 m.
inline void writePairFolder(const std::string& dir, int n, int first_seed = 0, cv::Size size = {288, 72}) {
  std::filesystem::create_directories(dir + "/left");
  std::filesystem::create_directories(dir + "/right");
  for (int k = 0; k < n; ++k) {
    const auto [left, right] = planePair(first_seed + k, 8.0 + (k * 5) % 13, size);
    const std::string name = "pair_" + std::to_string(k) + ".png";
    util::writeImageFile(dir + "/left/" + name, left);
    util::writeImageFile(dir + "/right/" + name, right);
  }
  util::writeFileAtomically(dir + "/stereo_pairs.yaml", kPairCalibration);
}

}  // namespace listereo::test
