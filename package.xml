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
  <depend>message_filters</depend>
  <depend>rosbag</depend>
  <depend>pcl_conversions</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <depend>opencv</depend>
  <depend>yaml-cpp</depend>
  <!-- LibTorch has no rosdep key in the default rosdistro; on Debian it is libtorch-dev
       (see README "Ubuntu 20.04 + ROS Noetic"). -->

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <depend>nlohmann-json-dev</depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml" />
  </export>
</package>
