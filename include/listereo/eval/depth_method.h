#pragma once
/// @file A depth-completion method as the evaluator sees it: stereo pair + sparse depth in,
/// dense depth out. The classical baselines and LiStereo checkpoints implement it.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"

namespace listereo::eval {

struct MethodInput {
  const cv::Mat& left;    ///< CV_8UC3 BGR, rectified
  const cv::Mat& right;   ///< CV_8UC3 BGR, rectified
  const cv::Mat& sparse;  ///< CV_32FC1 [m], 0 = none (after LoS subsampling / hold-out)
  const StereoCamera& camera;
  /// p_cam = T_cam_lidar * p_lidar where the frame has a LiDAR extrinsic (the horizon of a frame without returns,
  /// pipeline/sky_fallback.h); null: none (a level camera is assumed).
  const Eigen::Isometry3d* T_cam_lidar = nullptr;
};

/// Per-pixel weights a method's fusion stage gave each of its candidates.
struct CandidateWeights {
  std::vector<std::string> names;  ///< e.g. network, nearest, ip_basic
  std::vector<cv::Mat> maps;       ///< CV_32FC1 per name, of the image's size, in [0, 1], summing to 1 per pixel
};

class DepthMethod {
 public:
  virtual ~DepthMethod() = default;
  /// Short identifier used in tables, file names and --methods (e.g. "ip_basic").
  virtual std::string name() const = 0;
  /// One line for the report: what it is and its settings.
  virtual std::string description() const = 0;
  /// Dense depth CV_32FC1 [m]; 0 or NaN where the method gives nothing (counted as misses).
  virtual cv::Mat complete(const MethodInput& in) = 0;
  /// The weights of the last complete() call; empty for a method without a learned fusion stage.
  virtual CandidateWeights candidateWeights() const { return {}; }
  /// CV_32FC1 of the last complete() call, the confidence the method publishes with its depth (the node's
  /// confidence image); empty for a method without one.
  virtual cv::Mat confidence() const { return {}; }
  /// CV_32FC1 [px] of the last complete() call, the disparity the method publishes with its depth (the node's
  /// disparity message, NaN where no depth); empty for a method without one.
  virtual cv::Mat disparity() const { return {}; }
};

/// The built-in classical methods by name: "nearest" (nearest-neighbour fill), "ip_basic"
/// (IP-Basic fast with extrapolation), "ip_basic_noextrap", "sgbm" and "sgbm_hh" (stereo only), and the
/// classical fusions "fusion_range" and "fusion_disagree" (baselines/classical_fusion.h).
/// @throws std::invalid_argument for an unknown name, listing the known ones.
std::unique_ptr<DepthMethod> makeBaseline(const std::string& name);
std::vector<std::string> baselineNames();

}  // namespace listereo::eval
