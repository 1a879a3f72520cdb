#include "dense_depth_processor.h"

#include "input_checks.h"
#include "output_messages.h"

#include <chrono>

#include "listereo/core/confidence_threshold.h"
#include <limits>
#include <stdexcept>

namespace listereo::nodelets {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

DenseDepthProcessor::DenseDepthProcessor(std::unique_ptr<net::Engine> engine, ProjectionOptions projection,
                                         AboveScanMaskOptions above_scan)
    : engine_(std::move(engine)), projection_(projection), above_scan_(above_scan) {
  if (!engine_) throw std::invalid_argument("DenseDepthProcessor: no engine");
}

void DenseDepthProcessor::setPipeline(const PipelineOptions& pipeline) {
  projection_ = pipeline.projection;
  above_scan_ = pipeline.mask_above_scan;
  engine_->setAnchored(pipeline.anchoring.enabled);
}

const DenseDepthResult& DenseDepthProcessor::process(const cv::Mat& left, const cv::Mat& right,
                                                     const PointBuffer& points, const StereoLidarRig& rig) {
  const auto t0 = Clock::now();
  projectToSparseDepth(points, rig.T_cam_lidar, rig.camera, projection_, sparse_buffer_);
  result_.timings.projection_ms = msSince(t0);
  result_.counts = sparse_buffer_.counts;
  result_.sparse = sparse_buffer_.depth;
  infer(left, right, rig.camera, horizonRow(rig.camera, rig.T_cam_lidar));
  return result_;
}

const DenseDepthResult& DenseDepthProcessor::processSparse(const cv::Mat& left, const cv::Mat& right,
                                                           const cv::Mat& sparse, const StereoCamera& camera) {
  if (sparse.type() != CV_32FC1) throw std::invalid_argument("sparse depth must be CV_32FC1 [m]");
  if (const std::string size = sparseSizeProblem(sparse.size(), camera.size); !size.empty())
    throw std::invalid_argument(size);
  result_.timings.projection_ms = 0;
  result_.sparse = sparse;
  result_.counts = ProjectionCounts{};
  result_.counts.total = result_.counts.in_image = static_cast<std::size_t>(cv::countNonZero(sparse > 0));
  infer(left, right, camera, camera.cy);  // no extrinsic here: the horizon of a level camera
  return result_;
}

void DenseDepthProcessor::infer(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera,
                                double horizon_row) {
  net::EngineOutput& out = engine_output_;
  engine_->infer(left, right, result_.sparse, camera, out);  // times its own stages
  result_.timings.engine = out.timings;
  result_.depth = out.depth;
  result_.disparity = out.disparity;
  result_.confidence = out.confidence;
  const auto t_mask = Clock::now();  // from here on CPU work on the Mats
  // Nothing constrains the network above the top ring: publish "no depth" (REP 118's NaN) there.
  cv::Mat above;
  result_.sky_fallback.clear();
  if (above_scan_.enabled && cv::countNonZero(result_.sparse) == 0) {
    // No return at all: no top ring to bound the network's guess; fall back (sky_fallback.h).
    above = sky_.maskWithoutReturns(result_.sparse.size(), horizon_row, &result_.sky_fallback);
  } else {
    above = aboveScanMask(result_.sparse, above_scan_);
    if (above_scan_.enabled) sky_.remember(above);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  result_.depth.setTo(nan, above);
  result_.disparity.setTo(nan, above);
  result_.confidence.setTo(0.f, above);
  result_.above_scan_fraction = cv::countNonZero(above) / static_cast<double>(above.total());
  // Depth at the network's ceiling means "d_max or farther" (README, "Depth range").
  const double d_max = engine_->config().d_max;
  result_.saturated_fraction =
      mask_saturated_ ? blankSaturatedDepth(result_.depth, result_.disparity, result_.confidence, d_max)
                      : cv::countNonZero(saturatedDepthMask(result_.depth, d_max)) / static_cast<double>(result_.depth.total());
  // Only a validity head's confidence is a probability to threshold; the depth spread ranks pixels, no more.
  std::size_t below_confidence = 0;
  if (confidenceIsProbability()) {
    RegionThreshold stricter;
    if (!above_scan_.enabled && above_scan_.min_confidence > 0) {
      stricter.region = aboveScanMask(result_.sparse, aboveScanRegion(above_scan_));
      stricter.min_confidence = above_scan_.min_confidence;
    }
    below_confidence = blankBelowConfidence(result_.confidence, min_confidence_, result_.depth, &result_.disparity,
                                            stricter);
  }
  result_.below_confidence_fraction = static_cast<double>(below_confidence) / static_cast<double>(result_.depth.total());
  result_.timings.mask_ms = msSince(t_mask);
}

}  // namespace listereo::nodelets
