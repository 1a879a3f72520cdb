# listereo_core: ROS-free and LibTorch-free (Eigen + OpenCV, listereo_util).
listereo_layer_library(listereo_core
  stereo_camera.cpp
  projection.cpp
  depth_conversions.cpp
  kitti/calib.cpp
  kitti/velodyne_bin.cpp
  kitti/png.cpp
  kitti/timestamps.cpp
  kitti/raw_drive.cpp
  kitti/raw_drive_writer.cpp
  kitti/object.cpp
  kitti/split.cpp
  metrics.cpp
  interpolate_background.cpp
  pipeline_options.cpp
  visualization.cpp
  lidar_anchoring.cpp
  confidence_threshold.cpp
  nearest_fill.cpp
  ip_basic.cpp
  scan_coverage.cpp
  statistics.cpp
  ply_io.cpp)
target_include_directories(listereo_core PUBLIC ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(listereo_core PUBLIC listereo_util ${OpenCV_LIBS})

if(CATKIN_ENABLE_TESTING)
  set(core_tests stereo_camera projection depth_conversions kitti_calib kitti_io kitti_split metrics interpolate_background pipeline_options real_geometry ply_io kitti_folder lidar_anchoring scan_coverage statistics visualization)
  foreach(t ${core_tests})
    catkin_add_gtest(test_core_${t} ${PROJECT_SOURCE_DIR}/test/core/test_${t}.cpp)
    target_link_libraries(test_core_${t} listereo_core gtest_main pthread)
    target_include_directories(test_core_${t} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/
    target_compile_definitions(test_core_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
                               LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endforeach()
endif()
