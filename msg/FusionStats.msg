# Per-frame statistics of the LiStereo dense-depth nodelet.
# header.stamp equals the stamp of the left image the frame was made from.
std_msgs/Header header

# Per-stage latency [ms]
float32 sync_wait_ms        # left image stamp -> synchronized set handed to the worker
float32 projection_ms       # point cloud -> sparse depth image
float32 preprocessing_ms    # normalisation, depth inversion, padding
float32 network_ms          # LiStereo forward pass
float32 publishing_ms       # conversion and publication of all outputs

uint32 lidar_points_in_image  # points that landed in the left image after the z-buffer
float32 sparse_density        # fraction of left pixels with a LiDAR depth [0,1]
float32 above_scan_fraction   # fraction of left pixels blanked above the LiDAR's top ring (mask_above_scan) [0,1]
uint64 frames_dropped         # frames replaced in the one-slot queue since start
string device                 # "cpu" or "cuda:N"

# The non-network part of a frame per stage [ms] (appended after the fields above; 0 = the stage did not run)
float32 conversion_ms         # image, camera_info and cloud messages -> core images and points
float32 tf_ms                 # LiDAR -> left optical transform (a cache hit with static_extrinsic)
float32 anchoring_ms          # LiDAR anchoring of the network's depth (inside preprocessing_ms' Engine call)
float32 mask_ms               # mask above the scan's top ring
float32 depth_msg_ms          # depth/image + camera_info (and sparse_depth/image, confidence/image) built and sent
float32 disparity_msg_ms      # disparity built and sent
float32 points_msg_ms         # points built and sent
