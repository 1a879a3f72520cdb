# listereo_train: the training loop on LibTorch (ROS-free): configuration, batches, the optimisation
# step, data-parallel gradients over c10d, logs and plots, validation, checkpoints and resume.
# listereo_train_bags: the samples of bags (the ROS bag reader into the data layer's cache).
# The tool listereo_train (src/tools/train_main.cpp) joins the two.
if(NOT TARGET listereo_net OR NOT TARGET listereo_rosio OR NOT EXISTS ${PROJECT_SOURCE_DIR}/src/eval/CMakeLists.txt)
  message(STATUS "listereo: training layer skipped (needs listereo_net, listereo_rosio and listereo_eval)")
  return()
endif()

find_package(Torch REQUIRED)  # here too: TORCH_CUDA_LIBRARIES below is scoped to the folder that finds it

add_library(listereo_train
  train_config.cpp
  batch.cpp
  data_parallel.cpp
  stop_signal.cpp
  training_step.cpp
  training_log.cpp
  progress.cpp
  validation.cpp
  trainer.cpp
  adaptation.cpp
  online_adapter.cpp)
target_include_directories(listereo_train PUBLIC ${PROJECT_SOURCE_DIR}/include)
# listereo_eval is defined after this folder (CMake resolves the name at generation time).
target_link_libraries(listereo_train PUBLIC listereo_data listereo_net PRIVATE listereo_eval yaml-cpp)
# Torch's targets define USE_C10D_GLOO (this LibTorch has Gloo); NCCL only where LibTorch has CUDA.
if(TORCH_CUDA_LIBRARIES)
  target_compile_definitions(listereo_train PRIVATE USE_C10D_NCCL LISTEREO_WITH_NCCL)
endif()
target_compile_options(listereo_train PRIVATE -Wall -Wextra)

add_library(listereo_train_bags bag_samples.cpp)
target_link_libraries(listereo_train_bags PUBLIC listereo_data PRIVATE listereo_rosio)
target_compile_options(listereo_train_bags PRIVATE -Wall -Wextra)

add_executable(listereo_train_tool ${PROJECT_SOURCE_DIR}/src/tools/train_main.cpp)
set_target_properties(listereo_train_tool PROPERTIES OUTPUT_NAME listereo_train)
target_link_libraries(listereo_train_tool listereo_train listereo_train_bags)

add_executable(listereo_adapt ${PROJECT_SOURCE_DIR}/src/tools/adapt_main.cpp)
target_link_libraries(listereo_adapt listereo_train listereo_train_bags)

install(TARGETS listereo_train listereo_train_bags
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS listereo_train_tool listereo_adapt RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(t config log batch trainer distributed adaptation online_adapter)
    catkin_add_gtest(test_train_${t} ${PROJECT_SOURCE_DIR}/test/train/test_train_${t}.cpp)
    target_link_libraries(test_train_${t} listereo_train gtest_main)
    target_compile_definitions(test_train_${t} PRIVATE LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endforeach()
  target_link_libraries(test_train_adaptation listereo_eval)
  target_compile_definitions(test_train_distributed PRIVATE $<$<BOOL:${TORCH_CUDA_LIBRARIES}>:LISTEREO_WITH_NCCL>)

  catkin_add_gtest(test_train_bag_description ${PROJECT_SOURCE_DIR}/test/train/test_train_bag_description.cpp)
  target_link_libraries(test_train_bag_description listereo_train_bags gtest_main)
  # The tool as a subprocess, on bags the test writes with the ros layer.
  catkin_add_gtest(test_train_tool ${PROJECT_SOURCE_DIR}/test/train/test_train_tool.cpp)
  target_include_directories(test_train_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_train_tool listereo_train listereo_rosio gtest_main)
  target_compile_definitions(test_train_tool PRIVATE LISTEREO_TRAIN_TOOL="$<TARGET_FILE:listereo_train_tool>"
    LISTEREO_ADAPT_TOOL="$<TARGET_FILE:listereo_adapt>")
  add_dependencies(test_train_tool listereo_train_tool listereo_adapt)
endif()

# Benchmarks of this layer, compiled into listereo_bench (src/tools).
target_sources(listereo_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/tools/bench/bench_train.cpp)
target_link_libraries(listereo_bench listereo_train)
