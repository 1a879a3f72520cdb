# Parameters of the LiStereo nodelet (private namespace) and of the tools that share them.
# Units in brackets. The README's parameter table documents each one.

# Network
device: auto          # cpu, cuda or auto (CUDA when LibTorch has it and a GPU is present)
threads: 0            # LibTorch intra-op threads; 0 = all cores
lidar_anchoring: true # correct the network's depth towards the LiDAR returns (core/lidar_anchoring.h)

# Synchronization (message_filters, as image_pipeline)
approximate_sync: true
queue_size: 10
max_interval: 0.05    # [s] largest stamp spread within one synced set (ApproximateTime)
lidar_input: cloud    # cloud (PointCloud2 on velodyne_points) or sparse_depth (32FC1 on sparse_depth_in)
image_transport: raw  # transport of the image inputs (raw, compressed, ...)

# LiDAR -> left camera
tf_timeout: 0.1       # [s] to wait for the velodyne -> left optical transform at the cloud stamp
static_extrinsic: true  # look the transform up once and reuse it (a rigid mount)
min_range: 2.5        # [m] LiDAR returns closer than this are dropped (the ego vehicle, mount)
max_range: 120.0      # [m] LiDAR returns farther than this are dropped (HDL-64E rated range)

# Outputs
points_decimation: 2  # every n-th pixel in each direction goes into `points`
points_max_range: 80.0  # [m] deeper pixels become NaN points
mask_above_scan: true   # NaN depth/disparity/points above the LiDAR's top ring, where nothing constrains the network
mask_above_scan_margin: 2  # [px] rows kept above the highest return, besides half the ring spacing
mask_saturated: false      # true: NaN (not d_max) where the network's depth saturates (README, "Depth range")
# Diagnostics ("LiStereo pipeline" on /diagnostics), over a sliding window of wall time (not /clock)
diagnostic_window: 10.0          # [s]
diagnostic_min_rate: 1.0         # [Hz] output rate below: WARN (only while an output has subscribers)
diagnostic_max_rate: 20.0        # [Hz] above: WARN
diagnostic_warn_drop_ratio: 0.2  # dropped / (dropped + published) at or above: WARN
diagnostic_error_drop_ratio: 0.5 # at or above: ERROR
diagnostic_warn_latency: 1.0     # [s] mean left stamp -> outputs out, at or above: WARN
diagnostic_error_latency: 5.0    # [s] at or above: ERROR
