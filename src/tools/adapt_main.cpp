// listereo_adapt: fine-tunes a trained LiStereo network on the frames of a vehicle's own bags with
// the self-supervised loss (train/adaptation.h) and writes a weights-only model file. See --help.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "listereo/core/package_paths.h"
#include "listereo/train/adaptation.h"
#include "listereo/train/bag_samples.h"
#include "listereo/train/command_line.h"
#include "listereo/train/stop_signal.h"

namespace fs = std::filesystem;
using namespace listereo;
using namespace listereo::train;

namespace {

constexpr const char* kUsage =
    "usage: listereo_adapt BAG... --init MODEL.pt --out ADAPTED.pt [--steps N | --minutes M] [options]\n"
    "Fine-tunes MODEL.pt on the bags' own frames, self-supervised (L_depth on their LiDAR, photometric,\n"
    "smoothness), and writes the weights (no optimizer state) to ADAPTED.pt atomically; MODEL.pt is never\n"
    "written. A divergence guard tracks the L1 of the network's depth on the frames' own LiDAR returns and\n"
    "puts the best weights back if it grows past --divergence-ratio times the starting value.\n"
    "  --init FILE          starting weights (a training checkpoint or a weights-only file)\n"
    "  --out FILE           the adapted model file (must differ from --init)\n"
    "  --steps N            optimiser steps (default 100)\n"
    "  --minutes M          wall-clock budget instead (with --steps too: whichever ends first)\n"
    "  --config FILE        training YAML for topics, projection and sync (default: the package's\n"
    "                       config/train.yaml); the optimisation keys are the adaptation's (below)\n"
    "  --set KEY=VALUE      any training key after that, e.g. --set learning_rate=2e-5, --set threads=2,\n"
    "                       --set crop_height=368, --set max_frames=50 (listereo_train --list-keys)\n"
    "  --check-every N      steps between divergence checks (default 10)\n"
    "  --divergence-ratio R (default 1.5)\n"
    "  --device cpu|cuda|auto (default cpu)\n"
    "Defaults (train/adaptation.h): Adam lr 5e-5 constant, betas 0.9/0.999, batch 2 of 1024x256 bottom crops\n"
    "(clamped to the image), LoS 1, alpha/beta/gamma 1/0.5/0.01, no augmentation. SIGINT/SIGTERM stop\n"
    "between steps and write what was adapted so far.\n";

struct Arguments {
  std::vector<std::string> bags;
  std::string init, out, config, device = "cpu";
  std::vector<std::pair<std::string, std::string>> overrides;
  long long steps = -1;  // -1: not given
  double minutes = 0;
  AdaptationOptions options;
  bool help = false;
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  CommandLine line(argc, argv);
  for (std::string arg; line.next(arg);) {
    const auto number = [&](auto convert) {
      const std::string v = line.value();
      try {
        return convert(v);
      } catch (const std::exception&) {
        throw std::invalid_argument("bad value '" + v + "' for " + arg);
      }
    };
    const auto integer = [](const std::string& v) { return std::stoll(v); };
    const auto real = [](const std::string& v) { return std::stod(v); };
    if (arg == "--help" || arg == "-h") a.help = true;
    else if (arg == "--init") a.init = line.value();
    else if (arg == "--out") a.out = line.value();
    else if (arg == "--config") a.config = line.value();
    else if (arg == "--device") a.device = line.value();
    else if (arg == "--steps") a.steps = number(integer);
    else if (arg == "--minutes") a.minutes = number(real);
    else if (arg == "--check-every") a.options.check_every = static_cast<int>(number(integer));
    else if (arg == "--divergence-ratio") a.options.divergence_ratio = number(real);
    else if (arg == "--set") a.overrides.push_back(CommandLine::setting(line.value()));
    else if (arg.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + arg + " (see --help)");
    else a.bags.push_back(arg);
  }
  // --minutes alone: the budget alone; both: whichever ends first.
  a.options.steps = a.steps >= 0 ? a.steps : a.minutes > 0 ? 0 : 100;
  a.options.max_seconds = 60 * a.minutes;
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Arguments args = parse(argc, argv);
    if (args.help) {
      std::cout << kUsage;
      return 0;
    }
    if (args.bags.empty() || args.init.empty() || args.out.empty())
      throw std::invalid_argument("give the bags, --init and --out (see --help)");
    StopSignal::install();

    TrainConfig config = adaptationConfig(loadTrainConfig(args.config.empty() ? packageFile("config/train.yaml") : args.config));
    // The decoded frames are cached beside the output (a second adaptation of the same bags reads them back).
    config.output_dir = (fs::path(args.out).parent_path().empty() ? fs::path(".") : fs::path(args.out).parent_path()).string();
    config.cache_dir = config.output_dir + "/" + fs::path(args.out).stem().string() + "_cache";
    for (const auto& [k, v] : args.overrides) config.set(k, v);
    config.validate();
    args.options.train = config;

    const auto stop = [] { return StopSignal::requested(); };
    BagSamples bags = loadBagSamples(args.bags, config, BagRole::kSelfSupervisedTraining, std::cout, stop);
    AdaptationData data;
    data.size = bags.samples.size();
    data.description = bags.description;
    data.read = [set = std::make_shared<data::SampleSet>(std::move(bags.samples))](std::size_t i) { return set->read(i); };
    const AdaptationOutcome o = adaptCheckpoint(args.init, args.out, std::move(data), args.options, args.device, std::cout, stop);
    std::cout << "wrote " << args.out << " (" << o.kept_step << " steps kept"
              << (o.reverted ? "; the guard reverted: " + o.reason : std::string()) << ")\n";
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "listereo_adapt: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "listereo_adapt: " << e.what() << "\n";
    return 1;
  }
}
