#include "listereo/pipeline/frame_processor.h"

#include <chrono>
#include <limits>
#include <stdexcept>

#include "listereo/core/confidence_threshold.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/pipeline/input_checks.h"
#include "listereo/pipeline/saturation_mask.h"
#include "listereo/pipeline/stage_time.h"

namespace listereo::pipeline {

FrameProcessor::FrameProcessor(std::unique_ptr<net::Engine> engine, const FrameOptions& options)
    : engine_(std::move(engine)) {
  if (!engine_) throw std::invalid_argument("FrameProcessor: no engine");
  setOptions(options);
}

void FrameProcessor::setOptions(const FrameOptions& options) {
  options_ = options;
  engine_->setAnchored(options.pipeline.anchoring.enabled);
}

const FrameResult& FrameProcessor::process(const cv::Mat& left, const cv::Mat& right, const PointBuffer& points,
                                           const StereoLidarRig& rig) {
  const auto t0 = std::chrono::steady_clock::now();
  projectToSparseDepth(points, rig.T_cam_lidar, rig.camera, options_.pipeline.projection, sparse_buffer_);
  result_.times.projection_ms = msSince(t0);
  result_.counts = sparse_buffer_.counts;
  result_.sparse = sparse_buffer_.depth;
  infer(left, right, rig.camera, horizonRow(rig.camera, rig.T_cam_lidar));
  return result_;
}

const FrameResult& FrameProcessor::processSparse(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                                                 const StereoCamera& camera) {
  return processSparse(left, right, sparse, camera, camera.cy);  // no extrinsic: the horizon of a level camera
}

const FrameResult& FrameProcessor::processSparse(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                                                 const StereoCamera& camera, double horizon_row) {
  if (sparse.type() != CV_32FC1) throw std::invalid_argument("sparse depth must be CV_32FC1 [m]");
  if (const std::string size = sparseSizeProblem(sparse.size(), camera.size); !size.empty())
    throw std::invalid_argument(size);
  result_.times.projection_ms = 0;
  result_.sparse = sparse;
  result_.counts = ProjectionCounts{};
  result_.counts.total = result_.counts.in_image = static_cast<std::size_t>(cv::countNonZero(sparse > 0));
  infer(left, right, camera, horizon_row);
  return result_;
}

void FrameProcessor::infer(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera, double horizon_row) {
  net::EngineOutput& out = engine_output_;
  engine_->infer(left, right, result_.sparse, camera, out);  // times its own stages
  result_.times.engine = out.timings;
  result_.depth = out.depth;  // the Engine's Mats, masked in place: no copy per frame
  result_.disparity = out.disparity;
  result_.confidence = out.confidence;
  const auto t_mask = std::chrono::steady_clock::now();  // from here on CPU work on the Mats
  // Nothing constrains the network above the top ring: publish "no depth" (REP 118's NaN) there.
  const AboveScanMaskOptions& above_scan = options_.pipeline.mask_above_scan;
  result_.sky_fallback.clear();
  if (above_scan.enabled && cv::countNonZero(result_.sparse) == 0) {
    // No return at all: no top ring to bound the network's guess; fall back (sky_fallback.h).
    result_.above_scan = sky_.maskWithoutReturns(result_.sparse.size(), horizon_row, &result_.sky_fallback);
  } else {
    result_.above_scan = aboveScanMask(result_.sparse, above_scan);
    if (above_scan.enabled) sky_.remember(result_.above_scan);
  }
  const cv::Mat& above = result_.above_scan;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  result_.depth.setTo(nan, above);
  result_.disparity.setTo(nan, above);
  result_.confidence.setTo(0.f, above);
  const double pixels = static_cast<double>(result_.depth.total());
  result_.above_scan_fraction = cv::countNonZero(above) / pixels;
  // Depth at the network's ceiling means "d_max or farther" (README, "Depth range").
  const double d_max = engine_->config().d_max;
  result_.saturated_fraction =
      options_.mask_saturated ? blankSaturatedDepth(result_.depth, result_.disparity, result_.confidence, d_max)
                              : cv::countNonZero(saturatedDepthMask(result_.depth, d_max)) / pixels;
  // Only a validity head's confidence is a probability to threshold; the depth spread ranks pixels, no more.
  RegionThreshold stricter;  // above the top ring only the stereo constrains the network: more evidence needed
  if (aboveScanMinConfidence() > 0) {
    stricter.region = aboveScanMask(result_.sparse, aboveScanRegion(above_scan));
    stricter.min_confidence = aboveScanMinConfidence();
  }
  result_.below_confidence_fraction =
      static_cast<double>(blankBelowConfidence(result_.confidence, minConfidence(), result_.depth,
                                               &result_.disparity, stricter)) /
      pixels;
  result_.times.mask_ms = msSince(t_mask);
}

}  // namespace listereo::pipeline
