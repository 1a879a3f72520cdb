# listereo_rosio: the only library that includes ROS headers (the layering of docs/development.md, "Layout"): message
# conversions (and the depth_gt message's no-surface mask), the package's bag layout and its writer, the bag reader with its message_filters sync,
# and the KITTI importer behind the kitti_to_bag tool.
listereo_layer_library(listereo_rosio
  conversions.cpp
  ground_truth_msg.cpp
  bag_writer.cpp
  bag_frame_reader.cpp
  kitti_import.cpp)
target_include_directories(listereo_rosio PUBLIC ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_rosio PUBLIC listereo_core ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  set(ros_tests bag_writer bag_frame_reader conversions message_fuzz)
  foreach(t ${ros_tests})
    catkin_add_gtest(test_rosio_${t} ${PROJECT_SOURCE_DIR}/test/rosio/test_${t}.cpp)
    target_link_libraries(test_rosio_${t} listereo_rosio gtest_main)
    target_compile_definitions(test_rosio_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
    target_include_directories(test_rosio_${t} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/test_util.h
  endforeach()
  # The importer's test also runs the tool (src/tools).
  catkin_add_gtest(test_rosio_kitti_import ${PROJECT_SOURCE_DIR}/test/rosio/test_kitti_import.cpp)
  target_link_libraries(test_rosio_kitti_import listereo_rosio gtest_main)
  target_include_directories(test_rosio_kitti_import PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_definitions(test_rosio_kitti_import PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
    KITTI_TO_BAG="$<TARGET_FILE:kitti_to_bag>")
  add_dependencies(test_rosio_kitti_import kitti_to_bag)
endif()
