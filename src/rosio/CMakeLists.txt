# listereo_rosio: the only library that includes ROS headers (the layering of README "Layout"): message
# conversions, the kitti2bag-layout bag writer, the bag reader with its message_filters sync,
# and the KITTI importer behind the kitti_to_bag tool.
add_library(listereo_rosio
  conversions.cpp
  kitti_bag_writer.cpp
  bag_frame_reader.cpp
  kitti_split.cpp
  kitti_import.cpp)
target_include_directories(listereo_rosio PUBLIC ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_rosio PUBLIC listereo_core ${catkin_LIBRARIES})
target_compile_options(listereo_rosio PRIVATE -Wall -Wextra)
install(TARGETS listereo_rosio
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

add_executable(kitti_to_bag ${PROJECT_SOURCE_DIR}/src/tools/kitti_to_bag_main.cpp)
target_link_libraries(kitti_to_bag listereo_rosio)
install(TARGETS kitti_to_bag RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Bag write/read/import timings in listereo_bench (docs/BENCHMARKS.md, "Components").
target_sources(listereo_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/tools/bench/bench_ros.cpp)
target_link_libraries(listereo_bench listereo_rosio)
# The demo's cloud files: the hand-written PLY writer against PCL's (docs/BENCHMARKS.md, "Cloud files ...").
find_package(PCL REQUIRED COMPONENTS common io)
target_sources(listereo_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/tools/bench/bench_cloud_io.cpp)
target_include_directories(listereo_bench PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(listereo_bench ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  set(ros_tests kitti_bag_writer bag_frame_reader conversions message_fuzz)
  foreach(t ${ros_tests})
    catkin_add_gtest(test_rosio_${t} ${PROJECT_SOURCE_DIR}/test/rosio/test_${t}.cpp)
    target_link_libraries(test_rosio_${t} listereo_rosio gtest_main)
    target_compile_definitions(test_rosio_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  endforeach()
  # The importer's test also runs the tool.
  catkin_add_gtest(test_rosio_kitti_import ${PROJECT_SOURCE_DIR}/test/rosio/test_kitti_import.cpp)
  target_link_libraries(test_rosio_kitti_import listereo_rosio gtest_main)
  target_compile_definitions(test_rosio_kitti_import PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
    KITTI_TO_BAG="$<TARGET_FILE:kitti_to_bag>")
  add_dependencies(test_rosio_kitti_import kitti_to_bag)
  # The KITTI folder reader/writer is core (ROS-free); its test lives here with the importer's.
  catkin_add_gtest(test_rosio_kitti_folder ${PROJECT_SOURCE_DIR}/test/rosio/test_kitti_folder.cpp)
  target_link_libraries(test_rosio_kitti_folder listereo_core gtest_main)
  target_compile_definitions(test_rosio_kitti_folder PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
endif()
