cmake_minimum_required(VERSION 3.16)
project(listereo)

# The core is plain C++17; the Debian ROS 1 packages are built with the same compiler.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib std_msgs sensor_msgs stereo_msgs
  image_transport cv_bridge tf2_ros tf2_eigen tf2_msgs message_filters rosbag
  pcl_conversions diagnostic_updater rosgraph_msgs message_generation dynamic_reconfigure)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
# Here, not in a layer's folder: imported targets are directory-scoped, and later layers and the
# tools link listereo_net (Torch) and use nlohmann_json.
find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_message_files(FILES FusionStats.msg)
generate_messages(DEPENDENCIES std_msgs)
# The nodelet's run-time parameters (ListereoNodeConfig.h; the values are checked by the node's schema).
generate_dynamic_reconfigure_options(cfg/ListereoNode.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES listereo_util listereo_core
  CATKIN_DEPENDS roscpp nodelet pluginlib message_runtime std_msgs sensor_msgs stereo_msgs image_transport
    cv_bridge tf2_ros tf2_eigen tf2_msgs message_filters rosbag diagnostic_updater rosgraph_msgs
    dynamic_reconfigure
  DEPENDS OpenCV)

# Where the bundled fixtures live (tests, bench, demo); tools take --data to override.
set(LISTEREO_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/test/fixtures")

# One folder per layer (docs/development.md, "Layout"), each with its library and tests, in dependency order:
# a layer links only the layers before it. The executables (thin main()s and listereo_bench,
# which holds every layer's benchmarks) come last, in src/tools, so each may link any layer.
include(cmake/listereo_layer.cmake)  # listereo_layer_library
foreach(layer util core data net pipeline rosio sim eval train nodelets)
  add_subdirectory(src/${layer})
endforeach()
add_subdirectory(src/tools)

install(DIRECTORY include/listereo/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
# The share folder is what the tools and launch files find at run time (util/package_paths.h):
# launch files, configs (with the rviz config), the shipped model and the bundled KITTI frames
# (listereo_project's and listereo_bench's default input, the demo's bags), in the source layout.
install(DIRECTORY launch config models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY test/fixtures DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test)
catkin_install_python(PROGRAMS nodes/listereo_rviz DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Package-level checks (scripts/): package.xml's keys resolve with rosdep on Debian; catkin_lint
# finds no error; a layer includes only the layers before it; every tool answers --help; the install space alone starts listereo.launch and publishes depth.
if(CATKIN_ENABLE_TESTING)
  add_test(NAME rosdep_keys COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_rosdep_keys.sh)
  add_test(NAME catkin_lint COMMAND catkin_lint -W0 --skip-path .ws ${PROJECT_SOURCE_DIR})
  add_test(NAME launch_files COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_launch.py)
  add_test(NAME layers COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py)
  add_test(NAME tools_help COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_tools_help.sh
    ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_test(NAME install_space COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_install.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install_space PROPERTIES TIMEOUT 300)
endif()
