# listereo_train: the paper's training settings (Zhang et al., LiStereo; docs/method.md, "Training"). Every key can
# be overridden on the command line: `--epochs 3` or `--set epochs=3`; `listereo_train --list-keys`
# prints them all. Relative paths in this file are relative to this file's folder.

# --- data ----------------------------------------------------------------------------------------
train_bags: []             # bags to train on (or give them as arguments)
val_bags: []               # held-out bags, validated after every epoch (none: no validation)
left_image_topic: /kitti/camera_color_left/image_raw      # kitti2bag's names (replay.launch's defaults)
left_info_topic: /kitti/camera_color_left/camera_info
right_image_topic: /kitti/camera_color_right/image_raw
right_info_topic: /kitti/camera_color_right/camera_info
cloud_topic: /kitti/velo/pointcloud
sparse_depth_topic: /kitti/camera_color_left/depth_sparse # 32FC1 [m]: bags of projected scans
lidar_input: auto          # auto (cloud when the bag has it) | cloud | sparse_depth
gt_topic: ""               # ground truth 32FC1 [m] for training: set it to train supervised
self_supervised_bags: []   # with gt_topic: more training bags read WITHOUT ground truth (self-supervised), mixed in
val_gt_topic: /kitti/camera_color_left/depth_gt           # validation scores it where a frame has it
real_pairs: []             # folders of real rectified stereo pairs (no LiDAR, no ground truth): photometric + smoothness only
real_pair_share: 0.25      # with real_pairs: share of each batch's slots drawn from them, in (0, 1)
pipeline: pipeline.yaml    # projection ranges and sync, as the node runs them (its keys can be overridden here)
max_frames: 0              # frames per bag, 0 = all
cache_dir: ""              # decoded samples; "" = <output_dir>/cache

# --- model ---------------------------------------------------------------------------------------
model_config: model_paper.yaml   # or model_lite.yaml (CPU); a checkpoint stores the config it used
limono: false              # LiMono: no right image branch, no correlation (the paper's Table I)
init_weights: ""           # fine-tuning: start from this checkpoint's weights (and its model config), step 0

# --- optimisation (the paper's) ------------------------------------------------------------------
epochs: 12
batch_size: 10             # per process; data-parallel: batch_size x world_size samples per step
learning_rate: 1.0e-4
lr_milestones: [6]         # after 6 epochs ...
lr_gamma: 0.5              # ... 1e-4 -> 5e-5
adam_beta1: 0.9
adam_beta2: 0.999
adam_eps: 1.0e-8
weight_decay: 0.0
crop_width: 1024           # [px] random crops from the bottom of the image; 0 x 0 = whole images
crop_height: 256
los: 1.0                   # level of sparsity at training time: fraction of LiDAR pixels kept
depth_target: input        # L_depth on: input (the returns given to the network, the paper) or scan (all, also LoS-dropped)
fusion_depth_loss: l1        # L_depth of a fill fusion's output: l1 (the paper's) or rmse (the KITTI ranking's)
freeze_fill_fusion: false  # true: a fill fusion's weights stay as loaded, the network below it learns
validity_weight: 1.0       # the validity head's loss (a model with validity_channels > 0); 0: not trained
validity_sky_weight: 1.0   # one no-surface (sky) pixel counts as this many surface pixels (1: calibrated)
train_only_validity: false # true: only the validity head learns, the rest stays as loaded (init_weights)
held_out_fraction: 0       # returns withheld from input and loss (listereo_eval's split: 0.2); 0 = none
held_out_seed: 20181001    # the split's pixel-hash seed (listereo_eval's)
alpha: 1.0                 # L_depth
beta: 0.5                  # L_photometric
gamma: 0.01                # L_smooth, self-supervised
gamma_supervised: 0.001    # L_smooth when gt_topic is set
ssim_weight: 0.85          # lambda1 of L_photometric
l1_weight: 0.2             # lambda2
seed: 1                    # initial weights, data order, crops, LoS pixels, augmentation draws

# --- augmentation (per sample, after crop and LoS; every one off by default; docs/network.md) --------
aug_flip: 0.0              # probability of a stereo flip: both images mirrored AND swapped, depth moved to the new left
aug_ring_keep: [1]         # ring subsampling factors, one drawn per sample: [1, 2, 4] = 64-, 32-, 16-beam patterns
aug_los_min: 1.0           # per-sample LoS uniform in [aug_los_min, 1] (on top of los); 1 = off
aug_extrinsic_deg: 0.0     # LiDAR-camera rotation jitter, uniform +-deg per axis (input only; the target stays)
aug_extrinsic_m: 0.0       # LiDAR-camera translation jitter, uniform +-m per axis (input only)
aug_ring_spacing_deg: 0.42 # rings from elevation bins of this size where a sample has none (projected-depth bags)
aug_brightness: 0.0        # added offset, uniform +-this, on [0, 1] intensities
aug_contrast: 0.0          # factor about mid-grey in [1 - this, 1 + this]
aug_gamma: 0.0             # exponent in [1 - this, 1 + this]
aug_colour: 0.0            # per-channel gain in [1 - this, 1 + this]
aug_noise: 0.0             # Gaussian noise, standard deviation up to this ([0, 1] intensities)
aug_blur: 0.0              # Gaussian blur, sigma up to this [px]
aug_stereo_difference: 0.0 # right image's change: (1 - this) x the left's + this x its own draw (0 = identical)

# --- run -----------------------------------------------------------------------------------------
output_dir: train_out      # checkpoint.pt, model.pt, train_log.csv, val_log.csv, curves.png, cache/
checkpoint_every: 200      # steps; also at the end and on SIGINT/SIGTERM; 0 = only then
log_every: 10              # steps between progress lines
threads: 0                 # torch intra-op threads, 0 = all cores
device: cpu                # cpu | cuda | cuda:N
precision: auto            # auto | float32 | bfloat16 (autocast-style mixed precision; auto: where the CPU has bf16)
channels_last: false       # NHWC activations: 0.8x the NCHW speed on a Zen 2 (AVX2) VM, docs/experiments.md; try on AVX-512
val_max_frames: 0          # validation frames per epoch, 0 = all
val_baselines: [ip_basic]  # listereo_eval baselines scored once, for reference
max_steps: 0               # stop after this many steps in total (a quick run), 0 = all epochs

# --- distributed data parallel (torch c10d; one process per rank) --------------------------------
world_size: 1
rank: 0
master_addr: 127.0.0.1     # rank 0 hosts the TCPStore rendezvous here
master_port: 29500
backend: auto              # auto (nccl for cuda where built with it, else gloo) | gloo | nccl
dist_timeout: 1800         # [s] how long a rank waits for the others (rank 0 validates between steps)
