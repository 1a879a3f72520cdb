#include "listereo/train/train_config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace listereo::train {
namespace {

namespace fs = std::filesystem;

// One list of keys drives parsing, writing, overriding and comparison.
template <class Config, class F>
void forEachField(Config& c, F&& f) {
  f("train_bags", c.train_bags);
  f("val_bags", c.val_bags);
  f("left_image_topic", c.left_image_topic);
  f("left_info_topic", c.left_info_topic);
  f("right_image_topic", c.right_image_topic);
  f("right_info_topic", c.right_info_topic);
  f("cloud_topic", c.cloud_topic);
  f("sparse_depth_topic", c.sparse_depth_topic);
  f("lidar_input", c.lidar_input);
  f("gt_topic", c.gt_topic);
  f("self_supervised_bags", c.self_supervised_bags);
  f("val_gt_topic", c.val_gt_topic);
  f("pipeline", c.pipeline);
  forEachPipelineKey(c.pipeline_options, [&](const char* key, auto& field, const char*) { f(key, field); });
  f("max_frames", c.max_frames);
  f("cache_dir", c.cache_dir);
  f("model_config", c.model_config);
  f("limono", c.limono);
  f("init_weights", c.init_weights);
  f("epochs", c.epochs);
  f("batch_size", c.batch_size);
  f("learning_rate", c.learning_rate);
  f("lr_milestones", c.lr_milestones);
  f("lr_gamma", c.lr_gamma);
  f("adam_beta1", c.adam_beta1);
  f("adam_beta2", c.adam_beta2);
  f("adam_eps", c.adam_eps);
  f("weight_decay", c.weight_decay);
  f("crop_width", c.crop_width);
  f("crop_height", c.crop_height);
  f("los", c.los);
  f("depth_target", c.depth_target);
  f("held_out_fraction", c.held_out_fraction);
  f("held_out_seed", c.held_out_seed);
  f("alpha", c.alpha);
  f("beta", c.beta);
  f("gamma", c.gamma);
  f("gamma_supervised", c.gamma_supervised);
  f("ssim_weight", c.ssim_weight);
  f("l1_weight", c.l1_weight);
  f("seed", c.seed);
  f("aug_flip", c.augmentation.flip);
  f("aug_ring_keep", c.augmentation.lidar.ring_keep_every);
  f("aug_los_min", c.augmentation.lidar.los_min);
  f("aug_extrinsic_deg", c.augmentation.lidar.extrinsic_deg);
  f("aug_extrinsic_m", c.augmentation.lidar.extrinsic_m);
  f("aug_ring_spacing_deg", c.augmentation.lidar.ring_spacing_deg);
  f("aug_brightness", c.augmentation.image.brightness);
  f("aug_contrast", c.augmentation.image.contrast);
  f("aug_gamma", c.augmentation.image.gamma);
  f("aug_colour", c.augmentation.image.colour);
  f("aug_noise", c.augmentation.image.noise);
  f("aug_blur", c.augmentation.image.blur);
  f("aug_stereo_difference", c.augmentation.image.stereo_difference);
  f("output_dir", c.output_dir);
  f("checkpoint_every", c.checkpoint_every);
  f("log_every", c.log_every);
  f("threads", c.threads);
  f("device", c.device);
  f("precision", c.precision);
  f("channels_last", c.channels_last);
  f("val_max_frames", c.val_max_frames);
  f("val_baselines", c.val_baselines);
  f("max_steps", c.max_steps);
  f("world_size", c.world_size);
  f("rank", c.rank);
  f("master_addr", c.master_addr);
  f("master_port", c.master_port);
  f("backend", c.backend);
  f("dist_timeout", c.dist_timeout);
}

// What a resumed run may change without breaking "the same run, continued": run length,
// output cadence, threads, where it validates and writes. Data, model and optimiser keys are fixed.
const std::set<std::string> kChangeableOnResume = {
    "epochs", "max_steps", "checkpoint_every", "log_every", "threads", "val_bags", "val_gt_topic",
    "val_max_frames", "val_baselines", "output_dir", "cache_dir", "rank", "master_addr", "master_port", "dist_timeout", "train_bags", "device",
    "precision", "channels_last"};  // the speed, not the model (the loss curves: scripts/check_mixed_precision.sh)

template <class T>
void parse(const YAML::Node& n, T& out) {
  out = n.as<T>();
}
template <class T>
void parse(const YAML::Node& n, std::vector<T>& out) {
  if (n.IsNull()) return out.clear();
  if (!n.IsSequence()) throw std::invalid_argument("expected a list");
  out = n.as<std::vector<T>>();
}

template <class T>
std::string emit(const T& v) {
  YAML::Emitter e;
  if constexpr (std::is_same_v<T, std::uint64_t>) e << static_cast<unsigned long long>(v);
  else if constexpr (std::is_same_v<T, double>) e << YAML::Precision(17) << v;
  else if constexpr (std::is_same_v<T, std::string>) e << YAML::DoubleQuoted << v;
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) e << YAML::Flow << YAML::DoubleQuoted << v;
  else if constexpr (std::is_same_v<T, std::vector<int>>) e << YAML::Flow << v;
  else e << v;
  return e.c_str();
}

