#pragma once
// Tiny synthetic training data and a tiny model for the trainer's tests: a textured fronto-parallel
// plane seen by a rectified pair, its LiDAR returns on a sparse grid, and its ground truth.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/data/sample_cache.h"
#include "listereo/data/sample_set.h"
#include "listereo/net/model_config.h"
#include "../common/tiny_model.h"

namespace listereo::test {

namespace fs = std::filesystem;

/// A fresh folder under /tmp, removed at the end of the scope.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("listereo_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

/// A plane at `depth` [m] (disparity f*B/depth = 100/depth px), random texture, LiDAR returns on
/// every 4th row and 3rd column of the lower part, dense ground truth when asked.
inline data::TrainingSample planeSample(int seed, double depth, bool with_gt, int rows = 72, int cols = 288) {
  data::TrainingSample s;
  s.stamp_ns = 1'000'000'000LL * (seed + 1);
  s.camera.fx = s.camera.fy = 200;
  s.camera.cx = cols / 2.0;
  s.camera.cy = rows / 2.0;
  s.camera.baseline = 0.5;
  s.camera.size = {cols, rows};
  const int d = static_cast<int>(std::lround(s.camera.focalBaseline() / depth));
  cv::Mat wide(rows, cols + d, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed) + 1);
  cv::Mat noise(rows / 4 + 1, (cols + d) / 4 + 1, CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::resize(noise, wide, wide.size(), 0, 0, cv::INTER_LINEAR);
  s.left = wide(cv::Rect(0, 0, cols, rows)).clone();  // x_right = x_left - d: right(x - d) = left(x)
  s.right = wide(cv::Rect(d, 0, cols, rows)).clone();
  s.sparse = cv::Mat::zeros(rows, cols, CV_32FC1);
  for (int r = rows / 3; r < rows; r += 4)
    for (int c = (r / 4) % 3; c < cols; c += 3) s.sparse.at<float>(r, c) = static_cast<float>(depth);
  if (with_gt) s.gt = cv::Mat(rows, cols, CV_32FC1, cv::Scalar(depth));
  return s;
}

/// `n` samples at depths 8..20 m in one cache file.
inline data::SampleSet planeSet(const std::string& file, int n, bool with_gt, int first_seed = 0) {
  data::SampleSet set;
  set.add(data::SampleCache::openOrBuild(file, "planes " + std::to_string(n) + " " + std::to_string(first_seed),
                                         [&](const data::SampleCache::Sink& sink) {
                                           for (int i = 0; i < n; ++i)
                                             sink(planeSample(first_seed + i, 8.0 + (i * 5) % 13, with_gt));
                                         }));
  return set;
}

}  // namespace listereo::test
