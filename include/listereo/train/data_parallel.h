#pragma once
/// @file Data-parallel training over torch c10d: a TCPStore rendezvous at master_addr:master_port
/// (rank 0 hosts it), ProcessGroupGloo on the CPU, ProcessGroupNCCL for CUDA models where LibTorch
/// was built with it. Every rank holds a full model; after each backward pass the gradients are
/// averaged over the ranks in one all-reduce, so all ranks take the same optimiser step.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

namespace listereo::train {

struct DataParallelOptions {
  int world_size = 1;
  int rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  std::string backend = "auto";  ///< auto | gloo | nccl
  torch::Device device = torch::kCPU;
  /// How long a rank waits for the others (rendezvous, each collective): long enough for rank 0's
  /// validation and checkpoint writing between steps.
  std::chrono::milliseconds timeout = std::chrono::minutes(30);
};

/// The process group of one rank. With world_size 1 nothing is created and every call is local.
class DataParallel {
 public:
  /// Connects to the other ranks (blocks until all world_size ranks have joined).
  /// @throws std::runtime_error when the rendezvous fails or times out, std::invalid_argument for
  ///         a bad rank/backend (e.g. nccl in a build without it).
  explicit DataParallel(const DataParallelOptions& options);
  ~DataParallel();
  DataParallel(const DataParallel&) = delete;
  DataParallel& operator=(const DataParallel&) = delete;

  int rank() const { return options_.rank; }
  int worldSize() const { return options_.world_size; }
  bool distributed() const { return options_.world_size > 1; }
  /// "gloo", "nccl", or "none" for a single process.
  const std::string& backend() const { return backend_; }

  /// Rank 0's parameters and buffers to every rank (the start of a run: all ranks begin equal).
  void broadcastParameters(torch::nn::Module& module);

  /// Averages every parameter's gradient over the ranks, and `extra` with them (e.g. the loss
  /// terms for logging, or a stop flag) in the same all-reduce: extra is summed, not averaged.
  /// Parameters without a gradient count as zero.
  void averageGradients(torch::nn::Module& module, torch::Tensor* extra = nullptr);

  /// Sums a small CPU tensor over the ranks in place.
  void sum(torch::Tensor& values);

  /// Waits for every rank.
  void barrier();

 private:
  struct Impl;
  DataParallelOptions options_;
  std::string backend_ = "none";
  std::unique_ptr<Impl> impl_;
};

}  // namespace listereo::train
