#pragma once
/// @file The network as the Engine runs it: a copy of a trained LiStereoNet with BatchNorm folded into
/// the convolutions, parameters channels-last (NHWC) and, where the CPU has bfloat16 dot products, in
/// bfloat16. The trained module (and so the checkpoint) is left as it is.

#include <string>

#include <torch/torch.h>

#include "listereo/net/listereo_net.h"

namespace listereo::net {

enum class Precision { float32, bfloat16 };

/// Whether this CPU has native bfloat16 dot products (avx512_bf16 or amx_bf16 among the /proc/cpuinfo
/// flags). Without them oneDNN does not take bfloat16 and LibTorch's fallback is slower than float32.
bool cpuHasBfloat16();

/// "auto" (bfloat16 on a CPU where cpuHasBfloat16(), float32 elsewhere and on CUDA), "float32" or "bfloat16".
/// @throws std::invalid_argument for another name
Precision resolvePrecision(const std::string& name, const torch::Device& device);
std::string toString(Precision precision);

/// How the copy is laid out.
struct InferenceLayout {
  bool channels_last = true;  ///< NHWC parameters (and, fed NHWC inputs, activations) with BatchNorm folded
  Precision precision = Precision::float32;
};

/// A copy of `model` (eval mode, on its device) laid out as `layout` says. The disparity bins stay float32:
/// the forward takes the softmax and the soft argmax in float32 whatever the precision of the layers.
/// The global RNG is left untouched (the copy is built without drawing initial weights from it).
LiStereoNet inferenceCopy(const LiStereoNet& model, const InferenceLayout& layout);

}  // namespace listereo::net
