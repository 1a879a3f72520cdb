#include "listereo/train/train_config.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "listereo/train/train_config_fields.h"
#include "listereo/util/options.h"

namespace listereo::train {
namespace {

namespace fs = std::filesystem;

// What a resumed run may change without breaking "the same run, continued": run length,
// output cadence, threads, where it validates and writes. Data, model and optimiser keys are fixed.
const std::set<std::string> kChangeableOnResume = {
    "epochs", "max_steps", "checkpoint_every", "log_every", "threads", "val_bags", "val_gt_topic",
    "val_max_frames", "val_baselines", "output_dir", "cache_dir", "rank", "master_addr", "master_port", "dist_timeout", "train_bags", "device",
    "precision", "channels_last"};  // the speed, not the model (the loss curves: scripts/check_mixed_precision.sh)

void require(bool ok, const std::string& what) { util::options::require(ok, "train config", what); }

// Read only: the fields of a const config are never written through.
util::options::Fields fieldsOf(const TrainConfig& c) { return trainConfigFields(const_cast<TrainConfig&>(c)); }

std::string resolve(const fs::path& dir, const std::string& p) {
  return p.empty() || fs::path(p).is_absolute() ? p : (dir / p).lexically_normal().string();
}

}  // namespace

// One list of keys drives parsing, writing, overriding and comparison (util/options.h).
util::options::Fields trainConfigFields(TrainConfig& c) {
  util::options::Fields fields;
  const auto f = [&fields](const char* key, auto& value) { fields.add(key, value); };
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
  f("real_pairs", c.real_pairs);
  f("real_pair_share", c.real_pair_share);
  f("pipeline", c.pipeline);
  fields.add(pipelineFields(c.pipeline_options));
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
  f("fusion_depth_loss", c.fusion_depth_loss);
  f("freeze_fill_fusion", c.freeze_fill_fusion);
  f("validity_weight", c.validity_weight);
  f("validity_sky_weight", c.validity_sky_weight);
  f("train_only_validity", c.train_only_validity);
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
  return fields;
}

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
  require(real_pairs.empty() || (real_pair_share > 0 && real_pair_share < 1),
          "real_pair_share must be in (0, 1) (the share of each batch from real_pairs), got " +
              std::to_string(real_pair_share));
  require(real_pairs.empty() || (crop_width > 0 && crop_height > 0),
          "real_pairs need crops (crop_width, crop_height > 0): a batch holds one size, and pairs and streets differ");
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
  require(fusion_depth_loss == "l1" || fusion_depth_loss == "rmse",
          "fusion_depth_loss must be l1 or rmse, got '" + fusion_depth_loss + "'");
  require(held_out_fraction >= 0 && held_out_fraction < 1, "held_out_fraction must be in [0, 1)");
  require(validity_weight >= 0 && validity_sky_weight >= 0, "validity_weight and validity_sky_weight must be >= 0");
  require(!train_only_validity || validity_weight > 0, "train_only_validity needs validity_weight > 0");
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
  util::options::setFromText(trainConfigFields(*this), key, value, "train config");
}

bool TrainConfig::hasKey(const std::string& key) {
  TrainConfig c;
  return trainConfigFields(c).find(key) != nullptr;
}

std::vector<std::string> TrainConfig::keys() {
  TrainConfig c;
  return trainConfigFields(c).keys();
}

std::string TrainConfig::toYaml() const { return util::options::writeYaml(fieldsOf(*this)); }

TrainConfig TrainConfig::fromYaml(const std::string& text, const std::string& source) {
  TrainConfig c;
  util::options::readYaml(text, trainConfigFields(c), source);
  return c;
}

bool TrainConfig::changeableOnResume(const std::string& key) { return kChangeableOnResume.count(key) > 0; }

std::string TrainConfig::differences(const TrainConfig& other, bool only_fixed_on_resume) const {
  std::string out;
  for (const auto& d : util::options::differences(fieldsOf(*this), fieldsOf(other)))
    if (!only_fixed_on_resume || !changeableOnResume(d.key))
      out += (out.empty() ? "" : ", ") + d.key + ": " + d.theirs + " -> " + d.mine;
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
    c.pipeline_options = file;
    util::options::readYaml(text.str(), pipelineFields(c.pipeline_options), "train config " + path,
                            /*unknown_keys_allowed=*/true);
  }
  c.model_config = resolve(dir, c.model_config);
  if (!c.init_weights.empty()) c.init_weights = resolve(dir, c.init_weights);
  for (auto& b : c.train_bags) b = resolve(dir, b);
  for (auto& b : c.val_bags) b = resolve(dir, b);
  for (auto& p : c.real_pairs) p = resolve(dir, p);
  return c;
}

}  // namespace listereo::train
