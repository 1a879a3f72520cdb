#pragma once
/// @file Engine: runs a LiStereoNet on core images (cv::Mat) and returns depth, disparity and
/// confidence maps. Device and thread count are chosen at run time; buffers are reused per frame.

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <torch/torch.h>

#include "listereo/core/lidar_anchoring.h"
#include "listereo/core/stereo_camera.h"
#include "listereo/net/checkpoint.h"
#include "listereo/net/double_buffered_model.h"
#include "listereo/net/inference_copy.h"
#include "listereo/net/listereo_net.h"

namespace listereo::net {

struct EngineOptions {
  std::string device = "auto";  ///< "cpu", "cuda", "cuda:N", or "auto" (CUDA when LibTorch has it)
  int threads = 0;              ///< intra-op threads (torch::set_num_threads, process-wide); 0 = all cores
  /// Applied to the network's depth (and the disparity recomputed from it) when the frame has LiDAR
  /// returns; `enabled = false` gives the network's output alone.
  LidarAnchoringOptions anchoring;
  /// "auto" (bfloat16 layers where the CPU has bf16 dot products, float32 elsewhere), "float32" or
  /// "bfloat16"; the disparity distribution and the soft argmax are float32 either way (inference_copy.h).
  std::string precision = "auto";
  /// Runs a copy of the network with BatchNorm folded into the convolutions and NHWC activations
  /// (oneDNN's fast path). false = the network as trained, NCHW: the reference the tests compare with.
  bool channels_last = true;
  /// Runs on a DoubleBufferedModel, so that publish() can replace the weights between frames while
  /// another thread infers (online adaptation). false = one copy, as before: the same output bits.
  bool double_buffered = false;
  /// Also returns EngineOutput::depth_network and fill_weights (the evaluator's listereo_net); off in the
  /// node, which publishes neither: four full-size copies per frame it does not need.
  bool network_stages = false;
};

/// Wall time [ms] of each stage of Engine::infer, in the order they run; each is read after the
/// device has finished the stage (stage_clock.h), so on CUDA too they add up to the call's time.
struct EngineTimings {
  double preprocessing_ms = 0;  ///< images and sparse depth -> the network's input tensors (on the device)
  double network_ms = 0;        ///< LiStereoNet::forward
  double confidence_ms = 0;     ///< depthSpreadConfidence, upsampled to the input (0 with a validity head: in network_ms)
  double output_ms = 0;         ///< depth, disparity and confidence tensors -> the output Mats (device -> host)
  double anchoring_ms = 0;      ///< the LiDAR anchoring (0 when off or without LiDAR)
};

/// One frame's result; all HxW CV_32FC1 at the input size.
struct EngineOutput {
  cv::Mat depth;       ///< [m], in (0, d_max]
  cv::Mat disparity;   ///< [px]
  /// With a validity head (validity_channels > 0): its probability that |depth error| < max(1 m, 5 % of the
  /// depth), in (0, 1). Without: (0, 1] depthSpreadConfidence, upsampled to the input like the disparity.
  cv::Mat confidence;
  /// With EngineOptions::network_stages and a model with the fill fusion stage: the network's own depth [m]
  /// before it, not anchored, and the weight per pixel the stage gives each candidate (fillFusionCandidates()
  /// order). Empty otherwise.
  cv::Mat depth_network;
  std::vector<cv::Mat> fill_weights;
  EngineTimings timings;
};

/// "cpu", "cuda", "cuda:N" or "auto" -> a device.
/// @throws std::invalid_argument for another name, or CUDA asked for where LibTorch has none
torch::Device resolveDevice(const std::string& name);

/// Inference on one stereo + sparse-depth frame at a time (not thread-safe: one caller at a time;
/// with double_buffered, publish() may be called from another thread meanwhile).
class Engine {
 public:
  /// Loads a checkpoint (see checkpoint.h). @throws CheckpointError, std::invalid_argument (device)
  explicit Engine(const std::string& checkpoint_path, const EngineOptions& options = {});
  /// Uses a constructed (e.g. freshly trained) network: it is switched to eval mode and moved to the
  /// device for the caller too. With channels_last or bfloat16 the Engine runs a copy made here
  /// (inferenceCopy): later changes to the caller's weights do not reach it.
  explicit Engine(LiStereoNet model, const EngineOptions& options = {});

  /// @param left, right rectified CV_8UC3 BGR of the same size (right may be empty for LiMono)
  /// @param sparse_depth CV_32FC1 [m] of that size, 0 or NaN = no measurement; empty = no LiDAR
  /// @param camera the rig: f*B gives depth; its size, when set, must match the images
  /// @param out reused: its Mats are reallocated only when the image size changes
  /// @throws std::invalid_argument on wrong types or sizes
  void infer(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse_depth, const StereoCamera& camera,
             EngineOutput& out);
  EngineOutput infer(const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse_depth,
                     const StereoCamera& camera);

  const ModelConfig& config() const { return model_->config(); }
  const torch::Device& device() const { return device_; }
  int threads() const { return threads_; }
  /// Whether the depth is anchored to the LiDAR input (EngineOptions::anchoring).
  bool anchored() const { return anchoring_.enabled; }
  /// Turns the anchoring on or off from the next frame (the node's dynamic_reconfigure).
  void setAnchored(bool enabled) { anchoring_.enabled = enabled; }
  /// Config and metadata of the loaded checkpoint (default-constructed metadata for a given model).
  const CheckpointInfo& checkpoint() const { return info_; }
  /// The network the Engine runs (the folded copy unless channels_last = false and float32); with
  /// double_buffered, the network it was given (as trained), which publish() does not change.
  LiStereoNet& model() { return model_; }
  /// Makes `weights` (a network of the same config on the Engine's device, e.g. the online adapter's,
  /// as trained: the Engine folds its own copy) the ones the next frames run on. A frame running
  /// meanwhile ends on the weights it began with; only the caller waits (for frames begun before the
  /// previous publish). @throws std::logic_error unless EngineOptions::double_buffered
  void publish(const LiStereoNet& weights);
  /// publish() calls so far (0 without double_buffered).
  std::uint64_t weightsVersion() const { return buffers_ ? buffers_->version() : 0; }
  Precision precision() const { return layout_.precision; }
  bool channelsLast() const { return layout_.channels_last; }

 private:
  void setUp(const EngineOptions& options);
  // The network's input: `cpu` itself, or its copy on the device / in bfloat16 (unless `keep_float32`)
  // in a reused buffer.
  const torch::Tensor& networkInput(const torch::Tensor& cpu, torch::Tensor& buffer, bool keep_float32 = false);

  LiStereoNet model_{nullptr};
  std::unique_ptr<DoubleBufferedModel> buffers_;  // double_buffered: the copies frames run on
  CheckpointInfo info_;
  torch::Device device_ = torch::kCPU;
  int threads_ = 1;
  LidarAnchoringOptions anchoring_;
  bool network_stages_ = false;  // EngineOptions::network_stages
  InferenceLayout layout_;
  // Per-frame buffers, kept while the image size stays the same.
  cv::Mat left_scratch_, right_scratch_;
  torch::Tensor left_, right_, sparse_;              // CPU float32 inputs
  torch::Tensor left_dev_, right_dev_, sparse_dev_;  // their device (CUDA) or bfloat16 copies
  torch::Tensor focal_baseline_;
};

}  // namespace listereo::net
