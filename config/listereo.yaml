# Parameters of the LiStereo nodelet (private namespace). The settings it shares with listereo_train and
# listereo_eval (projection ranges, sync, anchoring, mask above the scan) are in pipeline.yaml, loaded beside it.
# Units in brackets. The README's parameter table documents each one.

# Network
device: auto          # cpu, cuda or auto (CUDA when LibTorch has it and a GPU is present)
precision: auto       # auto (bfloat16 layers where the CPU has avx512_bf16/amx_bf16), float32 or bfloat16
threads: 0            # LibTorch intra-op threads; 0 = all cores

# Inputs
lidar_input: cloud    # cloud (PointCloud2 on velodyne_points) or sparse_depth (32FC1 on sparse_depth_in)
image_transport: raw  # transport of the image inputs (raw, compressed, ...)

# LiDAR -> left camera
tf_timeout: 0.1       # [s] to wait for the velodyne -> left optical transform at the cloud stamp
static_extrinsic: true  # look the transform up once and reuse it (a rigid mount)

# Outputs
points_decimation: 2  # every n-th pixel in each direction goes into `points`
points_max_range: 80.0  # [m] deeper pixels become NaN points
mask_saturated: false      # true: NaN (not d_max) where the network's depth saturates (README, "Depth range")
min_confidence: 0.10       # with a validity head: NaN depth, disparity and points where the confidence is below this; 0 = off (docs/network.md, "Confidence")
# Diagnostics ("LiStereo pipeline" on /diagnostics), over a sliding window of wall time (not /clock)
diagnostic_window: 10.0          # [s]
diagnostic_min_rate: 1.0         # [Hz] output rate below: WARN (only while an output has subscribers)
diagnostic_max_rate: 20.0        # [Hz] above: WARN
diagnostic_warn_drop_ratio: 0.2  # dropped / (dropped + published) at or above: WARN
diagnostic_error_drop_ratio: 0.5 # at or above: ERROR
diagnostic_warn_latency: 1.0     # [s] mean left stamp -> outputs out, at or above: WARN
diagnostic_error_latency: 5.0    # [s] at or above: ERROR
# Online adaptation (README, "Adapting to your vehicle"): self-supervised steps in a background thread
online_adaptation: false     # true: fine-tune the network on this vehicle's frames while the node runs
adaptation_period: 10        # a step on every n-th synced frame
adaptation_threads: 1        # LibTorch threads of the adapter thread
adaptation_save_period: 300.0  # [s] between saves of the adapted weights (and one at shutdown)
adaptation_output: ""        # the adapted weights' file; empty = not saved; never the model file
