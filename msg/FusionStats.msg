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
