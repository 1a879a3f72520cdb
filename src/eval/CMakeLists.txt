# listereo_eval: ROS-free scoring of depth-completion methods (baselines, LiStereo) and reports.
find_package(nlohmann_json 3 REQUIRED)
add_library(listereo_eval evaluator.cpp report.cpp baseline_methods.cpp)
target_link_libraries(listereo_eval PUBLIC listereo_core PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(listereo_eval PRIVATE -Wall -Wextra)
install(TARGETS listereo_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_eval_evaluator ${PROJECT_SOURCE_DIR}/test/eval/test_evaluator.cpp)
  target_link_libraries(test_eval_evaluator listereo_eval gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_eval_evaluator PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
endif()
