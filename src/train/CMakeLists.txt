# listereo_train: the training loop on LibTorch (ROS-free): configuration, batches, the optimisation
# step, data-parallel gradients over c10d, logs and plots, validation, checkpoints and resume.
# listereo_train_bags: the samples of bags (the ROS bag reader into the data layer's cache).
# The tool listereo_train (src/tools/train_main.cpp) joins the two.

find_package(Torch REQUIRED)  # here too: TORCH_CUDA_LIBRARIES below is scoped to the folder that finds it

listereo_layer_library(listereo_train
  train_config.cpp
  real_pair_samples.cpp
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
target_link_libraries(listereo_train PUBLIC listereo_data listereo_net PRIVATE listereo_eval yaml-cpp)
# Torch's targets define USE_C10D_GLOO (this LibTorch has Gloo); NCCL only where LibTorch has CUDA.
if(TORCH_CUDA_LIBRARIES)
  target_compile_definitions(listereo_train PRIVATE USE_C10D_NCCL LISTEREO_WITH_NCCL)
endif()

listereo_layer_library(listereo_train_bags bag_samples.cpp)
target_link_libraries(listereo_train_bags PUBLIC listereo_data PRIVATE listereo_rosio)

if(CATKIN_ENABLE_TESTING)
  foreach(t config log batch trainer distributed adaptation online_adapter real_pairs)
    catkin_add_gtest(test_train_${t} ${PROJECT_SOURCE_DIR}/test/train/test_train_${t}.cpp)
    target_link_libraries(test_train_${t} listereo_train gtest_main)
    target_compile_definitions(test_train_${t} PRIVATE LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endforeach()
  target_link_libraries(test_train_adaptation listereo_eval)
  target_include_directories(test_train_real_pairs PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/
  target_compile_definitions(test_train_distributed PRIVATE $<$<BOOL:${TORCH_CUDA_LIBRARIES}>:LISTEREO_WITH_NCCL>)

  catkin_add_gtest(test_train_bag_description ${PROJECT_SOURCE_DIR}/test/train/test_train_bag_description.cpp)
  target_link_libraries(test_train_bag_description listereo_train_bags gtest_main)
  # The tools (src/tools) as subprocesses, on bags the test writes with the ros layer.
  catkin_add_gtest(test_train_tool ${PROJECT_SOURCE_DIR}/test/train/test_train_tool.cpp)
  target_include_directories(test_train_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_train_tool listereo_train listereo_rosio gtest_main)
  target_compile_definitions(test_train_tool PRIVATE LISTEREO_TRAIN_TOOL="$<TARGET_FILE:listereo_train_tool>"
    LISTEREO_ADAPT_TOOL="$<TARGET_FILE:listereo_adapt>")
  add_dependencies(test_train_tool listereo_train_tool listereo_adapt)

  catkin_add_gtest(test_train_validity ${PROJECT_SOURCE_DIR}/test/train/test_train_validity.cpp)  # the validity head
  target_link_libraries(test_train_validity listereo_train gtest_main)
endif()
