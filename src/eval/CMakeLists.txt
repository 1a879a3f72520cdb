# listereo_eval: ROS-free scoring of depth-completion methods (baselines, LiStereo) and reports.
# baselines/: the classical methods LiStereo is scored against (nearest fill, IP-Basic, SGBM).
find_package(nlohmann_json 3 REQUIRED)
add_library(listereo_eval evaluator.cpp report.cpp baseline_methods.cpp
  baselines/nearest_fill.cpp baselines/ip_basic.cpp baselines/sgbm_stereo.cpp)
target_link_libraries(listereo_bench listereo_eval)  # bench_baselines.cpp, bench_upsampling.cpp (src/tools)
target_link_libraries(listereo_eval PUBLIC listereo_core PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(listereo_eval PRIVATE -Wall -Wextra)
install(TARGETS listereo_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_eval_baselines ${PROJECT_SOURCE_DIR}/test/eval/test_baselines.cpp)
  target_link_libraries(test_eval_baselines listereo_eval gtest_main)
  target_compile_definitions(test_eval_baselines PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  catkin_add_gtest(test_eval_evaluator ${PROJECT_SOURCE_DIR}/test/eval/test_evaluator.cpp)
  target_link_libraries(test_eval_evaluator listereo_eval gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_eval_evaluator PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
endif()

# LiStereo checkpoints as methods, and the tools (offline and online evaluation).
if(TARGET listereo_net AND TARGET listereo_rosio AND TARGET listereo_sim)
  target_sources(listereo_eval PRIVATE listereo_method.cpp)
  target_link_libraries(listereo_eval PUBLIC listereo_net)

  add_executable(listereo_eval_tool ${PROJECT_SOURCE_DIR}/src/tools/eval_main.cpp)
  set_target_properties(listereo_eval_tool PROPERTIES OUTPUT_NAME listereo_eval)
  target_include_directories(listereo_eval_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(listereo_eval_tool listereo_eval listereo_rosio listereo_sim listereo_train)

  add_executable(listereo_eval_node ${PROJECT_SOURCE_DIR}/src/tools/eval_node_main.cpp)
  target_include_directories(listereo_eval_node PRIVATE ${catkin_INCLUDE_DIRS}
    ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  target_link_libraries(listereo_eval_node listereo_rosio listereo_core nlohmann_json::nlohmann_json ${catkin_LIBRARIES})
  add_dependencies(listereo_eval_node ${PROJECT_NAME}_generate_messages_cpp)

  install(TARGETS listereo_eval_tool listereo_eval_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  # --adapt end to end (listereo_init_model is defined in src/nodelets; the name resolves at generation time).
  if(CATKIN_ENABLE_TESTING)
    add_test(NAME eval_adapt COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_eval_adapt.sh
      $<TARGET_FILE:listereo_eval_tool> $<TARGET_FILE:listereo_init_model> ${PROJECT_SOURCE_DIR}/config/model_lite.yaml)
    add_dependencies(tests listereo_eval_tool)
  endif()
endif()

# The baselines on a generated street with ground truth.
if(CATKIN_ENABLE_TESTING AND TARGET listereo_sim)
  catkin_add_gtest(test_eval_baselines_synthetic ${PROJECT_SOURCE_DIR}/test/eval/test_baselines_synthetic.cpp)
  target_link_libraries(test_eval_baselines_synthetic listereo_eval listereo_sim gtest_main)
endif()

# Offline vs online: a 3-frame synthetic bag made at build time, played through evaluate.launch.
if(CATKIN_ENABLE_TESTING AND TARGET listereo_sim_tool)
  find_package(rostest REQUIRED)
  set(test_bag ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags/sim_seed5_3.bag)
  add_custom_command(OUTPUT ${test_bag}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags
    COMMAND listereo_sim_tool --out ${test_bag} --frames 3 --seed 5
    DEPENDS listereo_sim_tool)
  add_custom_target(listereo_test_bag DEPENDS ${test_bag})
  add_dependencies(tests listereo_test_bag)

  catkin_add_executable_with_gtest(test_eval_online ${PROJECT_SOURCE_DIR}/test/eval/test_eval_online.cpp)
  target_include_directories(test_eval_online PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_definitions(test_eval_online PRIVATE LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  target_link_libraries(test_eval_online listereo_eval listereo_rosio nlohmann_json::nlohmann_json ${catkin_LIBRARIES} gtest)
  add_dependencies(test_eval_online listereo_test_bag listereo_eval_node listereo_nodelets)
  add_dependencies(tests test_eval_online)  # a rostest's node is not part of `make tests` by itself
  add_rostest(${PROJECT_SOURCE_DIR}/test/eval/eval_online.test
    ARGS bag:=${test_bag} out:=${CMAKE_CURRENT_BINARY_DIR}/eval_online_report
    DEPENDENCIES test_eval_online listereo_test_bag listereo_eval_node listereo_nodelets)
endif()
# The published confidence ranks the error, on a synthetic street with the shipped model.
if(CATKIN_ENABLE_TESTING AND TARGET listereo_sim AND TARGET listereo_net)
  catkin_add_gtest(test_eval_confidence_synthetic ${PROJECT_SOURCE_DIR}/test/eval/test_confidence_synthetic.cpp)
  target_link_libraries(test_eval_confidence_synthetic listereo_net listereo_sim gtest_main)
  target_compile_definitions(test_eval_confidence_synthetic PRIVATE LISTEREO_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
endif()
