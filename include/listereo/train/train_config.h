#pragma once
/// @file TrainConfig: every setting of a training run (config/train.yaml). Keys are flat so that
/// each can be overridden on the command line (`--key value` or `--set key=value`); a checkpoint
/// stores the whole configuration so that `--resume` rebuilds the run it interrupted.

#include <cstdint>
#include <string>
#include <vector>

#include "listereo/core/pipeline_options.h"
#include "listereo/data/augmentation.h"

namespace listereo::train {

struct TrainConfig {
  // --- data: bags, topics (kitti2bag's names by default), sync and projection
  std::vector<std::string> train_bags;  ///< bags to train on (also the tool's positional arguments)
  std::vector<std::string> val_bags;    ///< held-out bags, validated after every epoch; empty = none
  std::string left_image_topic = "/kitti/camera_color_left/image_raw";
  std::string left_info_topic = "/kitti/camera_color_left/camera_info";
  std::string right_image_topic = "/kitti/camera_color_right/image_raw";
  std::string right_info_topic = "/kitti/camera_color_right/camera_info";
  std::string cloud_topic = "/kitti/velo/pointcloud";
  std::string sparse_depth_topic = "/kitti/camera_color_left/depth_sparse";  ///< 32FC1 [m], bags without scans
  std::string lidar_input = "auto";  ///< auto | cloud | sparse_depth
  /// Ground truth 32FC1 [m] for training; non-empty = supervised (L_depth on the ground truth,
  /// gamma_supervised). Frames without it are skipped.
  std::string gt_topic;
  /// Training bags read without their ground truth (L_depth on their own returns, self-supervised),
  /// mixed with the supervised train_bags: e.g. synthetic streets supervised on gt_topic plus real
  /// recordings self-supervised. Needs gt_topic. Batches then mix the two in proportion to their samples.
  std::vector<std::string> self_supervised_bags;
  std::string val_gt_topic = "/kitti/camera_color_left/depth_gt";  ///< scored when a val frame has it
  /// Folders of real rectified stereo pairs without LiDAR or ground truth (data/stereo_pair_folder.h), or
  /// their calibration YAMLs: photometric and smoothness terms only (no sparse input, no L_depth target),
  /// real_pair_share of the batch slots; never validated. With gt_topic they make a mix (mixedSupervision).
  std::vector<std::string> real_pairs;
  double real_pair_share = 0.25;  ///< of each batch's slots, in (0, 1); exact over steps (data/mixed_epoch_order.h)
  /// The node's projection and sync (config/pipeline.yaml, core/pipeline_options.h), so that the
  /// network trains on the sparse depth the node gives it. Its keys are train keys too (min_range,
  /// approximate_sync, ...): a value in the train YAML or on the command line overrides the file.
  std::string pipeline;        ///< the pipeline YAML (relative: to the train YAML's folder); "" = the defaults
  PipelineOptions pipeline_options;
  int max_frames = 0;          ///< per bag, 0 = all
  std::string cache_dir;       ///< decoded-sample cache; empty = <output_dir>/cache

  // --- model
  std::string model_config = "model_paper.yaml";  ///< relative paths: to the train YAML's folder
  bool limono = false;                            ///< LiMono: the model without the right branch
  /// Fine-tuning: a checkpoint (or model.pt) whose weights start this run, with a fresh optimiser
  /// at step 0; its stored model config is used (model_config and limono are then ignored).
  /// "" = truncated-normal initialisation from seed.
  std::string init_weights;

  // --- optimisation (the paper's settings)
  int epochs = 12;
  int batch_size = 10;                    ///< per process; the effective batch is batch_size * world_size
  double learning_rate = 1e-4;
  std::vector<int> lr_milestones{6};      ///< after this many epochs the rate is multiplied by lr_gamma
  double lr_gamma = 0.5;                  ///< 1e-4 -> 5e-5 after epoch 6
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-8;
  double weight_decay = 0;
  int crop_width = 1024, crop_height = 256;  ///< random crops from the bottom [px]; 0 = whole image
  double los = 1.0;                       ///< level of sparsity at training time: fraction of LiDAR pixels kept
  /// L_depth's target in self-supervised mode: "input" = the returns the network was given (the
  /// paper), "scan" = every return of the scan, also those LoS dropped (they teach filling in between)
  std::string depth_target = "input";
  /// L_depth of the fill fusion's output (fill_fusion_channels > 0): "l1" (the paper's, as on the network's own
  /// output) or "rmse" (the KITTI ranking's; the network's own output keeps L1)
  std::string fusion_depth_loss = "l1";
  /// The fill fusion's weights stay as loaded (no gradient, no Adam step): the network below it still learns.
  bool freeze_fill_fusion = false;
  /// The validity head (a model with validity_channels > 0; net/validity_loss.h): its loss's weight in the
  /// objective, where a batch has targets (0: the head is not trained), and how many surface pixels one
  /// no-surface (sky) pixel counts as (1: a plain mean, which keeps the probability calibrated).
  double validity_weight = 1.0;
  double validity_sky_weight = 1.0;
  /// Only the validity head learns: every other weight and BatchNorm statistic stays as loaded (the network
  /// runs in eval mode), so a head can be fitted to a trained model (init_weights) in minutes.
  bool train_only_validity = false;
  /// Returns withheld from input and loss alike with data's holdOutSparse (the listereo_eval protocol),
  /// so a model can be fine-tuned on the frames it is later scored on without seeing the scored pixels.
  double held_out_fraction = 0;           ///< 0 = none; listereo_eval withholds 0.2
  std::uint64_t held_out_seed = 20181001; ///< listereo_eval's seed
  double alpha = 1.0, beta = 0.5, gamma = 0.01;  ///< loss weights: depth, photometric, smoothness
  double gamma_supervised = 0.001;        ///< gamma when gt_topic is set
  double ssim_weight = 0.85, l1_weight = 0.2;    ///< lambda1, lambda2 of the photometric term
  std::uint64_t seed = 1;                 ///< weights, data order, crops, LoS pixels, augmentation draws

