# listereo_util: the application plumbing every layer and tool shares, below core (core/kitti writes its files
# through atomic_file): atomic file writes, image files, line plots, the settings reflection (options.h, YAML),
# the tools' command line, the package's share folder and the write signals. ROS-free and LibTorch-free
# (OpenCV; yaml-cpp privately).
listereo_layer_library(listereo_util
  atomic_file.cpp
  write_signals.cpp
  image_file.cpp
  plot.cpp
  package_paths.cpp
  options.cpp
  command_line.cpp)
target_include_directories(listereo_util PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(listereo_util PUBLIC ${OpenCV_LIBS} PRIVATE yaml-cpp)

if(CATKIN_ENABLE_TESTING)
  foreach(t atomic_file command_line options package_paths plot)
    catkin_add_gtest(test_util_${t} ${PROJECT_SOURCE_DIR}/test/util/test_${t}.cpp)
    target_link_libraries(test_util_${t} listereo_util gtest_main pthread)
    target_include_directories(test_util_${t} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/
  endforeach()
endif()
