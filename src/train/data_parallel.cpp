#include "listereo/train/data_parallel.h"

#include <cstdlib>
#include <stdexcept>

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#if defined(LISTEREO_WITH_NCCL)
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

namespace listereo::train {
namespace {

bool isLoopback(const std::string& addr) { return addr == "localhost" || addr.rfind("127.", 0) == 0; }

// The first line of a c10::Error (the rest is a stack trace).
std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

std::shared_ptr<::gloo::transport::Device> glooDevice(const std::string& master_addr) {
  // Same knob as torch.distributed: GLOO_SOCKET_IFNAME picks the interface on multi-homed hosts.
  if (const char* iface = std::getenv("GLOO_SOCKET_IFNAME"); iface && *iface)
    return c10d::ProcessGroupGloo::createDeviceForInterface(iface);
  if (isLoopback(master_addr)) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

}  // namespace

struct DataParallel::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroup> group;
  bool host_staging = false;  ///< gloo with CUDA tensors: reduce a CPU copy

  void allreduce(torch::Tensor& t) {
    torch::Tensor buffer = host_staging ? t.cpu() : t;
    std::vector<at::Tensor> tensors{buffer};
    try {
      group->allreduce(tensors)->wait();
    } catch (const c10::Error& e) {
      throw std::runtime_error("data parallel: all-reduce failed (did another rank stop?): " + firstLine(e.what()));
    }
    if (host_staging) t.copy_(buffer);
  }
};

DataParallel::DataParallel(const DataParallelOptions& options) : options_(options) {
  if (options.world_size < 1 || options.rank < 0 || options.rank >= options.world_size)
    throw std::invalid_argument("data parallel: rank " + std::to_string(options.rank) + " is outside [0, " +
                                std::to_string(options.world_size) + ")");
  if (options.backend != "auto" && options.backend != "gloo" && options.backend != "nccl")
    throw std::invalid_argument("data parallel: backend must be auto, gloo or nccl, got '" + options.backend + "'");
  if (options.world_size == 1) return;

  std::string backend = options.backend;
  if (backend == "auto") {
#if defined(LISTEREO_WITH_NCCL)
    backend = options.device.is_cuda() ? "nccl" : "gloo";
#else
    backend = "gloo";
#endif
  }
#if !defined(LISTEREO_WITH_NCCL)
  if (backend == "nccl")
    throw std::invalid_argument("data parallel: backend nccl asked for, but this build has no CUDA/NCCL (use gloo)");
#endif
  if (backend == "nccl" && !options.device.is_cuda())
    throw std::invalid_argument("data parallel: backend nccl needs device cuda");

  impl_ = std::make_unique<Impl>();
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<std::uint16_t>(options.master_port);
    store_options.isServer = options.rank == 0;
    store_options.numWorkers = static_cast<std::size_t>(options.world_size);
    store_options.waitWorkers = true;
    store_options.timeout = options.timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(options.master_addr, store_options);
    if (backend == "gloo") {
      auto gloo_options = c10d::ProcessGroupGloo::Options::create(options.timeout);
      gloo_options->devices.push_back(glooDevice(options.master_addr));
      impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, options.rank, options.world_size,
                                                                 gloo_options);
      impl_->host_staging = options.device.is_cuda();
    }
#if defined(LISTEREO_WITH_NCCL)
    else {
      auto nccl_options = c10d::ProcessGroupNCCL::Options::create();
      nccl_options->timeout = options.timeout;
      impl_->group = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, options.rank, options.world_size,
                                                                 nccl_options);
    }
#endif
  } catch (const std::exception& e) {
    throw std::runtime_error("data parallel: rank " + std::to_string(options.rank) + " of " +
                             std::to_string(options.world_size) + " could not join " + options.master_addr + ":" +
                             std::to_string(options.master_port) + " (" + firstLine(e.what()) + ")");
  }
  backend_ = backend;
}

DataParallel::~DataParallel() = default;

void DataParallel::broadcastParameters(torch::nn::Module& module) {
  if (!distributed()) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> tensors;
  for (auto& p : module.parameters()) tensors.push_back(p);
  for (auto& b : module.buffers()) tensors.push_back(b);
  for (auto& t : tensors) {
    torch::Tensor buffer = impl_->host_staging ? t.cpu() : t;
    std::vector<at::Tensor> list{buffer};
    try {
      impl_->group->broadcast(list)->wait();
    } catch (const c10::Error& e) {
      throw std::runtime_error("data parallel: broadcast failed: " + firstLine(e.what()));
    }
    if (impl_->host_staging) t.copy_(buffer);
  }
}

void DataParallel::averageGradients(torch::nn::Module& module, torch::Tensor* extra) {
  if (!distributed()) return;
  // One flat buffer, one all-reduce per step: far fewer round trips than one per parameter.
  std::vector<torch::Tensor> grads;
  for (auto& p : module.parameters()) {
    if (!p.requires_grad()) continue;
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    grads.push_back(p.grad());
  }
  std::vector<torch::Tensor> pieces;
  pieces.reserve(grads.size() + 1);
  for (const auto& g : grads) pieces.push_back(g.reshape({-1}));
  if (extra) pieces.push_back(extra->to(grads.empty() ? torch::kCPU : grads.front().device(), torch::kFloat32).reshape({-1}));
  torch::Tensor flat = torch::cat(pieces);
  impl_->allreduce(flat);
  std::int64_t offset = 0;
  const double inv = 1.0 / options_.world_size;
  for (auto& g : grads) {
    g.copy_(flat.narrow(0, offset, g.numel()).view_as(g).mul(inv));
    offset += g.numel();
  }
  if (extra) extra->copy_(flat.narrow(0, offset, extra->numel()).view_as(*extra));
}

void DataParallel::sum(torch::Tensor& values) {
  if (!distributed()) return;
  impl_->allreduce(values);
}

void DataParallel::barrier() {
  if (!distributed()) return;
  torch::Tensor t = torch::zeros({1});
  impl_->allreduce(t);  // an all-reduce is a barrier that works on every backend
}

}  // namespace listereo::train
