# Parameters of the LiStereo nodelet and tools (private namespace, ROS parameter style).
# Units in brackets. The README's parameter table documents each one.

# Point cloud -> sparse depth projection
min_range: 2.5    # [m] LiDAR returns closer than this are dropped (the ego vehicle, mount)
max_range: 120.0  # [m] LiDAR returns farther than this are dropped (HDL-64E rated range)
