// listereo_init_model: writes an untrained checkpoint (the network's own initialisation) for a
// model config. It starts training runs from scratch, and gives tests and latency benchmarks a
// network of the right shape; its depth output means nothing until it is trained. With --from, the
// tensors that the config shares with a trained checkpoint (same name and shape) are taken from it:
// a trained network with an added stage (e.g. fill_fusion_channels) to fine-tune.
//   listereo_init_model --config config/model_lite.yaml --out lite_init.pt [--seed 1] [--from trained.pt]
//                       [--validity-channels 8]   (a validity head grafted onto the trained model)
#include <fstream>
#include <iostream>
#include <sstream>

#include <torch/torch.h>

#include "listereo/net/checkpoint.h"
#include "listereo/net/weight_transfer.h"
#include "listereo/util/command_line.h"
#include "listereo/util/write_signals.h"

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  std::string config_path, out, from;
  long long seed = 1;
  int validity_channels = -1;  // -1: as the config says
  listereo::util::CommandLine cl("listereo_init_model", "--config MODEL.yaml --out CHECKPOINT.pt [--seed N] [--from TRAINED.pt]",
                                 "Writes an untrained checkpoint (the network's own initialisation) for a model config.");
  cl.option("--config", config_path, "MODEL.yaml", "the model config (config/model_lite.yaml, config/model_paper.yaml)");
  cl.option("--out", out, "CHECKPOINT.pt", "the checkpoint to write");
  cl.option("--seed", seed, "N", "initialisation seed");
  cl.option("--from", from, "TRAINED.pt", "take the tensors this checkpoint shares with the config (same name and shape)");
  cl.option("--validity-channels", validity_channels, "N",
            "the config with a validity head of this width (docs/network.md, \"Confidence\"; 0: none);\n"
            "with --from, a head grafted onto a trained model; -1: as the config says");
  const auto check = [&] {
    if (config_path.empty() || out.empty()) throw listereo::util::UsageError("give --config and --out");
  };
  if (const auto exit_code = cl.parseOrExit(argc, argv, check)) return *exit_code;
  try {
    std::ifstream in(config_path);
    if (!in) throw std::runtime_error("cannot read " + config_path);
    std::stringstream text;
    text << in.rdbuf();
    auto config = listereo::net::ModelConfig::fromYaml(text.str(), config_path);
    if (validity_channels >= 0) {
      config.validity_channels = validity_channels;
      config.validate();
    }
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
