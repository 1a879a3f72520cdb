# Parameters of the LiStereo nodelet (private namespace). The settings it shares with listereo_train and
# listereo_eval (projection ranges, sync, anchoring, mask above the scan) are in pipeline.yaml, loaded beside it.
# Rendered from src/nodelets/node_schema.cpp by `listereo_params --write`: edit the schema there,
# not this file (ctest parameter_files checks the two agree). Units in brackets.

# network
model: ""                         # LiStereo checkpoint; empty: the package's `models/listereo_lite.pt`, found at run time (util/package_paths.h)
device: "auto"                    # `cpu`, `cuda`, `cuda:N` or `auto` (CUDA when LibTorch has it and a GPU is present)
precision: "auto"                 # `auto`: bfloat16 layers where the CPU has avx512_bf16 or amx_bf16, float32 elsewhere and on CUDA; the disparity distribution and soft argmax are float32 either way; auto | float32 | bfloat16
threads: 0                        # LibTorch intra-op threads; more than the cores present are lowered to them; >= 0 (0 = all cores)

# inputs
lidar_input: "cloud"              # `cloud` (PointCloud2 on velodyne_points) or `sparse_depth` (32FC1 on sparse_depth_in); cloud | sparse_depth
image_transport: "raw"            # transport of the image inputs (`compressed`, ...); one whose plugin is not installed (Debian 12 ships no `compressed`) falls back to `raw` with an error naming the plugin and a WARN diagnostic

# extrinsic
tf_timeout: 0.1                   # [s] wait for the LiDAR -> left optical transform at the cloud stamp; 0 to 60
static_extrinsic: true            # look the transform up once and reuse it (a rigid mount)

# output
points_decimation: 2              # [px] every n-th pixel in each direction goes into `points`; >= 1 (1 = every pixel)
points_max_range: 80.0            # [m] deeper pixels become NaN points; > 0
mask_saturated: false             # NaN (not d_max) where the network's depth saturates (README, "Depth range")
min_confidence: 0.1               # with a validity head (the shipped model has one): NaN depth and disparity, and no point, where `confidence/image`, the probability that the depth is within max(1 m, 5 %), is below this; a model without one is never thresholded (README, "Confidence"); 0 to 1 (0 = off)

# diagnostics
diagnostic_window: 10.0           # [s] sliding window of wall time of the values below (not /clock: under a replay it starts at 0 and stops with the bag); > 0 and <= 86400
diagnostic_min_rate: 1.0          # [Hz] output rate below: WARN (once a full window has passed and an output has subscribers); > 0
diagnostic_max_rate: 20.0         # [Hz] output rate above: WARN; > 0
diagnostic_warn_drop_ratio: 0.2   # dropped / (dropped + published) at or above: WARN; > 0
diagnostic_error_drop_ratio: 0.5  # dropped / (dropped + published) at or above: ERROR; > 0
diagnostic_warn_latency: 1.0      # [s] mean latency, left stamp -> outputs out, at or above: WARN; > 0 and <= 86400
diagnostic_error_latency: 5.0     # [s] mean latency, left stamp -> outputs out, at or above: ERROR; > 0 and <= 86400

# adaptation
online_adaptation: false          # fine-tune the network on the incoming frames in a background thread (README, "Adapting to your vehicle")
adaptation_period: 10             # [frames] a self-supervised step on every n-th synced frame; >= 1 (1 = every synced frame)
adaptation_threads: 1             # LibTorch intra-op threads of the adapter thread (the Engine keeps `threads`); at most the cores present; >= 1
adaptation_save_period: 300.0     # [s] between saves of the adapted weights (atomic), and one at shutdown; > 0 and <= 86400
adaptation_output: ""             # file of the adapted weights; empty = not saved (a warning); the model file is refused
