# Every executable of the package, configured after all layers (so each may link any of them):
# thin main()s, and listereo_bench with each layer's benchmarks (bench/, they register themselves).

# listereo_bench: the benchmarks of core, eval (baselines), net, pipeline (the node's frame), rosio, sim, train and
# the nodelet's messages (docs/BENCHMARKS.md, "Components"); the PLY writer and the points message against PCL's
# ("Cloud files and the points message").
find_package(PCL REQUIRED COMPONENTS common io)
add_executable(listereo_bench
  bench/bench_registry.cpp
  bench/bench_main.cpp
  bench/bench_projection.cpp
  bench/bench_baselines.cpp
  bench/bench_net.cpp
  bench/bench_pipeline.cpp
  bench/bench_conv_peak.cpp
  bench/bench_ros.cpp
  bench/bench_cloud_io.cpp
  bench/bench_sim.cpp
  bench/bench_upsampling.cpp
  bench/bench_train.cpp
  bench/bench_points.cpp)
target_include_directories(listereo_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS}
  ${PCL_INCLUDE_DIRS})
target_link_libraries(listereo_bench listereo_core listereo_eval listereo_net listereo_pipeline listereo_rosio
  listereo_sim listereo_train listereo_nodelets ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

# core
add_executable(listereo_project project_main.cpp)
target_link_libraries(listereo_project listereo_core yaml-cpp)

# rosio
add_executable(kitti_to_bag kitti_to_bag_main.cpp)
target_link_libraries(kitti_to_bag listereo_rosio)

# sim: generated streets written as bags (through rosio) or KITTI folders.
add_executable(listereo_sim_tool sim_main.cpp)
set_target_properties(listereo_sim_tool PROPERTIES OUTPUT_NAME listereo_sim)
target_link_libraries(listereo_sim_tool listereo_sim listereo_rosio)

# eval: offline (bags or a generated street; --adapt through train) and online (the node's topics).
add_executable(listereo_eval_tool eval_main.cpp)
set_target_properties(listereo_eval_tool PROPERTIES OUTPUT_NAME listereo_eval)
target_include_directories(listereo_eval_tool PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_eval_tool listereo_eval listereo_rosio listereo_sim listereo_train)

add_executable(listereo_eval_node eval_node_main.cpp)
target_include_directories(listereo_eval_node PRIVATE ${catkin_INCLUDE_DIRS}
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(listereo_eval_node listereo_rosio listereo_core nlohmann_json::nlohmann_json ${catkin_LIBRARIES})
add_dependencies(listereo_eval_node ${PROJECT_NAME}_generate_messages_cpp)

# train
add_executable(listereo_train_tool train_main.cpp)
set_target_properties(listereo_train_tool PROPERTIES OUTPUT_NAME listereo_train)
target_link_libraries(listereo_train_tool listereo_train listereo_train_bags)

add_executable(listereo_adapt adapt_main.cpp)
target_link_libraries(listereo_adapt listereo_train listereo_train_bags)

# net: an untrained checkpoint of a model config (with --from, the tensors it shares with a trained one).
add_executable(listereo_init_model init_model_main.cpp)
target_link_libraries(listereo_init_model listereo_net)

# nodelets: the nodelet in its own process, for users who do not run a manager; the demo's recorder;
# the replay's end condition; stamp -> received latency of any stamped topic (scripts/bench_node.sh).
add_executable(listereo_node node_main.cpp)
target_include_directories(listereo_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_node listereo_core ${catkin_LIBRARIES})

add_executable(listereo_demo_recorder demo_recorder_main.cpp)
target_include_directories(listereo_demo_recorder PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_demo_recorder listereo_rosio ${catkin_LIBRARIES})

add_executable(listereo_replay_monitor replay_monitor_main.cpp)
target_include_directories(listereo_replay_monitor PRIVATE ${catkin_INCLUDE_DIRS}
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(listereo_replay_monitor listereo_core ${catkin_LIBRARIES})
add_dependencies(listereo_replay_monitor ${PROJECT_NAME}_generate_messages_cpp)

add_executable(listereo_latency_probe latency_probe_main.cpp)
target_include_directories(listereo_latency_probe PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_latency_probe listereo_core nlohmann_json::nlohmann_json ${catkin_LIBRARIES})

# nodelets: the files rendered from the node's parameter schema (docs/development.md, "Adding a parameter").
# Built from the schema's sources, not listereo_nodelets: the schema is ROS-free, and its check needs no Torch.
add_executable(listereo_params params_main.cpp)
target_include_directories(listereo_params PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
target_link_libraries(listereo_params listereo_nodelets)
target_compile_definitions(listereo_params PRIVATE LISTEREO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(CATKIN_ENABLE_TESTING)
  add_test(NAME parameter_files COMMAND listereo_params --check)
endif()

install(TARGETS listereo_bench listereo_project kitti_to_bag listereo_sim_tool listereo_eval_tool listereo_eval_node
  listereo_train_tool listereo_adapt listereo_init_model listereo_node listereo_demo_recorder listereo_replay_monitor
  listereo_latency_probe
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
