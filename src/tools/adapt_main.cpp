// listereo_adapt: fine-tunes a trained LiStereo network on the frames of a vehicle's own bags with
// the self-supervised loss (train/adaptation.h) and writes a weights-only model file. See --help.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "listereo/train/adaptation.h"
#include "listereo/train/bag_samples.h"
#include "listereo/train/stop_signal.h"
#include "listereo/util/command_line.h"
#include "listereo/util/options.h"
#include "listereo/util/package_paths.h"
#include "listereo/util/write_signals.h"

namespace fs = std::filesystem;
using namespace listereo;
using namespace listereo::train;

namespace {

struct Arguments {
  std::vector<std::string> bags;
  std::string init, out, config, device = "cpu";
  std::vector<std::pair<std::string, std::string>> overrides;
  long long steps = -1;  // -1: not given
  double minutes = 0;
  AdaptationOptions options;
};

util::CommandLine commandLine(Arguments& a) {
  util::CommandLine cl("listereo_adapt", "BAG... --init MODEL.pt --out ADAPTED.pt [--steps N | --minutes M] [options]",
                       "Fine-tunes MODEL.pt on the bags' own frames, self-supervised (L_depth on their LiDAR, photometric,\n"
                       "smoothness), and writes the weights (no optimizer state) to ADAPTED.pt atomically; MODEL.pt is never\n"
                       "written. A divergence guard tracks the L1 of the network's depth on the frames' own LiDAR returns and\n"
                       "puts the best weights back if it grows past --divergence-ratio times the starting value.");
  cl.positional("BAG...", a.bags, "the vehicle's bags");
  cl.option("--init", a.init, "FILE", "starting weights (a training checkpoint or a weights-only file)");
  cl.option("--out", a.out, "FILE", "the adapted model file (must differ from --init)");
  cl.option("--steps", "N", "optimiser steps", "100", [&a](const std::string& v) { a.steps = util::parseInteger(v, 0); });
  cl.option("--minutes", a.minutes, "M", "wall-clock budget instead (with --steps too: whichever ends first); 0 = none");
  cl.option("--config", a.config, "FILE",
            "training YAML for topics, projection and sync (default: the package's config/train.yaml);\n"
            "the optimisation keys are the adaptation's (below)");
  cl.option("--set", "KEY=VALUE",
            "any training key after that, e.g. --set learning_rate=2e-5, --set threads=2,\n"
            "--set crop_height=368, --set max_frames=50 (listereo_train --list-keys)",
            "", [&a](const std::string& v) { a.overrides.push_back(util::options::splitSetting(v)); });
  cl.option("--check-every", a.options.check_every, "N", "steps between divergence checks");
  cl.option("--divergence-ratio", a.options.divergence_ratio, "R", "");
  cl.option("--device", a.device, "cpu|cuda|auto", "");
  cl.epilog("Defaults (train/adaptation.h): Adam lr 5e-5 constant, betas 0.9/0.999, batch 2 of 1024x256 bottom crops\n"
            "(clamped to the image), LoS 1, alpha/beta/gamma 1/0.5/0.01, no augmentation. SIGINT/SIGTERM stop\n"
            "between steps and write what was adapted so far.");
  return cl;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  Arguments args;
  util::CommandLine cl = commandLine(args);
  const auto check = [&] {
    if (args.bags.empty() || args.init.empty() || args.out.empty()) throw util::UsageError("give the bags, --init and --out");
  };
  if (const auto exit_code = cl.parseOrExit(argc, argv, check)) return *exit_code;
  // --minutes alone: the budget alone; both: whichever ends first.
  args.options.steps = args.steps >= 0 ? args.steps : args.minutes > 0 ? 0 : 100;
  args.options.max_seconds = 60 * args.minutes;
  try {
    StopSignal::install();

    TrainConfig config = adaptationConfig(loadTrainConfig(args.config.empty() ? util::packageFile("config/train.yaml") : args.config));
    // The decoded frames are cached beside the output (a second adaptation of the same bags reads them back).
    config.output_dir = (fs::path(args.out).parent_path().empty() ? fs::path(".") : fs::path(args.out).parent_path()).string();
    config.cache_dir = config.output_dir + "/" + fs::path(args.out).stem().string() + "_cache";
    for (const auto& [k, v] : args.overrides) config.set(k, v);
    args.options.overrides = args.overrides;  // they also win over a fill-fusion model's scheme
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
