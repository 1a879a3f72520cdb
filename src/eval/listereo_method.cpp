#include "listereo/eval/listereo_method.h"

#include <filesystem>
#include <limits>

#include "listereo/net/engine.h"
#include "listereo/net/fill_fusion.h"

namespace listereo::eval {
namespace {

// What a frame of this output holds: the node's settings for the Published output; the others keep the mask above
// the scan only (the network's depth, not the node's post-processing).
pipeline::FrameOptions frameOptionsOf(const LiStereoMethodOptions& options) {
  pipeline::FrameOptions o = options.frame;
  if (options.output == LiStereoOutput::Published) return o;
  o.pipeline.anchoring.enabled = false;
  o.mask_saturated = false;
  o.min_confidence = 0;  // no confidence threshold either: the network's output, as it comes
  o.pipeline.mask_above_scan.min_confidence = 0;
  return o;
}

class LiStereoMethod : public DepthMethod {
 public:
  LiStereoMethod(const std::string& checkpoint, const net::EngineOptions& engine_options,
                 const LiStereoMethodOptions& options)
      : processor_(std::make_unique<net::Engine>(checkpoint, engine_options), frameOptionsOf(options)),
        checkpoint_(checkpoint),
        output_(options.output) {
    name_ = outputName(output_, engine().config().stereo) + ":" + std::filesystem::path(checkpoint).stem().string();
  }
  std::string name() const override { return name_; }
  std::string description() const override {
    const auto& cfg = engine().config();
    const auto& meta = engine().checkpoint().metadata;
    const pipeline::FrameOptions& frame = processor_.options();
    // The metadata's first line says what it was trained on; the trainer appends its whole config after it.
    const std::string data = meta.data.substr(0, meta.data.find('\n'));
    return std::string(cfg.stereo ? "LiStereo" : "LiMono") + " checkpoint " + checkpoint_ + " (config " + cfg.name +
           ", " + std::to_string(meta.steps) + " steps; trained on: " + (data.empty() ? "?" : data) + ") on " +
           engine().device().str() + ", " + what() +
           (frame.pipeline.mask_above_scan.enabled ? ", no depth above the scan (as the node)" : "") +
           (frame.mask_saturated ? ", no depth at d_max (as the node with mask_saturated)" : "") +
           (processor_.minConfidence() > 0
                ? ", no depth below confidence " + std::to_string(processor_.minConfidence()) + " (as the node)"
                : "") +
           (processor_.aboveScanMinConfidence() > 0
                ? ", above the scan none below " + std::to_string(processor_.aboveScanMinConfidence()) + " (as the node)"
                : "") +
           (cfg.validity_channels > 0 ? "; confidence: its validity head" : "; confidence: the depth spread");
  }
  cv::Mat complete(const MethodInput& in) override {
    // The node's call for a sparse depth image, with the frame's horizon for the sky fallback where it has an extrinsic.
    const double horizon = in.T_cam_lidar ? pipeline::horizonRow(in.camera, *in.T_cam_lidar) : in.camera.cy;
    const pipeline::FrameResult& r = processor_.processSparse(in.left, in.right, in.sparse, in.camera, horizon);
    const net::EngineOutput& out = processor_.engineOutput();
    weights_ = CandidateWeights{};
    // Clones: the processor reuses its Mats on the next frame.
    if (output_ == LiStereoOutput::Network) {
      confidence_ = disparity_ = cv::Mat();
      if (out.depth_network.empty()) return r.depth.clone();  // no fill fusion stage: the network's own is the fused
      weights_.names = net::fillFusionCandidates();
      for (const cv::Mat& w : out.fill_weights) weights_.maps.push_back(w.clone());
      cv::Mat depth = out.depth_network.clone();
      depth.setTo(std::numeric_limits<float>::quiet_NaN(), r.above_scan);  // the processor's mask, sky fallback included
      return depth;
    }
    confidence_ = r.confidence.clone();
    disparity_ = r.disparity.clone();
    return r.depth.clone();
  }
  CandidateWeights candidateWeights() const override { return weights_; }
  cv::Mat confidence() const override { return confidence_; }
  cv::Mat disparity() const override { return disparity_; }

 private:
  // Which output this is, in words (fill_fusion_channels > 0: the model has the fill fusion stage).
  std::string what() const {
    const bool stage = engine().config().fill_fusion_channels > 0;
    switch (output_) {
      case LiStereoOutput::Published:
        return engine().anchored() ? "as the node publishes it: anchored to its LiDAR input"
                                  : "as the node publishes it: the pipeline has anchoring off";
      case LiStereoOutput::Fused:
        return stage ? "its final output (the fill fusion of the network with nearest fill and IP-Basic), not anchored"
                     : "its final output, not anchored (no fill fusion stage: the network's own)";
      case LiStereoOutput::Network:
        return stage ? "the network's own depth before its fill fusion stage, not anchored"
                     : "the network's own depth, not anchored (this model has no fill fusion stage: "
                       "the same as its fused output)";
    }
    return "";
  }

  const net::Engine& engine() const { return processor_.engine(); }

  pipeline::FrameProcessor processor_;  // the node's, with the node's settings for this output
  std::string checkpoint_, name_;
  LiStereoOutput output_;
  CandidateWeights weights_;
  cv::Mat confidence_, disparity_;
};

}  // namespace

std::string outputName(LiStereoOutput output, bool stereo) {
  const std::string base = stereo ? "listereo" : "limono";
  switch (output) {
    case LiStereoOutput::Published: return base;
    case LiStereoOutput::Fused: return base + "_fused";
    case LiStereoOutput::Network: return base + "_net";
  }
  return base;
}

std::unique_ptr<DepthMethod> makeLiStereoMethod(const std::string& checkpoint, const LiStereoMethodOptions& options) {
  net::EngineOptions o;
  o.anchoring = options.frame.pipeline.anchoring;  // the processor turns it off for the other outputs
  o.device = options.device;
  o.threads = options.threads;
  o.precision = options.precision;
  o.network_stages = options.output == LiStereoOutput::Network;
  return std::make_unique<LiStereoMethod>(checkpoint, o, options);
}

}  // namespace listereo::eval