template <class T>
void parseInto(const YAML::Node& n, T& out, const std::string& key, const std::string& source) {
  try {
    parse(n, out);
  } catch (const std::exception& e) {
    throw std::invalid_argument(source + ": key '" + key + "': cannot read '" + YAML::Dump(n) + "' (" + e.what() + ")");
  }
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("train config: " + what);
}

std::string joinKeys() {
  std::string s;
  for (const auto& k : TrainConfig::keys()) s += (s.empty() ? "" : ", ") + k;
  return s;
}

std::string resolve(const fs::path& dir, const std::string& p) {
  return p.empty() || fs::path(p).is_absolute() ? p : (dir / p).lexically_normal().string();
}

}  // namespace

double TrainConfig::learningRateAt(int epoch) const {
  double lr = learning_rate;
  for (int m : lr_milestones)
    if (epoch >= m) lr *= lr_gamma;
  return lr;
}

void TrainConfig::validate() const {
  require(lidar_input == "auto" || lidar_input == "cloud" || lidar_input == "sparse_depth",
          "lidar_input must be auto, cloud or sparse_depth, got '" + lidar_input + "'");
  require(self_supervised_bags.empty() || supervised(),
          "self_supervised_bags mix self-supervised bags into supervised training: set gt_topic too "
          "(without it every bag is self-supervised: add them to train_bags)");
  try {
    pipeline_options.validate();
  } catch (const std::invalid_argument& e) {
    require(false, e.what());
  }
  require(max_frames >= 0, "max_frames must be >= 0 (0 = all)");
  require(epochs >= 1, "epochs must be >= 1");
  require(batch_size >= 1, "batch_size must be >= 1");
  require(learning_rate > 0 && lr_gamma > 0, "learning_rate and lr_gamma must be > 0");
  for (int m : lr_milestones) require(m >= 1, "lr_milestones must be epochs >= 1");
  require(adam_beta1 >= 0 && adam_beta1 < 1 && adam_beta2 >= 0 && adam_beta2 < 1, "adam_beta1/2 must be in [0, 1)");
  require(adam_eps > 0 && weight_decay >= 0, "adam_eps must be > 0 and weight_decay >= 0");
  require(crop_width >= 0 && crop_height >= 0 && (crop_width == 0) == (crop_height == 0),
          "crop_width and crop_height must both be > 0, or both 0 (whole images)");
  require(los > 0 && los <= 1, "los must be in (0, 1]");
  require(depth_target == "input" || depth_target == "scan", "depth_target must be input or scan, got '" + depth_target + "'");
  require(held_out_fraction >= 0 && held_out_fraction < 1, "held_out_fraction must be in [0, 1)");
  try {
    augmentation.validate();
  } catch (const std::invalid_argument& e) {
    require(false, e.what());
  }
  require(alpha >= 0 && beta >= 0 && gamma >= 0 && gamma_supervised >= 0, "loss weights must be >= 0");
  require(alpha + beta > 0, "alpha and beta are both 0: nothing to learn from");
  require(ssim_weight >= 0 && l1_weight >= 0, "ssim_weight and l1_weight must be >= 0");
  require(checkpoint_every >= 0 && log_every >= 1, "checkpoint_every must be >= 0 and log_every >= 1");
  require(threads >= 0, "threads must be >= 0 (0 = all cores)");
  require(device == "cpu" || device == "cuda" || device.rfind("cuda:", 0) == 0, "device must be cpu or cuda[:N]");
  require(precision == "auto" || precision == "float32" || precision == "bfloat16",
          "precision must be auto, float32 or bfloat16, got '" + precision + "'");
  require(val_max_frames >= 0 && max_steps >= 0, "val_max_frames and max_steps must be >= 0");
  require(world_size >= 1 && rank >= 0 && rank < world_size, "need world_size >= 1 and 0 <= rank < world_size");
  require(master_port > 0 && master_port < 65536, "master_port must be in 1..65535");
  require(backend == "auto" || backend == "gloo" || backend == "nccl", "backend must be auto, gloo or nccl");
  require(dist_timeout > 0, "dist_timeout must be > 0 [s]");
  require(!output_dir.empty(), "output_dir must not be empty");
}

