// listereo_train: trains LiStereo from rosbags (self-supervised by default, supervised with a
// ground-truth topic), resumable, optionally data-parallel. See `listereo_train --help`.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "listereo/net/checkpoint.h"
#include "listereo/train/bag_samples.h"
#include "listereo/train/real_pair_samples.h"
#include "listereo/train/stop_signal.h"
#include "listereo/train/train_config_fields.h"
#include "listereo/train/trainer.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/command_line.h"
#include "listereo/util/package_paths.h"
#include "listereo/util/write_signals.h"

namespace fs = std::filesystem;
using namespace listereo;
using namespace listereo::train;

namespace {

struct Arguments {
  std::string config;  // empty: the package's config/train.yaml (found at run time)
  bool resume = false;
  std::string resume_path;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> bags;
  bool print_config = false, list_keys = false;
};

// KEY=VALUE with a known key (a setting, as a launch file's args give it), or nothing.
bool isSetting(const std::string& arg) {
  const auto eq = arg.find('=');
  return eq != std::string::npos && TrainConfig::hasKey(arg.substr(0, eq));
}

// Every key of the YAML is an option too: --KEY VALUE, KEY in dash-case (--val-bags); the YAML's
// own spelling (--val_bags) is the deprecated alias.
void addKeyOptions(util::CommandLine& cl, Arguments& a) {
  TrainConfig defaults;
  const util::options::Fields fields = trainConfigFields(defaults);  // refers to `defaults`: only read here
  for (const auto& f : fields.all()) {
    const std::string key = f.key;
    cl.option("--" + util::dashCase(key), "VALUE", f.doc, util::options::valueText(f),
              [&a, key](const std::string& v) { a.overrides.emplace_back(key, v); });
    if (key.find('_') != std::string::npos) cl.alias("--" + key);
  }
}

// A model config given by name only ("model_lite.yaml") is also looked up in the package's config/.
std::string findModelConfig(const std::string& path) {
  if (fs::exists(path) || fs::path(path).is_absolute()) return path;
  try {
    const fs::path packaged = fs::path(util::packageDir()) / "config" / fs::path(path).filename();
    return fs::exists(packaged) ? packaged.string() : path;
  } catch (const std::runtime_error&) {
    return path;  // no package found: loading `path` names the missing file
  }
}

std::string configFile(const Arguments& a) { return a.config.empty() ? util::packageFile("config/train.yaml") : a.config; }

void applyOverrides(TrainConfig& c, const Arguments& a) {
  for (const auto& [k, v] : a.overrides) c.set(k, v);
  if (!a.bags.empty()) c.train_bags = a.bags;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  Arguments args;
  util::CommandLine cl("listereo_train", "[--config FILE] [--resume [CHECKPOINT]] [--KEY VALUE | --set KEY=VALUE]... [BAG...]",
                       "Trains LiStereo from rosbags: self-supervised, or supervised with --gt-topic; resumable; data-parallel\n"
                       "with --world-size/--rank over c10d. Writes to output_dir: checkpoint.pt, model.pt, train_log.csv,\n"
                       "val_log.csv, curves.png, train_config.yaml. SIGINT/SIGTERM write a checkpoint and exit (a second one kills).\n"
                       "Every key of the training YAML is an option too, in dash-case (--val-bags for val_bags); what each\n"
                       "key does: config/train.yaml and train/train_config.h.");
  cl.positional("BAG... | KEY=VALUE", "training bags (replace train_bags); KEY=VALUE sets a key, as a launch file's args do",
                [&](const std::string& arg) {
                  if (isSetting(arg)) args.overrides.push_back(util::options::splitSetting(arg));
                  else args.bags.push_back(arg);
                });
  cl.option("--config", args.config, "FILE", "training YAML (default: the package's config/train.yaml)");
  cl.option("--resume", "CHECKPOINT",
            "continue an interrupted run exactly (default CHECKPOINT: <output_dir>/checkpoint.pt);\n"
            "settings come from the checkpoint, only run keys (epochs, threads, ...) may change",
            "", [&](const std::string& v) {
              args.resume = true;
              args.resume_path = v;
            })
      .optionalValue([](const std::string& next) { return fs::path(next).extension() != ".bag" && !isSetting(next); });
  cl.option("--set", "KEY=VALUE", "set any key (lists as [a, b] or a,b); KEY as the YAML spells it", "",
            [&](const std::string& v) { args.overrides.push_back(util::options::splitSetting(v)); });
  cl.flag("--print-config", args.print_config, "print the effective configuration and exit");
  cl.flag("--list-keys", args.list_keys, "print every configuration key with its default and exit");
  addKeyOptions(cl, args);
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  try {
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
    if (config.rank == 0) util::writeFileAtomically(config.output_dir + "/train_config.yaml", config.toYaml());
    std::ostream quiet(nullptr);  // ranks > 0 print nothing (a stream without a buffer drops its input)
    std::ostream& out = config.rank == 0 ? std::cout : quiet;
    const auto stop = [] { return StopSignal::requested(); };
    BagSamples train = loadBagSamples(config.train_bags, config, BagRole::kTraining, out, stop);
    addBagSamples(train, config.self_supervised_bags, config, BagRole::kSelfSupervisedTraining, out, stop);
    RealPairSamples real = loadRealPairSamples(config, out, stop);  // never validated
    // Rank 0 alone validates.
    BagSamples val = config.rank == 0 ? loadBagSamples(config.val_bags, config, BagRole::kValidation, out, stop)
                                      : BagSamples{};

    const std::string description =
        train.description + (real.description.empty() || train.description.empty() ? "" : ", ") + real.description;
    Trainer trainer(config, model, {std::move(train.samples), std::move(val.samples), description, std::move(real.samples)},
                    out);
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