  /// Keys aug_flip, aug_ring_keep, aug_los_min, aug_extrinsic_deg/_m, aug_ring_spacing_deg,
  /// aug_brightness/contrast/gamma/colour/noise/blur, aug_stereo_difference (data/augmentation.h);
  /// every change off by default.
  data::Augmentation augmentation;

  // --- run
  std::string output_dir = "train_out";  ///< checkpoints, train_log.csv, val_log.csv, curves.png, cache
  int checkpoint_every = 200;   ///< steps between checkpoints (and at the end, and on SIGINT/SIGTERM); 0 = end only
  int log_every = 10;           ///< steps between progress lines
  int threads = 0;              ///< torch::set_num_threads; 0 = all cores
  std::string device = "cpu";   ///< cpu | cuda
  /// auto | float32 | bfloat16: bfloat16 = autocast-style mixed precision (convolutions in bf16, float32
  /// master weights, Adam state, distribution and losses); auto = bfloat16 where the CPU has bf16 (net/inference_copy.h)
  std::string precision = "auto";
  /// NHWC activations (the weights stay NCHW). Off by default: 0.8x the NCHW steps/s on vm2's Zen 2
  /// (docs/experiments.md, "Channels-last, folded BatchNorm, bfloat16"); try it on an AVX-512 CPU.
  bool channels_last = false;
  int val_max_frames = 0;       ///< validation frames per epoch, 0 = all
  std::vector<std::string> val_baselines{"ip_basic"};  ///< listereo_eval baselines scored once for reference
  int max_steps = 0;            ///< stop after this many steps in total (quick runs, tests); 0 = all epochs

  // --- distributed data parallel (torch c10d)
  int world_size = 1;
  int rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  std::string backend = "auto";  ///< auto (nccl on cuda, else gloo) | gloo | nccl
  double dist_timeout = 1800;    ///< [s] how long a rank waits for the others (rendezvous, each step)

  bool supervised() const { return !gt_topic.empty(); }
  /// Supervised train_bags mixed with samples without ground truth: self_supervised_bags, real_pairs.
  bool mixedSupervision() const { return supervised() && (!self_supervised_bags.empty() || !real_pairs.empty()); }
  /// The decoded-sample cache's folder.
  std::string cacheFolder() const { return cache_dir.empty() ? output_dir + "/cache" : cache_dir; }
  /// gamma of the current mode; a mix uses the self-supervised gamma: its samples without ground
  /// truth need the stronger smoothness prior between their returns.
  double smoothnessWeight() const { return supervised() && !mixedSupervision() ? gamma_supervised : gamma; }
  /// Learning rate during epoch `epoch` (0-based).
  double learningRateAt(int epoch) const;

  /// @throws std::invalid_argument naming the first key whose value is out of range.
  void validate() const;

  /// Sets one key from its YAML text ("12", "[a.bag, b.bag]", "true"). A list key also takes a
  /// comma-separated list ("a.bag,b.bag").
  /// @throws std::invalid_argument for an unknown key (listing the known ones) or a bad value.
  void set(const std::string& key, const std::string& value);
  static bool hasKey(const std::string& key);
  static std::vector<std::string> keys();

  /// Every key as YAML (what checkpoints store).
  std::string toYaml() const;
  /// @param source names the origin in error messages. Keys not given keep their defaults.
  /// @throws std::invalid_argument on bad YAML, unknown keys or bad values.
  static TrainConfig fromYaml(const std::string& text, const std::string& source = "train config");

  /// Keys that `--resume` may change: everything else fixes the data order, the model or the
  /// optimisation, and changing it would not continue the same run.
  static bool changeableOnResume(const std::string& key);
  /// Keys whose values differ, comma-separated; empty when equal.
  std::string differences(const TrainConfig& other, bool only_fixed_on_resume = false) const;
};

/// Loads a YAML file; relative paths inside (model_config, bags) are resolved against its folder.
/// @throws std::invalid_argument naming the file when it is missing or invalid.
TrainConfig loadTrainConfig(const std::string& path);

}  // namespace listereo::train
