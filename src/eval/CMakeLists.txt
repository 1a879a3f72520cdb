# listereo_eval: ROS-free scoring of depth-completion methods (baselines, LiStereo checkpoints through the node's
# frame processor, listereo_pipeline) and reports.
# baselines/: SGBM (stereo only) and the classical stereo + LiDAR fusions LiStereo is scored against; the LiDAR-only
# fills (nearest, IP-Basic) are in core, since the network's fill fusion uses them too.
listereo_layer_library(listereo_eval evaluator.cpp holdout.cpp report.cpp baseline_methods.cpp listereo_method.cpp
  candidate_weights.cpp invented_geometry.cpp reliability.cpp baselines/sgbm_stereo.cpp baselines/classical_fusion.cpp)
target_link_libraries(listereo_eval PUBLIC listereo_core listereo_data listereo_net listereo_pipeline PRIVATE nlohmann_json::nlohmann_json)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_eval_baselines ${PROJECT_SOURCE_DIR}/test/eval/test_baselines.cpp)
  target_link_libraries(test_eval_baselines listereo_eval gtest_main)
  target_compile_definitions(test_eval_baselines PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  catkin_add_gtest(test_eval_baselines_fusion ${PROJECT_SOURCE_DIR}/test/eval/test_baselines_fusion.cpp)
  target_link_libraries(test_eval_baselines_fusion listereo_eval gtest_main)
  # The report's figures of a fusion stage's weights and of invented geometry, on constructed cases.
  catkin_add_gtest(test_eval_figures ${PROJECT_SOURCE_DIR}/test/eval/test_candidate_weights.cpp
    ${PROJECT_SOURCE_DIR}/test/eval/test_invented_geometry.cpp ${PROJECT_SOURCE_DIR}/test/eval/test_reliability.cpp)
  target_link_libraries(test_eval_figures listereo_eval gtest_main)
  # A checkpoint's three outputs (listereo, listereo_fused, listereo_net) and the fill fusion's weights.
  catkin_add_gtest(test_eval_listereo_outputs ${PROJECT_SOURCE_DIR}/test/eval/test_listereo_outputs.cpp)
  target_link_libraries(test_eval_listereo_outputs listereo_eval gtest_main)
  target_compile_definitions(test_eval_listereo_outputs PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
    LISTEREO_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
  catkin_add_gtest(test_eval_holdout ${PROJECT_SOURCE_DIR}/test/eval/test_holdout.cpp)
  target_link_libraries(test_eval_holdout listereo_eval gtest_main)
  target_compile_definitions(test_eval_holdout PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  catkin_add_gtest(test_eval_evaluator ${PROJECT_SOURCE_DIR}/test/eval/test_evaluator.cpp)
  target_link_libraries(test_eval_evaluator listereo_eval gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_eval_evaluator PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")

  # --adapt end to end, through the tools (src/tools).
  add_test(NAME eval_adapt COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_eval_adapt.sh
    $<TARGET_FILE:listereo_eval_tool> $<TARGET_FILE:listereo_init_model> ${PROJECT_SOURCE_DIR}/config/model_lite.yaml)
  add_dependencies(tests listereo_eval_tool listereo_init_model)

  # The baselines on a generated street with ground truth.
  catkin_add_gtest(test_eval_baselines_synthetic ${PROJECT_SOURCE_DIR}/test/eval/test_baselines_synthetic.cpp)
  target_link_libraries(test_eval_baselines_synthetic listereo_eval listereo_sim gtest_main)
  target_include_directories(test_eval_baselines_synthetic PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/

  # Offline vs online: a 3-frame synthetic bag made at build time, played through evaluate.launch.
  find_package(rostest REQUIRED)
  set(test_bag ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags/sim_seed5_3.bag)
  add_custom_command(OUTPUT ${test_bag}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags
    COMMAND $<TARGET_FILE:listereo_sim_tool> --out ${test_bag} --frames 3 --seed 5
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

  # The published confidence ranks the error, on a synthetic street with the shipped model.
  catkin_add_gtest(test_eval_confidence_synthetic ${PROJECT_SOURCE_DIR}/test/eval/test_confidence_synthetic.cpp)
  target_link_libraries(test_eval_confidence_synthetic listereo_net listereo_sim gtest_main)
  target_include_directories(test_eval_confidence_synthetic PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/
  target_compile_definitions(test_eval_confidence_synthetic PRIVATE LISTEREO_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
endif()
