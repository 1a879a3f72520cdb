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
diagnostic_min_rate: 1.0   # [Hz] below: the depth rate diagnostic warns
diagnostic_max_rate: 20.0  # [Hz]
