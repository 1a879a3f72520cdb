# listereo_pipeline: the frame pipeline the node runs, ROS-free (projection, Engine, masks, sky fallback,
# confidence, stage times) and its frame-level guards (input checks, report throttle, watchdog, health,
# latest-frame slot). The nodelet adapts it to ROS; listereo_eval and listereo_bench run the same processor.
listereo_layer_library(listereo_pipeline frame_processor.cpp sky_fallback.cpp saturation_mask.cpp input_checks.cpp
  report_throttle.cpp input_watchdog.cpp pipeline_health.cpp)
target_link_libraries(listereo_pipeline PUBLIC listereo_core listereo_net)

if(CATKIN_ENABLE_TESTING)
  foreach(t input_checks latest_slot pipeline_health frame_processor)
    catkin_add_gtest(test_pipeline_${t} ${PROJECT_SOURCE_DIR}/test/pipeline/test_${t}.cpp)
    target_link_libraries(test_pipeline_${t} listereo_pipeline gtest_main)
    target_include_directories(test_pipeline_${t} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/, net/
    target_compile_definitions(test_pipeline_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  endforeach()
endif()
