#pragma once
/// @file The ROS-free work of one frame of the dense-depth nodelet: sparse projection of the
/// scan, the LiStereo network, and the per-stage timings (stereo_image_proc's "processor").

#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/pipeline_options.h"
#include "listereo/core/projection.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/core/stereo_camera.h"
#include "listereo/core/stereo_lidar_rig.h"
#include "listereo/net/engine.h"
#include "sky_fallback.h"

namespace listereo::nodelets {

/// [ms] per stage, in the order they run (FusionStats' fields of the same names).
struct ProcessorTimings {
  double projection_ms = 0;  ///< the scan -> sparse depth (0 for a given sparse image)
  net::EngineTimings engine;  ///< preprocessing, network, confidence, output, anchoring
  double mask_ms = 0;        ///< blanking above the scan (and, with mask_saturated, at d_max)
};

struct DenseDepthResult {
  cv::Mat sparse;      ///< CV_32FC1 [m], 0 = none: the projected scan (or the given sparse image)
  cv::Mat depth;       ///< CV_32FC1 [m] in (0, d_max], NaN above the scan (when masked) and at d_max (mask_saturated)
  cv::Mat disparity;   ///< CV_32FC1 [px], NaN where depth is (also below min_confidence)
  cv::Mat confidence;  ///< CV_32FC1 [0,1], 0 where depth is NaN
  double above_scan_fraction = 0;  ///< [0,1] share of the pixels blanked above the scan
  std::string sky_fallback;  ///< empty, or what bounded the mask of a frame without returns (sky_fallback.h)
  double saturated_fraction = 0;   ///< [0,1] share of the pixels at the network's d_max (blanked with mask_saturated)
  double below_confidence_fraction = 0;  ///< [0,1] share of the pixels blanked for a confidence below min_confidence
  ProjectionCounts counts;
  ProcessorTimings timings;
};

class DenseDepthProcessor {
 public:
  /// @param above_scan which pixels above the LiDAR's top ring to blank in the outputs (core/scan_coverage.h)
  DenseDepthProcessor(std::unique_ptr<net::Engine> engine, ProjectionOptions projection,
                      AboveScanMaskOptions above_scan = {});

  /// Projects `points` (p_cam = rig.T_cam_lidar * p_lidar) into the left camera, then infers.
  /// @throws std::invalid_argument for images that do not match the camera size.
  const DenseDepthResult& process(const cv::Mat& left, const cv::Mat& right, const PointBuffer& points,
                                  const StereoLidarRig& rig);

  /// The same for data whose LiDAR comes as a sparse depth image (CV_32FC1 [m], 0 = none).
  const DenseDepthResult& processSparse(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                                        const StereoCamera& camera);

  /// Publish NaN (not d_max) where the network saturates (blankSaturatedDepth); off by default: the
  /// evaluation counts a NaN as a miss, and d_max is close for most saturated pixels (README, "Depth range").
  void setMaskSaturated(bool mask) { mask_saturated_ = mask; }
  /// NaN depth and disparity where the confidence is below `min_confidence` (core/confidence_threshold.h); the
  /// confidence stays published as it is. 0 = off; off as well for a model without a validity head.
  void setMinConfidence(double min_confidence) { min_confidence_ = min_confidence; }
  /// Whether the model's confidence is a probability (a validity head): only then do min_confidence and
  /// mask_above_scan_min_confidence apply; the depth spread of a model without one is never thresholded.
  bool confidenceIsProbability() const { return engine_->config().validity_channels > 0; }
  /// From the next frame on: the projection ranges, the LiDAR anchoring and the mask above the scan
  /// (the node's run-time parameters); the sync part is the synchronizer's, fixed at start-up.
  void setPipeline(const PipelineOptions& pipeline);

  const net::Engine& engine() const { return *engine_; }
  /// The Engine itself, e.g. for the online adapter to publish weights into (Engine::publish).
  net::Engine& engine() { return *engine_; }
  const ProjectionOptions& projection() const { return projection_; }

 private:
  /// @param horizon_row [px] for the mask of a frame without returns (sky_fallback.h)
  void infer(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera, double horizon_row);

  std::unique_ptr<net::Engine> engine_;
  ProjectionOptions projection_;
  AboveScanMaskOptions above_scan_;
  bool mask_saturated_ = false;
  double min_confidence_ = 0;
  SparseDepth sparse_buffer_;       // reused per frame
  net::EngineOutput engine_output_;  // reused per frame
  DenseDepthResult result_;
  SkyFallback sky_;
};

}  // namespace listereo::nodelets
