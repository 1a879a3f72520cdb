#include "listereo/net/engine.h"

#include <optional>
#include <stdexcept>
#include <thread>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/memory_tuning.h"
#include "listereo/net/preprocessing.h"
#include "listereo/net/stage_clock.h"

namespace listereo::net {

torch::Device resolveDevice(const std::string& name) {
  if (name == "auto") return torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
  if (name == "cpu") return torch::kCPU;
  if (name.rfind("cuda", 0) == 0) {
    if (!torch::cuda::is_available())
      throw std::invalid_argument("device '" + name + "': this LibTorch has no CUDA or no GPU is visible");
    try {
      return torch::Device(name);
    } catch (const c10::Error&) {
      throw std::invalid_argument("device '" + name + "' is not a valid CUDA device name (cuda, cuda:N)");
    }
  }
  throw std::invalid_argument("device '" + name + "' is not one of cpu, cuda, cuda:N, auto");
}

Engine::Engine(const std::string& checkpoint_path, const EngineOptions& options) {
  model_ = loadModel(checkpoint_path, &info_);  // in the body: info_ is constructed after model_
  setUp(options);
}

Engine::Engine(LiStereoNet model, const EngineOptions& options) : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("Engine: the model is null");
  info_.config = model_->config();
  setUp(options);
}

void Engine::setUp(const EngineOptions& options) {
  if (options.threads < 0) throw std::invalid_argument("Engine: threads must be >= 0 (0 = all cores)");
  anchoring_ = options.anchoring;
  network_stages_ = options.network_stages;
  device_ = resolveDevice(options.device);
  threads_ = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(threads_);
  if (device_.is_cpu()) keepFreedMemoryForReuse();
  model_->eval();
  model_->to(device_);
  layout_ = InferenceLayout{options.channels_last, resolvePrecision(options.precision, device_)};
  if (options.double_buffered)
    buffers_ = std::make_unique<DoubleBufferedModel>(model_, layout_);  // model_ stays as given
  else if (layout_.channels_last || layout_.precision != Precision::float32)
    model_ = inferenceCopy(model_, layout_);
}

void Engine::publish(const LiStereoNet& weights) {
  if (!buffers_) throw std::logic_error("Engine::publish: the Engine was not made with double_buffered");
  buffers_->publish(weights);
}

const torch::Tensor& Engine::networkInput(const torch::Tensor& cpu, torch::Tensor& buffer, bool keep_float32) {
  const auto dtype = layout_.precision == Precision::bfloat16 && !keep_float32 ? torch::kBFloat16 : torch::kFloat32;
  if (device_.is_cpu() && dtype == torch::kFloat32) return cpu;
  const auto format = layout_.channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  if (!buffer.defined() || buffer.sizes() != cpu.sizes())
    buffer = torch::empty(cpu.sizes(), cpu.options().device(device_).dtype(dtype).memory_format(format));
  buffer.copy_(cpu);
  return buffer;
}

void Engine::infer(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse_depth, const StereoCamera& camera,
                   EngineOutput& out) {
  const ModelConfig& c = model_->config();
  const cv::Size size = left.size();
  if (c.stereo && right.size() != size)
    throw std::invalid_argument("Engine: the right image must be as large as the left one");
  if (!sparse_depth.empty() && sparse_depth.size() != size)
    throw std::invalid_argument("Engine: the sparse depth must be as large as the left image");
  if (!camera.size.empty() && camera.size != size)
    throw std::invalid_argument("Engine: the images are not of the camera's size");
  if (!(camera.focalBaseline() > 0)) throw std::invalid_argument("Engine: the camera's f*B must be > 0");

  StageClock clock(device_);
  EngineTimings& t = out.timings;
  t = EngineTimings{};
  imageToTensor(left, left_scratch_, left_, layout_.channels_last);
  if (c.stereo) imageToTensor(right, right_scratch_, right_, layout_.channels_last);
  if (sparse_depth.empty()) {
    if (!sparse_.defined() || sparse_.size(2) != size.height || sparse_.size(3) != size.width)
      sparse_ = torch::zeros({1, 1, size.height, size.width});
    else
      sparse_.zero_();
  } else {
    sparseDepthToTensor(sparse_depth, c.d_max, sparse_);
  }
  if (!focal_baseline_.defined()) focal_baseline_ = torch::empty({1});
  focal_baseline_.fill_(camera.focalBaseline());

  torch::NoGradGuard no_grad;
  // The whole frame on one copy: a publish() meanwhile changes the next frame's.
  std::optional<DoubleBufferedModel::Lease> lease;
  if (buffers_) lease.emplace(buffers_->acquire());
  LiStereoNet& model = lease ? lease->model() : model_;
  const torch::Tensor& left_in = networkInput(left_, left_dev_);
  const torch::Tensor right_in = c.stereo ? networkInput(right_, right_dev_) : torch::Tensor();
  // Float32: the fill fusion's exact fills are built from it in metres (the network casts it for its branch).
  const torch::Tensor& sparse_in = networkInput(sparse_, sparse_dev_, true);
  t.preprocessing_ms = clock.lap();
  const NetOutput net = model->forward(left_in, right_in, sparse_in, focal_baseline_);
  t.network_ms = clock.lap();
  // With the validity head its probability (calibrated: P(|error| < max(1 m, 5 %))), else the depth spread.
  const torch::Tensor confidence =
      net.validity.defined()
          ? net.validity
          : model->toInputSize(depthSpreadConfidence(net.probabilities, model->bins(), focal_baseline_, c.d_max),
                               size.height, size.width);
  t.confidence_ms = clock.lap();
  tensorToMat(net.depth, out.depth);
  tensorToMat(net.disparity, out.disparity);
  tensorToMat(confidence, out.confidence);
  out.fill_weights.resize(network_stages_ && net.fill_weights.defined() ? net.fill_weights.size(1) : 0);
  if (network_stages_ && net.depth_network.defined()) tensorToMat(net.depth_network, out.depth_network);
  else out.depth_network.release();
  for (std::size_t k = 0; k < out.fill_weights.size(); ++k)
    tensorToMat(net.fill_weights.narrow(1, static_cast<int64_t>(k), 1), out.fill_weights[k]);
  t.output_ms = clock.lap();
  if (anchoring_.enabled && !sparse_depth.empty()) {
    // The anchored depth stays within the network's range, disparity in [f*B / d_max, max disparity],
    // written into the same output Mats; the disparity follows the depth.
    const double fb = camera.focalBaseline();
    const cv::Mat anchored = anchorToLidar(out.depth, sparse_depth, anchoring_);
    cv::min(anchored, c.d_max, out.depth);
    cv::max(out.depth, fb / c.maxDisparity(), out.depth);
    cv::divide(fb, out.depth, out.disparity);
    t.anchoring_ms = clock.lap();  // CPU work on the Mats: nothing is left on the device to wait for
  }
}

EngineOutput Engine::infer(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse_depth,
                           const StereoCamera& camera) {
  EngineOutput out;
  infer(left, right, sparse_depth, camera, out);
  return out;
}

}  // namespace listereo::net
