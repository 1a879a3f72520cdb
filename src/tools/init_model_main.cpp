// listereo_init_model: writes an untrained checkpoint (the network's own initialisation) for a
// model config. It starts training runs from scratch, and gives tests and latency benchmarks a
// network of the right shape; its depth output means nothing until it is trained.
//   listereo_init_model --config config/model_lite.yaml --out lite_init.pt [--seed 1]
#include <fstream>
#include <iostream>
#include <sstream>

#include <torch/torch.h>

#include "listereo/net/checkpoint.h"

int main(int argc, char** argv) {
  std::string config_path, out;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--config") config_path = v;
    else if (k == "--out") out = v;
    else if (k == "--seed") seed = std::stoull(v);
    else {
      std::cerr << "listereo_init_model: unknown option " << k << "\n";
      return 2;
    }
  }
  if (config_path.empty() || out.empty()) {
    std::cerr << "usage: listereo_init_model --config MODEL.yaml --out CHECKPOINT.pt [--seed N]\n";
    return 2;
  }
  try {
    std::ifstream in(config_path);
    if (!in) throw std::runtime_error("cannot read " + config_path);
    std::stringstream text;
    text << in.rdbuf();
    const auto config = listereo::net::ModelConfig::fromYaml(text.str(), config_path);
    torch::manual_seed(seed);
    listereo::net::LiStereoNet model(config);
    listereo::net::CheckpointMetadata meta;
    meta.data = "untrained: initialisation only (seed " + std::to_string(seed) + ")";
    listereo::net::saveWeights(out, model, meta);
    std::cout << "wrote " << out << " (" << config.name << ", " << model->parameterCount() << " parameters, untrained)\n";
  } catch (const std::exception& e) {
    std::cerr << "listereo_init_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
