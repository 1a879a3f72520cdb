// This CPU's throughput for one 3x3 convolution, as LibTorch/oneDNN gives it: NCHW vs channels-last
// (NHWC), float32 vs bfloat16, forward (batch 1, the lite network's widths at 1/8, 1/4, 1/2 of a KITTI
// frame) and forward + backward (batch 4, the same widths at 1/8, 1/4, 1/2 of a 256x1024 training crop).
// The network's figures are stated as fractions of these (docs/experiments.md, "Channels-last, folded
// BatchNorm, bfloat16").
#include <string>
#include <vector>

#include <torch/torch.h>

#include "bench_registry.h"
#include "listereo/net/inference_copy.h"

namespace listereo::bench {
namespace {

struct Shape {
  int64_t channels, height, width;
  std::string tag() const {
    return "c" + std::to_string(channels) + "_" + std::to_string(height) + "x" + std::to_string(width);
  }
};

const std::vector<Shape> kForwardShapes{{64, 47, 156}, {32, 94, 311}, {16, 188, 621}};  // 1/8, 1/4, 1/2 of 1242x375
const std::vector<Shape> kBackwardShapes{{64, 32, 128}, {32, 64, 256}, {16, 128, 512}};  // of 256x1024
constexpr int64_t kBackwardBatch = 4;

// Without native bf16 (cpuHasBfloat16) LibTorch falls back to a generic bfloat16 convolution that is
// slower than float32: fewer runs keep these cases short.
constexpr int kEmulatedMaxRuns = 3;

Result convPeak(const Context& ctx, bool backward, bool channels_last, bool bf16) {
  torch::set_num_threads(2);
  torch::manual_seed(0);
  const auto format = channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  const auto dtype = bf16 ? torch::kBFloat16 : torch::kFloat32;
  const int64_t batch = backward ? kBackwardBatch : 1;
  const std::vector<Shape>& shapes = backward ? kBackwardShapes : kForwardShapes;
  const int runs = std::min(ctx.runs, bf16 && !net::cpuHasBfloat16() ? kEmulatedMaxRuns : 20);

  Result r;
  r.name = std::string("conv_peak_") + (backward ? "backward" : "forward") + (channels_last ? "_nhwc" : "_nchw") +
           (bf16 ? "_bf16" : "_fp32");
  r.threads = 2;
  double total_gflop = 0;
  std::vector<double> sum_ms(runs, 0.0);
  for (const Shape& s : shapes) {
    torch::nn::Conv2d conv(torch::nn::Conv2dOptions(s.channels, s.channels, 3).padding(1).bias(false));
    conv->to(dtype);
    conv->weight.set_data(conv->weight.contiguous(format));
    torch::Tensor x = torch::randn({batch, s.channels, s.height, s.width}).to(dtype).contiguous(format);
    // 2 flop per multiply-add; the backward pass (input and weight gradients) costs twice the forward.
    const double gflop = (backward ? 3.0 : 1.0) * 2.0 * s.channels * s.channels * 9 * s.height * s.width * batch / 1e9;
    std::vector<double> ms;
    if (backward) {
      x.set_requires_grad(true);
      ms = timeRuns(runs, [&] { conv(x).sum().backward(); }, 2);
    } else {
      torch::NoGradGuard no_grad;
      ms = timeRuns(runs, [&] { conv(x); }, 2);
    }
    for (int i = 0; i < runs; ++i) sum_ms[i] += ms[i];
    r.add("gflops_per_s_" + s.tag(), gflop / (percentile(ms, 0.5) / 1000.0));
    total_gflop += gflop;
  }
  r.times_ms = sum_ms;  // one run = the three convolutions
  r.add("gflops_per_s", total_gflop / (percentile(sum_ms, 0.5) / 1000.0));
  r.add("batch", static_cast<double>(batch));
  r.add("cpu_bf16", net::cpuHasBfloat16() ? "native" : "none (emulated)");
  return r;
}

const bool kRegistered = [] {
  for (bool backward : {false, true})
    for (bool channels_last : {false, true})
      for (bool bf16 : {false, true}) {
        const std::string name = std::string("conv_peak_") + (backward ? "backward" : "forward") +
                                 (channels_last ? "_nhwc" : "_nchw") + (bf16 ? "_bf16" : "_fp32");
        const std::string what = std::string("one 3x3 conv, ") + (channels_last ? "NHWC " : "NCHW ") +
                                 (bf16 ? "bfloat16" : "float32") +
                                 (backward ? ", forward + backward, batch 4, 64/32/16 ch at 1/8, 1/4, 1/2 of 256x1024"
                                           : ", forward, batch 1, 64/32/16 ch at 1/8, 1/4, 1/2 of 1242x375") +
                                 ", 2 threads (GF/s per shape)";
        Registrar(name, what, [=](const Context& ctx) { return convPeak(ctx, backward, channels_last, bf16); });
      }
  return true;
}();

}  // namespace
}  // namespace listereo::bench
