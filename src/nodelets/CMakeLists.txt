# listereo_nodelets: the dense-depth nodelet (the only ROS node code besides src/rosio).
if(NOT TARGET listereo_net OR NOT TARGET listereo_rosio)
  return()
endif()

add_library(listereo_nodelets dense_depth_nodelet.cpp dense_depth_processor.cpp output_messages.cpp
  node_parameters.cpp parameter_server.cpp input_checks.cpp input_watchdog.cpp sky_fallback.cpp
  pipeline_health.cpp transport_check.cpp)
target_include_directories(listereo_nodelets PRIVATE ${catkin_INCLUDE_DIRS}
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(listereo_nodelets listereo_rosio listereo_net listereo_train ${catkin_LIBRARIES})
add_dependencies(listereo_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
target_compile_options(listereo_nodelets PRIVATE -Wall -Wextra)

# listereo_node: the nodelet in its own process, for users who do not run a manager.
add_executable(listereo_node ${PROJECT_SOURCE_DIR}/src/tools/node_main.cpp)
target_include_directories(listereo_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_node listereo_core ${catkin_LIBRARIES})

add_executable(listereo_demo_recorder ${PROJECT_SOURCE_DIR}/src/tools/demo_recorder_main.cpp)
target_include_directories(listereo_demo_recorder PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_demo_recorder listereo_rosio ${catkin_LIBRARIES})

add_executable(listereo_replay_monitor ${PROJECT_SOURCE_DIR}/src/tools/replay_monitor_main.cpp)
target_include_directories(listereo_replay_monitor PRIVATE ${catkin_INCLUDE_DIRS}
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(listereo_replay_monitor listereo_core ${catkin_LIBRARIES})
add_dependencies(listereo_replay_monitor ${PROJECT_NAME}_generate_messages_cpp)

add_executable(listereo_init_model ${PROJECT_SOURCE_DIR}/src/tools/init_model_main.cpp)
target_link_libraries(listereo_init_model listereo_net)

install(TARGETS listereo_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
# The points message against pcl::PointCloud + pcl_conversions (docs/BENCHMARKS.md, "Cloud files ...").
target_sources(listereo_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/tools/bench/bench_points.cpp)
target_include_directories(listereo_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_bench listereo_nodelets)
# listereo_latency_probe: stamp -> received latency of any stamped topic (scripts/bench_node.sh).
find_package(nlohmann_json 3 REQUIRED)
add_executable(listereo_latency_probe ${PROJECT_SOURCE_DIR}/src/tools/latency_probe_main.cpp)
target_include_directories(listereo_latency_probe PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_latency_probe listereo_core nlohmann_json::nlohmann_json ${catkin_LIBRARIES})

install(TARGETS listereo_node listereo_init_model listereo_demo_recorder listereo_latency_probe listereo_replay_monitor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES ${PROJECT_SOURCE_DIR}/nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_nodelets_output_messages ${PROJECT_SOURCE_DIR}/test/nodelets/test_output_messages.cpp)
  target_include_directories(test_nodelets_output_messages PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_nodelets_output_messages listereo_nodelets gtest_main)
  catkin_add_gtest(test_nodelets_node_parameters ${PROJECT_SOURCE_DIR}/test/nodelets/test_node_parameters.cpp
    node_parameters.cpp)
  target_include_directories(test_nodelets_node_parameters PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets)
  target_link_libraries(test_nodelets_node_parameters listereo_core gtest_main)
  catkin_add_gtest(test_nodelets_input_checks ${PROJECT_SOURCE_DIR}/test/nodelets/test_input_checks.cpp
    input_checks.cpp input_watchdog.cpp sky_fallback.cpp)
  target_include_directories(test_nodelets_input_checks PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets)
  target_link_libraries(test_nodelets_input_checks listereo_core gtest_main)
  foreach(t pipeline_health transport_check reconfigure)
    catkin_add_gtest(test_nodelets_${t} ${PROJECT_SOURCE_DIR}/test/nodelets/test_${t}.cpp)
    target_include_directories(test_nodelets_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_nodelets_${t} listereo_nodelets gtest_main)
    target_compile_definitions(test_nodelets_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
      LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endforeach()
  target_include_directories(test_nodelets_reconfigure PRIVATE ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})

  # The rostest needs a network of the lite shape; its weights are the initialisation (the
  # test checks plumbing and conventions, not accuracy).
  set(test_model ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_models/lite_init.pt)
  add_custom_command(OUTPUT ${test_model}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_models
    COMMAND listereo_init_model --config ${PROJECT_SOURCE_DIR}/config/model_lite.yaml --out ${test_model}
    DEPENDS listereo_init_model ${PROJECT_SOURCE_DIR}/config/model_lite.yaml)
  add_custom_target(listereo_test_model DEPENDS ${test_model})
  add_dependencies(tests listereo_test_model)

  find_package(rostest REQUIRED)
  catkin_add_executable_with_gtest(test_dense_depth_node ${PROJECT_SOURCE_DIR}/test/nodelets/test_dense_depth_node.cpp)
  add_rostest(${PROJECT_SOURCE_DIR}/test/nodelets/dense_depth.test ARGS model:=${test_model}
    DEPENDENCIES test_dense_depth_node listereo_nodelets listereo_test_model)
  target_include_directories(test_dense_depth_node PRIVATE ${catkin_INCLUDE_DIRS}
    ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  target_link_libraries(test_dense_depth_node listereo_rosio listereo_eval ${catkin_LIBRARIES} gtest)
  target_compile_definitions(test_dense_depth_node PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
                             LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  add_dependencies(test_dense_depth_node listereo_nodelets listereo_test_model ${PROJECT_NAME}_generate_messages_cpp)
  # `make tests` must build the rostest's node too (a fresh workspace otherwise lacks it).
  add_dependencies(tests test_dense_depth_node)

  # replay.launch as a user runs it, on a one-frame bag (kitti_to_bag object) and a multi-frame one.
  set(one_frame_bag ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags/kitti_object_1.bag)
  add_custom_command(OUTPUT ${one_frame_bag}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags
    COMMAND kitti_to_bag object ${LISTEREO_DATA_DIR}/kitti_object -o ${one_frame_bag}
    DEPENDS kitti_to_bag)
  add_custom_target(listereo_test_bag_one_frame DEPENDS ${one_frame_bag})
  add_dependencies(tests listereo_test_bag_one_frame listereo_replay_monitor listereo_nodelets)
  add_test(NAME replay_one_frame_bag COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_replay.sh ${one_frame_bag} ${test_model})
  if(TARGET listereo_test_bag)  # the 3-frame synthetic bag of src/eval
    add_test(NAME replay_multi_frame_bag COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_replay.sh
      ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags/sim_seed5_3.bag ${test_model})
  endif()
endif()
