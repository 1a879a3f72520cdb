#include "listereo/net/feature_branch.h"

#include <string>

namespace listereo::net {
namespace F = torch::nn::functional;

namespace {
const auto kMaxPool = F::MaxPool2dFuncOptions(3).stride(2).padding(1);
}

UnitLayout backboneUnit(const ModelConfig& c, int out) {
  return c.backbone == Backbone::resnet50 ? bottleneckLayout(out) : basicBlockLayout(out);
}

FeatureBranchImpl::FeatureBranchImpl(const ModelConfig& c, int in_channels, int first_kernel) {
  const float s = c.leaky_relu_slope;
  stem = register_module("stem", ConvLayer(ConvSpec{in_channels, c.stem_channels, first_kernel, 2, true, true, s}));
  int width = c.stem_channels;
  torch::nn::Sequential* stages[2] = {&stage1, &stage2};
  for (int st = 0; st < 2; ++st) {
    for (int b = 0; b < c.stage_blocks[st]; ++b) {
      const int stride = (st == 1 && b == 0) ? 2 : 1;
      (*stages[st])->push_back(ResidualUnit(width, backboneUnit(c, c.stage_channels[st]), stride, s));
      width = c.stage_channels[st];
    }
  }
  register_module("stage1", stage1);
  register_module("stage2", stage2);
  output = register_module("output", ConvLayer(ConvSpec{width, c.feature_channels, 3, 1, false, false, s}));
}

BranchFeatures FeatureBranchImpl::forward(const torch::Tensor& x) {
  BranchFeatures f;
  f.half = stem->forward(x);
  f.quarter = stage1->forward(F::max_pool2d(f.half, kMaxPool));
  f.features = output->forward(stage2->forward(f.quarter));
  return f;
}

SparseFeatureBranchImpl::SparseFeatureBranchImpl(const ModelConfig& c) {
  const float s = c.leaky_relu_slope;
  stem = register_module("stem", SparseConv(1, c.stem_channels, 5, 2, true, s));
  int width = c.stem_channels;
  for (int st = 0; st < 2; ++st) {
    for (int b = 0; b < c.stage_blocks[st]; ++b) {
      const int stride = (st == 1 && b == 0) ? 2 : 1;
      units.push_back(register_module("unit" + std::to_string(units.size()),
                                      SparseResidualUnit(width, backboneUnit(c, c.stage_channels[st]), stride, s)));
      width = c.stage_channels[st];
    }
  }
  output = register_module("output", SparseConv(width, c.feature_channels, 3, 1, false, s));
}

torch::Tensor SparseFeatureBranchImpl::forward(const torch::Tensor& x) {
  torch::Tensor m = (x > 0).to(x.dtype());
  torch::Tensor y;
  std::tie(y, m) = stem->forward(x, m);
  // Max-pool with invalid positions zeroed first, so they carry no stale bias values onwards.
  y = F::max_pool2d(y * m, kMaxPool);
  m = F::max_pool2d(m, kMaxPool);
  for (auto& unit : units) std::tie(y, m) = unit->forward(y, m);
  return output->forward(y, m).first;
}

}  // namespace listereo::net
