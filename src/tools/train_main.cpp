// listereo_train: trains LiStereo from rosbags (self-supervised by default, supervised with a
// ground-truth topic), resumable, optionally data-parallel. See `listereo_train --help`.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "listereo/core/package_paths.h"
#include "listereo/net/checkpoint.h"
#include "listereo/train/bag_samples.h"
#include "listereo/train/command_line.h"
#include "listereo/train/stop_signal.h"
#include "listereo/train/trainer.h"

namespace fs = std::filesystem;
using namespace listereo;
using namespace listereo::train;

namespace {

int usage(std::ostream& os, int code) {
  os << "usage: listereo_train [--config FILE] [--resume [CHECKPOINT]] [--KEY VALUE | --set KEY=VALUE]... [BAG...]\n"
        "  BAG...              training bags (replace train_bags)\n"
        "  --config FILE       training YAML (default: the package's config/train.yaml)\n"
        "  --resume [FILE]     continue an interrupted run exactly (default FILE: <output_dir>/checkpoint.pt);\n"
        "                      settings come from the checkpoint, only run keys (epochs, threads, ...) may change\n"
        "  --KEY VALUE         set any key of the YAML, e.g. --epochs 3 --val_bags held_out.bag\n"
        "  --set KEY=VALUE     the same (also KEY=VALUE alone); lists as [a, b] or a,b\n"
        "  --world-size N --rank R --master-addr HOST --master-port P   data-parallel training over c10d\n"
        "  --print-config      print the effective configuration and exit\n"
        "  --list-keys         print every configuration key and exit\n"
        "Writes to output_dir: checkpoint.pt, model.pt, train_log.csv, val_log.csv, curves.png, train_config.yaml.\n"
        "SIGINT/SIGTERM write a checkpoint and exit (a second one kills).\n";
  return code;
}

struct Arguments {
  std::string config;  // empty: the package's config/train.yaml (found at run time)
  bool resume = false;
  std::string resume_path;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> bags;
  bool print_config = false, list_keys = false, help = false;
};

// KEY=VALUE with a known key (a setting, as a launch file's args give it), or nothing.
bool isSetting(const std::string& arg) {
  const auto eq = arg.find('=');
  return eq != std::string::npos && TrainConfig::hasKey(arg.substr(0, eq));
}

// Options use dashes or underscores alike (--world-size = --world_size).
std::string keyOf(std::string option) {
  for (char& c : option) c = c == '-' ? '_' : c;
  return option;
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  CommandLine line(argc, argv);
  for (std::string arg; line.next(arg);) {
    if (arg == "--help" || arg == "-h") a.help = true;
    else if (arg == "--config") a.config = line.value();
    else if (arg == "--print-config") a.print_config = true;
    else if (arg == "--list-keys") a.list_keys = true;
    else if (arg == "--resume") {
      a.resume = true;
      const std::string next = line.peek();
      if (!next.empty() && next.rfind("--", 0) != 0 && fs::path(next).extension() != ".bag" && !isSetting(next))
        a.resume_path = line.value();
    } else if (arg == "--set") {
      a.overrides.push_back(CommandLine::setting(line.value()));
    } else if (arg.rfind("--", 0) == 0) {
      const std::string key = keyOf(arg.substr(2));
      if (!TrainConfig::hasKey(key)) throw std::invalid_argument("unknown option " + arg + " (--list-keys lists the keys)");
      a.overrides.emplace_back(key, line.value());
    } else if (isSetting(arg)) {
      a.overrides.emplace_back(arg.substr(0, arg.find('=')), arg.substr(arg.find('=') + 1));
    } else {
      a.bags.push_back(arg);
    }
  }
  return a;
}

// A model config given by name only ("model_lite.yaml") is also looked up in the package's config/.
std::string findModelConfig(const std::string& path) {
  if (fs::exists(path) || fs::path(path).is_absolute()) return path;
  try {
    const fs::path packaged = fs::path(packageDir()) / "config" / fs::path(path).filename();
    return fs::exists(packaged) ? packaged.string() : path;
  } catch (const std::runtime_error&) {
    return path;  // no package found: loading `path` names the missing file
  }
}

std::string configFile(const Arguments& a) { return a.config.empty() ? packageFile("config/train.yaml") : a.config; }

void applyOverrides(TrainConfig& c, const Arguments& a) {
  for (const auto& [k, v] : a.overrides) c.set(k, v);
  if (!a.bags.empty()) c.train_bags = a.bags;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parse(argc, argv);
    if (args.help) return usage(std::cout, 0);
    if (args.list_keys) {
      std::cout << TrainConfig().toYaml();
      return 0;
    }
    StopSignal::install();  // from here on, Ctrl-C means "checkpoint and stop"

    TrainConfig config;
    net::ModelConfig model;
    std::string checkpoint;
    if (args.resume) {
      checkpoint = args.resume_path;
      if (checkpoint.empty()) {
        TrainConfig probe = loadTrainConfig(configFile(args));
        applyOverrides(probe, args);
        checkpoint = probe.output_dir + "/checkpoint.pt";
      }
      const TrainingCheckpoint stored = readTrainingCheckpoint(checkpoint);
      config = stored.config;
      model = stored.model;
      // The run continues where its checkpoint is (a moved or copied output folder), unless told otherwise.
      config.output_dir = fs::path(checkpoint).parent_path().empty() ? "." : fs::path(checkpoint).parent_path().string();
    } else {
      config = loadTrainConfig(configFile(args));
    }
    applyOverrides(config, args);
    config.validate();
    if (!args.resume && !config.init_weights.empty()) {
      model = net::readCheckpointInfo(config.init_weights).config;  // fine-tuning: the network it was trained as
    } else if (!args.resume) {
      config.model_config = findModelConfig(config.model_config);
      model = net::loadModelConfig(config.model_config);
      if (config.limono) model.stereo = false;
    }
    if (args.print_config) {
      std::cout << config.toYaml() << "# model\n" << model.toYaml();
      return 0;
    }
    if (config.train_bags.empty()) throw std::invalid_argument("no training bags: give them as arguments or train_bags");

    fs::create_directories(config.output_dir);
    if (config.rank == 0) std::ofstream(config.output_dir + "/train_config.yaml") << config.toYaml();
    std::ostream quiet(nullptr);  // ranks > 0 print nothing (a stream without a buffer drops its input)
    std::ostream& out = config.rank == 0 ? std::cout : quiet;
    const auto stop = [] { return StopSignal::requested(); };
    BagSamples train = loadBagSamples(config.train_bags, config, BagRole::kTraining, out, stop);
    addBagSamples(train, config.self_supervised_bags, config, BagRole::kSelfSupervisedTraining, out, stop);
    // Rank 0 alone validates.
    BagSamples val = config.rank == 0 ? loadBagSamples(config.val_bags, config, BagRole::kValidation, out, stop)
                                      : BagSamples{};

    Trainer trainer(config, model, {std::move(train.samples), std::move(val.samples), train.description}, out);
    if (args.resume) trainer.resume(checkpoint);
    const TrainOutcome outcome = trainer.run(stop);
    if (outcome.status == TrainOutcome::Status::kStopped) return StopSignal::signal() > 0 ? 128 + StopSignal::signal() : 130;
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "listereo_train: " << e.what() << "\n";
    return StopSignal::requested() ? 130 : 2;
  } catch (const std::exception& e) {
    std::cerr << "listereo_train: " << e.what() << "\n";
    return StopSignal::requested() ? 130 : 1;
  }
}
