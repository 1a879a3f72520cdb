<?xml version="1.0"?>
<package format="3">
  <name>listereo</name>
  <version>0.1.0</version>
  <description>
    LiStereo: dense depth from a rectified stereo pair and a sparse Velodyne scan
    (Zhang et al., "LiStereo: Generate Dense Depth Maps from LIDAR and Stereo Imagery"),
    trained self-supervised from rosbags. A ROS-free core (camera model, projection,
    KITTI formats, metrics), a LibTorch network, and ROS nodelets and tools around them.
  </description>
  <maintainer email="listereo@example.org">listereo developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>stereo_msgs</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>message_filters</depend>
  <depend>rosbag</depend>
  <!-- PCL and pcl_conversions: listereo_bench's cloud_* and points_msg_* cases, the comparison that keeps the
       hand-written PLY writer and points message (docs/BENCHMARKS.md, "Cloud files and the points message"). -->
  <depend>pcl_conversions</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>  <!-- `opencv` is no rosdep key -->
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <!-- LibTorch has no rosdep key in the default rosdistro; on Debian it is libtorch-dev
       (see README "Ubuntu 20.04 + ROS Noetic"). -->

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <!-- vehicle.launch: static_transform_publisher (tf2_ros's node, which Debian ships in tf2-tools, the
       tf2_tools key; elsewhere tf2_tools depends on tf2_ros) and image_proc's debayer and rectify nodelets. -->
  <exec_depend>tf2_tools</exec_depend>
  <exec_depend>image_proc</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rostopic</test_depend>  <!-- scripts/check_install.sh waits on a topic with it -->
  <!-- rosgraph_msgs: the nodelet reads /clock for its diagnostics windows (built against it). -->
  <depend>rosgraph_msgs</depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml" />
  </export>
</package>
