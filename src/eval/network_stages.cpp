#include "listereo/eval/network_stages.h"

#include "listereo/net/preprocessing.h"

namespace listereo::eval {

const std::vector<std::string>& fillFusionCandidates() {
  static const std::vector<std::string> names = {"network", "nearest", "ip_basic"};
  return names;
}

NetworkStages runNetworkStages(net::Engine& engine, const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                               const StereoCamera& camera) {
  const net::ModelConfig& c = engine.config();
  cv::Mat scratch;
  torch::Tensor l, r, s;
  net::imageToTensor(left, scratch, l, engine.channelsLast());
  if (c.stereo) net::imageToTensor(right, scratch, r, engine.channelsLast());
  net::sparseDepthToTensor(sparse, c.d_max, s);
  // The Engine's input copies: its device and precision, the memory format kept (channels_last images).
  const auto dtype = engine.precision() == net::Precision::bfloat16 ? torch::kBFloat16 : torch::kFloat32;
  const auto input = [&](const torch::Tensor& t) { return t.defined() ? t.to(engine.device(), dtype) : t; };
  torch::NoGradGuard no_grad;
  const net::NetOutput out = engine.model()->forward(input(l), input(r), input(s), camera.focalBaseline());
  NetworkStages stages;
  net::tensorToMat(out.depth_network.defined() ? out.depth_network : out.depth, stages.depth_network);
  if (out.fill_weights.defined())
    for (int64_t k = 0; k < out.fill_weights.size(1); ++k) {
      cv::Mat w;
      net::tensorToMat(out.fill_weights[0][k], w);
      stages.fill_weights.push_back(w);
    }
  return stages;
}

}  // namespace listereo::eval
