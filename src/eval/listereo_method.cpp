#include "listereo/eval/listereo_method.h"

#include <filesystem>
#include <limits>

#include "listereo/core/confidence_threshold.h"
#include "listereo/net/engine.h"
#include "listereo/net/fill_fusion.h"

namespace listereo::eval {
namespace {

class LiStereoMethod : public DepthMethod {
 public:
  LiStereoMethod(const std::string& checkpoint, const net::EngineOptions& engine, const LiStereoMethodOptions& options)
      : engine_(checkpoint, engine),
        checkpoint_(checkpoint),
        output_(options.output),
        mask_(options.mask),
        // As the node: only a validity head's confidence is thresholded, and only in the published output.
        min_confidence_(options.output == LiStereoOutput::Published && engine_.config().validity_channels > 0
                            ? options.min_confidence
                            : 0),
        above_min_confidence_(options.output == LiStereoOutput::Published && engine_.config().validity_channels > 0 &&
                                      !options.mask.enabled
                                  ? options.mask.min_confidence
                                  : 0) {
    name_ = outputName(output_, engine_.config().stereo) + ":" + std::filesystem::path(checkpoint).stem().string();
  }
  std::string name() const override { return name_; }
  std::string description() const override {
    const auto& cfg = engine_.config();
    const auto& meta = engine_.checkpoint().metadata;
    // The metadata's first line says what it was trained on; the trainer appends its whole config after it.
    const std::string data = meta.data.substr(0, meta.data.find('\n'));
    return std::string(cfg.stereo ? "LiStereo" : "LiMono") + " checkpoint " + checkpoint_ + " (config " + cfg.name +
           ", " + std::to_string(meta.steps) + " steps; trained on: " + (data.empty() ? "?" : data) + ") on " +
           engine_.device().str() + ", " + what() + (mask_.enabled ? ", no depth above the scan (as the node)" : "") +
           (min_confidence_ > 0 ? ", no depth below confidence " + std::to_string(min_confidence_) + " (as the node)"
                                : "") +
           (above_min_confidence_ > 0
                ? ", above the scan none below " + std::to_string(above_min_confidence_) + " (as the node)"
                : "") +
           (cfg.validity_channels > 0 ? "; confidence: its validity head" : "; confidence: the depth spread");
  }
  cv::Mat complete(const MethodInput& in) override {
    engine_.infer(in.left, in.right, in.sparse, in.camera, out_);
    // Clones: out_ is reused by the next frame.
    const bool network = output_ == LiStereoOutput::Network && !out_.depth_network.empty();
    cv::Mat depth = (network ? out_.depth_network : out_.depth).clone();
    weights_ = CandidateWeights{};
    if (output_ == LiStereoOutput::Network && !out_.fill_weights.empty()) {
      weights_.names = net::fillFusionCandidates();
      for (const cv::Mat& w : out_.fill_weights) weights_.maps.push_back(w.clone());
    }
    depth.setTo(std::numeric_limits<float>::quiet_NaN(), aboveScanMask(in.sparse, mask_));
    confidence_ = output_ == LiStereoOutput::Network ? cv::Mat() : out_.confidence.clone();
    RegionThreshold stricter;
    if (above_min_confidence_ > 0) {
      stricter.region = aboveScanMask(in.sparse, aboveScanRegion(mask_));
      stricter.min_confidence = above_min_confidence_;
    }
    blankBelowConfidence(out_.confidence, min_confidence_, depth, nullptr, stricter);
    return depth;
  }
  CandidateWeights candidateWeights() const override { return weights_; }
  cv::Mat confidence() const override { return confidence_; }

 private:
  // Which output this is, in words (fill_fusion_channels > 0: the model has the fill fusion stage).
  std::string what() const {
    const bool stage = engine_.config().fill_fusion_channels > 0;
    switch (output_) {
      case LiStereoOutput::Published:
        return engine_.anchored() ? "as the node publishes it: anchored to its LiDAR input"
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

  net::Engine engine_;
  net::EngineOutput out_;
  std::string checkpoint_, name_;
  LiStereoOutput output_;
  AboveScanMaskOptions mask_;
  double min_confidence_, above_min_confidence_;
  CandidateWeights weights_;
  cv::Mat confidence_;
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
  o.anchoring = options.anchoring;
  o.anchoring.enabled = options.output == LiStereoOutput::Published && options.anchoring.enabled;
  o.device = options.device;
  o.threads = options.threads;
  o.precision = options.precision;
  o.network_stages = options.output == LiStereoOutput::Network;
  return std::make_unique<LiStereoMethod>(checkpoint, o, options);
}

}  // namespace listereo::eval
