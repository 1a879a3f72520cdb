# listereo_data: training samples, random bottom crops, LoS subsampling, augmentation (stereo flip,
# LiDAR pattern, images), the decoded-sample cache and the per-epoch order and rank shards, and what they rest on:
# the ring of each return, the seeded pixel hash (LoS, held-out pixels) and splitmix64. ROS-free and LibTorch-free
# (OpenCV + core only).
listereo_layer_library(listereo_data
  training_sample.cpp
  sampling.cpp
  epoch_order.cpp
  mixed_epoch_order.cpp
  row_alignment.cpp
  stereo_pair_folder.cpp
  sample_cache.cpp
  sample_set.cpp
  scan_rings.cpp
  sparsity.cpp
  lidar_augmentation.cpp
  image_augmentation.cpp
  stereo_flip.cpp
  augmentation.cpp)
target_link_libraries(listereo_data PUBLIC listereo_core)

if(CATKIN_ENABLE_TESTING)
  foreach(t sampling epoch_order sample_cache augmentation stereo_pairs scan_rings sparsity)
    catkin_add_gtest(test_data_${t} ${PROJECT_SOURCE_DIR}/test/data/test_data_${t}.cpp)
    target_link_libraries(test_data_${t} listereo_data gtest_main)
    target_compile_definitions(test_data_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}")
  endforeach()
  target_include_directories(test_data_stereo_pairs PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/
endif()
