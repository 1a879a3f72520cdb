#pragma once
// Comparing a network's weights and a file's bytes, for the adapters' tests.

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "listereo/net/listereo_net.h"

namespace listereo::test {

/// Every parameter and buffer of `m`, copied.
inline std::vector<torch::Tensor> weightsOf(const net::LiStereoNet& m) {
  std::vector<torch::Tensor> w;
  for (const auto& p : m->parameters()) w.push_back(p.detach().clone());
  for (const auto& b : m->buffers()) w.push_back(b.detach().clone());
  return w;
}

inline bool sameWeights(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!torch::equal(a[i], b[i])) return false;
  return true;
}

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace listereo::test
