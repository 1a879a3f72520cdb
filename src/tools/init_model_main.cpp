// listereo_init_model: writes an untrained checkpoint (the network's own initialisation) for a
// model config. It starts training runs from scratch, and gives tests and latency benchmarks a
// network of the right shape; its depth output means nothing until it is trained. With --from, the
// tensors that the config shares with a trained checkpoint (same name and shape) are taken from it:
// a trained network with an added stage (e.g. fill_fusion_channels) to fine-tune.
//   listereo_init_model --config config/model_lite.yaml --out lite_init.pt [--seed 1] [--from trained.pt]
#include <fstream>
#include <iostream>
#include <sstream>

#include <torch/torch.h>

#include "listereo/net/checkpoint.h"
#include "listereo/net/weight_transfer.h"

namespace {
const char* kUsage = "usage: listereo_init_model --config MODEL.yaml --out CHECKPOINT.pt [--seed N] [--from TRAINED.pt]\n";
}

int main(int argc, char** argv) {
  std::string config_path, out, from;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "listereo_init_model: missing value after " << k << "\n" << kUsage;
      return 2;
    }
    const std::string v = argv[i + 1];
    if (k == "--config") config_path = v;
    else if (k == "--out") out = v;
    else if (k == "--seed") seed = std::stoull(v);
    else if (k == "--from") from = v;
    else {
      std::cerr << "listereo_init_model: unknown option " << k << "\n" << kUsage;
      return 2;
    }
  }
  if (config_path.empty() || out.empty()) {
    std::cerr << kUsage;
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
    if (!from.empty()) {
      listereo::net::CheckpointInfo info;
      listereo::net::LiStereoNet trained = listereo::net::loadModel(from, &info);
      const auto report = listereo::net::copyMatchingWeights(trained, model);
      if (report.copied.empty()) throw std::runtime_error(from + " shares no tensor with " + config_path);
      std::cout << "from " << from << ": " << report.copied.size() << " tensors copied, " << report.kept.size()
                << " initialised (seed " << seed << "), " << report.dropped.size() << " not used\n";
      for (const auto& k : report.kept) std::cout << "  initialised: " << k << "\n";
      for (const auto& k : report.dropped) std::cout << "  not used: " << k << "\n";
      meta = info.metadata;
      meta.data = "weights of " + from + " (" + info.metadata.data + "); initialised here: " +
                  std::to_string(report.kept.size()) + " tensors";
      meta.date.clear();
    }
    listereo::net::saveWeights(out, model, meta);
    std::cout << "wrote " << out << " (" << config.name << ", " << model->parameterCount() << " parameters"
              << (from.empty() ? ", untrained" : "") << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "listereo_init_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
