#include "listereo/net/inference_copy.h"

#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <ATen/CPUGeneratorImpl.h>

#include "listereo/net/weight_transfer.h"

namespace listereo::net {

bool cpuHasBfloat16() {
  static const bool has = [] {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("flags", 0) != 0) continue;
      std::istringstream flags(line.substr(line.find(':') + 1));
      for (std::string f; flags >> f;)
        if (f == "avx512_bf16" || f == "amx_bf16") return true;
      return false;  // the first CPU's flags stand for all
    }
    return false;
  }();
  return has;
}

Precision resolvePrecision(const std::string& name, const torch::Device& device) {
  if (name == "float32") return Precision::float32;
  if (name == "bfloat16") return Precision::bfloat16;
  if (name == "auto") return device.is_cpu() && cpuHasBfloat16() ? Precision::bfloat16 : Precision::float32;
  throw std::invalid_argument("precision '" + name + "' is not one of auto, float32, bfloat16");
}

std::string toString(Precision p) { return p == Precision::bfloat16 ? "bfloat16" : "float32"; }

namespace {

// Constructing a LiStereoNet, and each folded convolution, draws initial weights from the global
// generator; a caller seeding it for its own draws should not see the Engine's copy consume them.
class KeepGlobalRng {
 public:
  KeepGlobalRng() : gen_(at::detail::getDefaultCPUGenerator()) {
    std::lock_guard<std::mutex> lock(gen_.mutex());  // only here: the draws in between take it
    state_ = gen_.get_state();
  }
  ~KeepGlobalRng() {
    std::lock_guard<std::mutex> lock(gen_.mutex());
    gen_.set_state(state_);
  }

 private:
  at::Generator gen_;
  torch::Tensor state_;
};

void foldAll(torch::nn::Module& module) {
  for (const auto& m : module.modules(/*include_self=*/false))
    if (auto* layer = m->as<ConvLayerImpl>()) layer->foldBatchNorm();
}

}  // namespace

LiStereoNet inferenceCopy(const LiStereoNet& model, const InferenceLayout& layout) {
  KeepGlobalRng keep_rng;
  LiStereoNet copy(model->config());
  torch::NoGradGuard no_grad;
  const torch::Device device = model->bins().device();
  copy->to(device);
  const WeightTransfer transfer = copyMatchingWeights(model, copy);
  if (!transfer.kept.empty() || !transfer.dropped.empty())  // the same config: every tensor has its twin
    throw std::logic_error("inferenceCopy: the network's tensors do not match its own config's");
  copy->eval();
  if (layout.channels_last) foldAll(*copy);
  const auto format = layout.channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  const auto dtype = layout.precision == Precision::bfloat16 ? torch::kBFloat16 : torch::kFloat32;
  // Parameters, and BatchNorm's running statistics where it is not folded (LibTorch's CPU batch_norm
  // takes one dtype); the disparity bins, the only other buffer, stay float32.
  for (auto& p : copy->parameters())
    p.set_data(p.dim() == 4 ? p.to(dtype).contiguous(format) : p.to(dtype));
  for (const auto& m : copy->modules(/*include_self=*/false))
    if (auto* bn = m->as<torch::nn::BatchNorm2dImpl>())
      for (auto& b : bn->buffers())
        if (b.is_floating_point()) b.set_data(b.to(dtype));
  return copy;
}

}  // namespace listereo::net