void TrainConfig::set(const std::string& key, const std::string& value) {
  bool found = false;
  forEachField(*this, [&](const char* k, auto& field) {
    if (key != k) return;
    found = true;
    YAML::Node n;
    try {
      n = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("--" + key + ": cannot parse '" + value + "': " + e.what());
    }
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, std::string>) {
      field = value;  // verbatim: a topic or path is never reinterpreted as YAML
    } else if constexpr (std::is_same_v<T, std::vector<std::string>> || std::is_same_v<T, std::vector<int>>) {
      if (!n.IsSequence() && !n.IsNull()) n = YAML::Load("[" + value + "]");  // "a.bag,b.bag"
      parseInto(n, field, key, "command line");
    } else {
      parseInto(n, field, key, "command line");
    }
  });
  if (!found) throw std::invalid_argument("unknown train config key '" + key + "' (keys: " + joinKeys() + ")");
}

bool TrainConfig::hasKey(const std::string& key) {
  const auto k = keys();
  return std::find(k.begin(), k.end(), key) != k.end();
}

std::vector<std::string> TrainConfig::keys() {
  std::vector<std::string> out;
  TrainConfig c;
  forEachField(c, [&](const char* k, const auto&) { out.emplace_back(k); });
  return out;
}

std::string TrainConfig::toYaml() const {
  std::string out;
  forEachField(*this, [&](const char* k, const auto& v) { out += std::string(k) + ": " + emit(v) + "\n"; });
  return out;
}

TrainConfig TrainConfig::fromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  TrainConfig c;
  if (root.IsNull()) return c;
  if (!root.IsMap()) throw std::invalid_argument(source + ": expected a map of key: value");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!hasKey(key)) throw std::invalid_argument(source + ": unknown key '" + key + "' (keys: " + joinKeys() + ")");
    forEachField(c, [&](const char* k, auto& field) {
      if (key == k) parseInto(kv.second, field, key, source);
    });
  }
  return c;
}

bool TrainConfig::changeableOnResume(const std::string& key) { return kChangeableOnResume.count(key) > 0; }

std::string TrainConfig::differences(const TrainConfig& other, bool only_fixed_on_resume) const {
  std::vector<std::string> mine, theirs;
  forEachField(*this, [&](const char*, const auto& v) { mine.push_back(emit(v)); });
  forEachField(other, [&](const char*, const auto& v) { theirs.push_back(emit(v)); });
  const auto names = keys();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (mine[i] == theirs[i] || (only_fixed_on_resume && changeableOnResume(names[i]))) continue;
    out += (out.empty() ? "" : ", ") + names[i] + ": " + theirs[i] + " -> " + mine[i];
  }
  return out;
}

TrainConfig loadTrainConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("train config " + path + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  TrainConfig c = TrainConfig::fromYaml(text.str(), "train config " + path);
  const fs::path dir = fs::path(path).parent_path();
  if (!c.pipeline.empty()) {
    // The pipeline file gives every pipeline key the train YAML itself does not set.
    c.pipeline = resolve(dir, c.pipeline);
    PipelineOptions file;
    try {
      file = loadPipelineOptions(c.pipeline);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument("train config " + path + ": " + e.what());
    }
    // Start from the file, then take the train YAML's own pipeline keys again (fromYaml read and checked them).
    const YAML::Node root = YAML::Load(text.str());
    c.pipeline_options = file;
    forEachPipelineKey(c.pipeline_options, [&](const char* key, auto& field, const char*) {
      if (root[key]) field = root[key].as<std::decay_t<decltype(field)>>();
    });
  }
  c.model_config = resolve(dir, c.model_config);
  if (!c.init_weights.empty()) c.init_weights = resolve(dir, c.init_weights);
  for (auto& b : c.train_bags) b = resolve(dir, b);
  for (auto& b : c.val_bags) b = resolve(dir, b);
  return c;
}

}  // namespace listereo::train
