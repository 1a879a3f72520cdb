#include "listereo/eval/listereo_method.h"

#include <filesystem>
#include <limits>

#include "listereo/net/engine.h"

namespace listereo::eval {
namespace {

class LiStereoMethod : public DepthMethod {
 public:
  LiStereoMethod(const std::string& checkpoint, const net::EngineOptions& options, const AboveScanMaskOptions& mask)
      : engine_(checkpoint, options), checkpoint_(checkpoint), mask_(mask) {
    const auto& cfg = engine_.config();
    name_ = std::string(cfg.stereo ? "listereo" : "limono") + (options.anchoring.enabled ? "" : "_raw") + ":" +
            std::filesystem::path(checkpoint).stem().string();
  }
  std::string name() const override { return name_; }
  std::string description() const override {
    const auto& cfg = engine_.config();
    const auto& meta = engine_.checkpoint().metadata;
    // The metadata's first line says what it was trained on; the trainer appends its whole config after it.
    const std::string data = meta.data.substr(0, meta.data.find('\n'));
    return std::string(cfg.stereo ? "LiStereo" : "LiMono") + " checkpoint " + checkpoint_ + " (config " + cfg.name +
           ", " + std::to_string(meta.steps) + " steps; trained on: " + (data.empty() ? "?" : data) + ") on " +
           engine_.device().str() + (engine_.anchored() ? ", anchored to its LiDAR input" : ", network output alone") +
           (mask_.enabled ? ", no depth above the scan (as the node)" : "");
  }
  cv::Mat complete(const MethodInput& in) override {
    engine_.infer(in.left, in.right, in.sparse, in.camera, out_);
    cv::Mat depth = out_.depth.clone();  // out_ is reused by the next frame
    depth.setTo(std::numeric_limits<float>::quiet_NaN(), aboveScanMask(in.sparse, mask_));
    return depth;
  }

 private:
  net::Engine engine_;
  net::EngineOutput out_;
  std::string checkpoint_, name_;
  AboveScanMaskOptions mask_;
};

}  // namespace

std::unique_ptr<DepthMethod> makeLiStereoMethod(const std::string& checkpoint, const std::string& device, int threads,
                                                bool anchored, const AboveScanMaskOptions& mask) {
  net::EngineOptions o;
  o.anchoring.enabled = anchored;
  o.device = device;
  o.threads = threads;
  return std::make_unique<LiStereoMethod>(checkpoint, o, mask);
}

}  // namespace listereo::eval
