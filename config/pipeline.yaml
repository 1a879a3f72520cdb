# The settings that decide what the network sees and what the node publishes (core/pipeline_options.h).
# One file for every reader, so that offline figures are those of the pipeline the vehicle runs:
# the nodelet (listereo.launch loads this file into its private namespace, beside listereo.yaml),
# listereo_train (train.yaml's `pipeline`), listereo_eval (--pipeline, this file by default) and the demo.
# Rendered from pipelineFields (src/core/pipeline_options.cpp) by `listereo_params --write`: edit the schema there,
# not this file (ctest parameter_files checks the two agree). Units in brackets.

# projection
min_range: 2.5                       # [m] LiDAR returns closer than this are dropped (the ego vehicle, mount); >= 0
max_range: 120.0                     # [m] LiDAR returns farther than this are dropped (an HDL-64E's rated range)
min_depth: 0.1                       # [m] returns with a camera depth below this are behind the camera; > 0

# sync
approximate_sync: true               # message_filters ApproximateTime; false: ExactTime, for bags whose topics share one stamp per frame
queue_size: 10                       # messages kept per input while waiting for a match; 1 to 100 (messages kept per input: each holds an image or a scan of megabytes)
max_interval: 0.05                   # [s] largest stamp spread within one synced set (ApproximateTime); >= 0 (0 = unbounded)

# output
lidar_anchoring: true                # multiply the network's depth by the locally smoothed LiDAR/prediction ratio (core/lidar_anchoring.h, not in the paper); false: the network's own output, after its fill fusion
mask_above_scan: false               # NaN depth, disparity and points (confidence 0) above the LiDAR's top ring (core/scan_coverage.h); false: the fills extended upwards, blended with the network
mask_above_scan_margin: 2            # [px] rows kept above the highest return, besides half the ring spacing measured in the scan; >= 0
mask_above_scan_min_confidence: 0.8  # with mask_above_scan false and a validity head: above the top ring, where only the stereo constrains the network, NaN depth and disparity where `confidence/image` is below this; 0 to 1 (a probability; 0 = off)
