# The settings that decide what the network sees and what the node publishes (core/pipeline_options.h).
# One file for every reader, so that offline figures are those of the pipeline the vehicle runs:
# the nodelet (listereo.launch loads this file into its private namespace, beside listereo.yaml),
# listereo_train (train.yaml's `pipeline`), listereo_eval (--pipeline, this file by default) and the demo.
# Units in brackets; the README's parameter table documents each key.

# LiDAR -> sparse depth in the left camera
min_range: 2.5        # [m] LiDAR returns closer than this are dropped (the ego vehicle, mount)
max_range: 120.0      # [m] LiDAR returns farther than this are dropped (HDL-64E rated range)
min_depth: 0.1        # [m] returns with a camera depth below this are behind the camera

# Synchronization (message_filters, as image_pipeline)
approximate_sync: true
queue_size: 10
max_interval: 0.05    # [s] largest stamp spread within one synced set (ApproximateTime)

# Output
lidar_anchoring: true # correct the network's depth towards the LiDAR returns (core/lidar_anchoring.h)
mask_above_scan: false      # true: NaN depth/disparity/points above the LiDAR's top ring (off: the fill fusion extends the
                            # fills there and scores better than no depth, docs/experiments.md)
mask_above_scan_margin: 2   # [px] rows kept above the highest return, besides half the ring spacing
mask_above_scan_min_confidence: 0.70  # with a validity head: no depth above the top ring where the confidence is
                            # below this (only the stereo constrains it there); 0 = off
