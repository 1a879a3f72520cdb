# listereo_sim: ROS-free synthetic street scenes (core + Eigen + OpenCV, std::thread).
find_package(Threads REQUIRED)
listereo_layer_library(listereo_sim
  random.cpp
  primitives.cpp
  bvh.cpp
  materials.cpp
  lighting.cpp
  street_builder.cpp
  street_scene.cpp
  scene_snapshot.cpp
  camera_renderer.cpp
  lidar_model.cpp
  sim_rig.cpp
  ground_truth.cpp
  generator.cpp
  sim_command_line.cpp)
target_link_libraries(listereo_sim PUBLIC listereo_core Threads::Threads)

if(CATKIN_ENABLE_TESTING)
  set(sim_tests geometry scene ground_truth determinism kitti_folder)
  foreach(t ${sim_tests})
    catkin_add_gtest(test_sim_${t} ${PROJECT_SOURCE_DIR}/test/sim/test_sim_${t}.cpp)
    target_link_libraries(test_sim_${t} listereo_sim gtest_main)
    target_compile_definitions(test_sim_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  endforeach()
  target_include_directories(test_sim_scene PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/error_of.h

  # The bag test drives the tool (src/tools) and reads its bag with the rosbag API.
  catkin_add_gtest(test_sim_bag ${PROJECT_SOURCE_DIR}/test/sim/test_sim_bag.cpp)
  target_link_libraries(test_sim_bag listereo_sim listereo_rosio gtest_main)
  target_compile_definitions(test_sim_bag PRIVATE LISTEREO_SIM_TOOL="$<TARGET_FILE:listereo_sim_tool>")
  add_dependencies(test_sim_bag listereo_sim_tool)
endif()
