# Per-frame statistics of the LiStereo dense-depth nodelet.
# header.stamp equals the stamp of the left image the frame was made from.
std_msgs/Header header

# Latency of each stage of the frame [ms], in the order they run; 0 = the stage did not run. Each is
# measured around that stage alone; on CUDA the device is synchronised before a time is read, so a
# stage's kernels count in its own field. Apart from sync_wait_ms and publishing_ms (the sum of the
# three *_msg_ms and the rest of the publication), the stages add up to at most total_ms.
float32 sync_wait_ms        # left image stamp -> synchronized set handed to the worker (ROS time)
float32 conversion_ms       # image, camera_info and cloud (or sparse depth) messages -> core images and points
float32 tf_ms               # LiDAR -> left optical transform (a cache hit with static_extrinsic)
float32 projection_ms       # point cloud -> sparse depth image (z-buffer)
float32 preprocessing_ms    # images and sparse depth -> the network's input tensors (normalisation, depth inversion, device copy)
float32 network_ms          # LiStereo forward pass
float32 confidence_ms       # confidence from the disparity distribution, upsampled to the input size
float32 output_ms           # depth, disparity and confidence tensors -> images (device -> host)
float32 anchoring_ms        # LiDAR anchoring of the network's depth (0 with anchoring off or without returns)
float32 mask_ms             # blanking above the scan's top ring (and at d_max with mask_saturated)
float32 depth_msg_ms        # depth/image + camera_info (and sparse_depth/image, confidence/image) built and sent
float32 disparity_msg_ms    # disparity built and sent
float32 points_msg_ms       # points built and sent
float32 publishing_ms       # all outputs built and sent (the three above included)
float32 total_ms            # the worker's whole frame: set taken from the queue -> this message filled

uint32 lidar_points_in_image  # points that landed in the left image after the z-buffer
float32 sparse_density        # fraction of left pixels with a LiDAR depth [0,1]
float32 above_scan_fraction   # fraction of left pixels blanked above the LiDAR's top ring (mask_above_scan) [0,1]
uint64 frames_dropped         # frames replaced in the one-slot queue since start
string device                 # "cpu" or "cuda:N"

# Online adaptation (online_adaptation:=true; all 0 and false otherwise), as on /diagnostics
bool adaptation_on                     # the adapter runs
uint64 adaptation_steps                # optimiser steps since the start (reverted ones included)
float32 adaptation_last_loss           # the last step's total self-supervised loss
float32 adaptation_l1_m                # [m] at the last check: the adapted weights' L1 on that frame's returns
float32 adaptation_start_l1_m          # [m] ... and the starting weights' on the same frame
uint64 adaptation_reverts              # times the guard put the starting weights back
uint64 adaptation_weights_published    # adapted weights handed to inference
uint64 adaptation_frames_dropped       # frames taken for a step but dropped: the adapter's queue was full
uint64 adaptation_frames_without_lidar # frames due for a step but skipped: no LiDAR return to guard it with
float32 adaptation_s_per_step          # [s] wall clock of a step, the mean so far
