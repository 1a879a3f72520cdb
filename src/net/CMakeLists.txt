# listereo_net: the LiStereo network, losses, checkpoints and the inference Engine (LibTorch, ROS-free).
find_package(Torch REQUIRED)

set(net_sources
  model_config.cpp
  profiler.cpp
  stage_clock.cpp
  layers.cpp
  feature_branch.cpp
  correlation.cpp
  pyramid_pooling.cpp
  decoder.cpp
  disparity_regression.cpp
  refinement.cpp
  convex_upsampling.cpp
  lidar_fill.cpp
  fill_fusion.cpp
  validity_head.cpp
  validity_loss.cpp
  listereo_net.cpp
  losses.cpp
  archive_code_check.cpp
  checkpoint.cpp
  weight_transfer.cpp
  preprocessing.cpp
  inference_copy.cpp
  double_buffered_model.cpp
  engine.cpp
  memory_tuning.cpp)
listereo_layer_library(listereo_net ${net_sources})
target_link_libraries(listereo_net PUBLIC listereo_core ${TORCH_LIBRARIES} PRIVATE yaml-cpp)

if(CATKIN_ENABLE_TESTING)
  foreach(t model_config layers net_shapes losses training checkpoint engine fill_fusion validity_head double_buffered_model
      stage_clock archive_code_check profiles)
    catkin_add_gtest(test_net_${t} ${PROJECT_SOURCE_DIR}/test/net/test_${t}.cpp)
    target_link_libraries(test_net_${t} listereo_net gtest_main)
    target_include_directories(test_net_${t} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/
    target_compile_definitions(test_net_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
      LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" LISTEREO_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
  endforeach()
endif()
