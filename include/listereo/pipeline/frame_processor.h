#pragma once
/// @file One frame of the pipeline the vehicle runs, ROS-free: the scan's projection into the left
/// camera, the LiStereo network (Engine, with its LiDAR anchoring), the masks (above the scan, with
/// the sky fallback; saturation; min_confidence) and the stage times (stereo_image_proc's
/// "processor"). The nodelet publishes its result; listereo_eval's LiStereo methods and listereo_bench
/// run the same object, so an offline figure is the figure of what the node publishes.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "listereo/core/pipeline_options.h"
#include "listereo/core/projection.h"
#include "listereo/core/stereo_camera.h"
#include "listereo/core/stereo_lidar_rig.h"
#include "listereo/net/engine.h"
#include "listereo/pipeline/sky_fallback.h"

namespace listereo::pipeline {

/// The node's settings that decide what a frame's outputs hold (its run-time parameters).
struct FrameOptions {
  /// The projection ranges, the LiDAR anchoring and the mask above the scan; `sync` is the
  /// synchronizer's, not a frame's.
  PipelineOptions pipeline;
  /// NaN (not d_max) where the network saturates (saturation_mask.h); off by default: the evaluation
  /// counts a NaN as a miss, and d_max is close for most saturated pixels (README, "Depth range").
  bool mask_saturated = false;
  /// NaN depth and disparity where the confidence is below it (core/confidence_threshold.h); the
  /// confidence stays as it is. 0 = off; off too for a model without a validity head (FrameProcessor::
  /// confidenceIsProbability), as is the pipeline's mask_above_scan_min_confidence.
  double min_confidence = kDefaultMinConfidence;
};

/// [ms] per stage, in the order they run (FusionStats' fields of the same names).
struct StageTimes {
  double projection_ms = 0;   ///< the scan -> sparse depth (0 for a given sparse image)
  net::EngineTimings engine;  ///< preprocessing, network, confidence, output, anchoring
  double mask_ms = 0;         ///< the masks: above the scan, saturation, min_confidence
};

struct FrameResult {
  cv::Mat sparse;      ///< CV_32FC1 [m], 0 = none: the projected scan (or the given sparse image)
  cv::Mat depth;       ///< CV_32FC1 [m] in (0, d_max]; NaN where blanked (above the scan, saturated, low confidence)
  cv::Mat disparity;   ///< CV_32FC1 [px], NaN where depth is
  cv::Mat confidence;  ///< CV_32FC1 [0,1], 0 above the scan and where saturated (blanked); kept below min_confidence
  cv::Mat above_scan;  ///< CV_8UC1, 255 = blanked above the scan (or by the sky fallback); all 0 with the mask off
  double above_scan_fraction = 0;        ///< [0,1] share of the pixels blanked above the scan
  std::string sky_fallback;              ///< empty, or what bounded the mask of a frame without returns
  double saturated_fraction = 0;         ///< [0,1] share of the pixels at d_max (blanked with mask_saturated)
  double below_confidence_fraction = 0;  ///< [0,1] share blanked for a confidence below min_confidence
  ProjectionCounts counts;
  StageTimes times;
};

class FrameProcessor {
 public:
  /// The Engine's anchoring follows options.pipeline.anchoring.enabled.
  /// @throws std::invalid_argument without an engine
  FrameProcessor(std::unique_ptr<net::Engine> engine, const FrameOptions& options = {});

  /// Projects `points` (p_cam = rig.T_cam_lidar * p_lidar) into the left camera, then infers.
  /// @throws std::invalid_argument for images that do not match the camera size.
  const FrameResult& process(const cv::Mat& left, const cv::Mat& right, const PointBuffer& points,
                             const StereoLidarRig& rig);

  /// The same for a LiDAR given as a sparse depth image (CV_32FC1 [m], 0 = none, of the camera's size).
  /// @param horizon_row [px] for the sky fallback (horizonRow): without an extrinsic, camera.cy (a level camera)
  const FrameResult& processSparse(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                                   const StereoCamera& camera);
  const FrameResult& processSparse(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                                   const StereoCamera& camera, double horizon_row);

  /// From the next frame on (the node's dynamic_reconfigure).
  void setOptions(const FrameOptions& options);
  const FrameOptions& options() const { return options_; }

  const net::Engine& engine() const { return *engine_; }
  /// Whether the model's confidence is a probability (a validity head): only then do min_confidence and
  /// mask_above_scan_min_confidence apply; the depth spread of a model without one is never thresholded.
  bool confidenceIsProbability() const { return engine_->config().validity_channels > 0; }
  /// The confidence thresholds in force, 0 where off: FrameOptions::min_confidence everywhere, and the pipeline's
  /// mask_above_scan_min_confidence above the top ring while the mask itself is off; both only with a validity head.
  double minConfidence() const { return confidenceIsProbability() ? options_.min_confidence : 0; }
  double aboveScanMinConfidence() const {
    const AboveScanMaskOptions& above_scan = options_.pipeline.mask_above_scan;
    return confidenceIsProbability() && !above_scan.enabled ? above_scan.min_confidence : 0;
  }
  /// The Engine itself, e.g. for the online adapter to publish weights into (Engine::publish).
  net::Engine& engine() { return *engine_; }
  /// The Engine's output of the last frame: its depth, disparity and confidence are the result's (masked in
  /// place), its network stages (EngineOptions::network_stages) as the network gave them. Reused by the next frame.
  const net::EngineOutput& engineOutput() const { return engine_output_; }

 private:
  void infer(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera, double horizon_row);

  std::unique_ptr<net::Engine> engine_;
  FrameOptions options_;
  SparseDepth sparse_buffer_;        // reused per frame
  net::EngineOutput engine_output_;  // reused per frame
  FrameResult result_;
  SkyFallback sky_;
};

}  // namespace listereo::pipeline
