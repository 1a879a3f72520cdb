# listereo_nodelets: the dense-depth nodelet (the only ROS node code besides src/rosio).
# The frame's work is listereo_pipeline's (ROS-free); these files adapt it to ROS. node_schema and parameter_files:
# the one parameter schema and the files rendered from it (listereo_params).
listereo_layer_library(listereo_nodelets dense_depth_nodelet.cpp synced_inputs.cpp set_conversion.cpp
  extrinsic_lookup.cpp frame_settings.cpp output_messages.cpp output_publishers.cpp fusion_stats.cpp
  pipeline_diagnostics.cpp node_parameters.cpp node_schema.cpp parameter_files.cpp parameter_server.cpp
  reconfiguration.cpp transport_check.cpp online_adaptation.cpp)
target_include_directories(listereo_nodelets PRIVATE ${catkin_INCLUDE_DIRS}
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(listereo_nodelets listereo_pipeline listereo_rosio listereo_net listereo_train ${catkin_LIBRARIES})
add_dependencies(listereo_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

install(FILES ${PROJECT_SOURCE_DIR}/nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_nodelets_output_messages ${PROJECT_SOURCE_DIR}/test/nodelets/test_output_messages.cpp)
  target_include_directories(test_nodelets_output_messages PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_nodelets_output_messages listereo_nodelets gtest_main)
  catkin_add_gtest(test_nodelets_node_parameters ${PROJECT_SOURCE_DIR}/test/nodelets/test_node_parameters.cpp)
  target_include_directories(test_nodelets_node_parameters PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_nodelets_node_parameters listereo_nodelets gtest_main)
  target_compile_definitions(test_nodelets_node_parameters PRIVATE LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  catkin_add_gtest(test_nodelets_parameter_files ${PROJECT_SOURCE_DIR}/test/nodelets/test_parameter_files.cpp)
  target_include_directories(test_nodelets_parameter_files PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${PROJECT_SOURCE_DIR}/test
    ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_nodelets_parameter_files listereo_nodelets gtest_main)
  foreach(t transport_check reconfigure)
    catkin_add_gtest(test_nodelets_${t} ${PROJECT_SOURCE_DIR}/test/nodelets/test_${t}.cpp)
    target_include_directories(test_nodelets_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_nodelets_${t} listereo_nodelets gtest_main)
    target_compile_definitions(test_nodelets_${t} PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
      LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endforeach()
  target_include_directories(test_nodelets_reconfigure PRIVATE ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
    ${PROJECT_SOURCE_DIR}/test)  # net/net_test_utils.h

  # listereo_eval's `listereo` output is what the node publishes, bit for bit (the node's default parameters and
  # the shipped model; the real object frame and a synthetic one).
  catkin_add_gtest(test_nodelets_evaluator_equals_node ${PROJECT_SOURCE_DIR}/test/nodelets/test_evaluator_equals_node.cpp)
  target_include_directories(test_nodelets_evaluator_equals_node PRIVATE ${PROJECT_SOURCE_DIR}/src/nodelets
    ${PROJECT_SOURCE_DIR}/test ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  target_link_libraries(test_nodelets_evaluator_equals_node listereo_nodelets listereo_eval listereo_sim gtest_main)
  target_compile_definitions(test_nodelets_evaluator_equals_node PRIVATE LISTEREO_TEST_DATA="${LISTEREO_DATA_DIR}"
    LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

  # The rostest needs a network of the lite shape; its weights are the initialisation (the
  # test checks plumbing and conventions, not accuracy). The tools are in src/tools.
  set(test_model ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_models/lite_init.pt)
  add_custom_command(OUTPUT ${test_model}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_models
    COMMAND $<TARGET_FILE:listereo_init_model> --config ${PROJECT_SOURCE_DIR}/config/model_lite.yaml --out ${test_model}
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
    COMMAND $<TARGET_FILE:kitti_to_bag> object ${LISTEREO_DATA_DIR}/kitti_object -o ${one_frame_bag}
    DEPENDS kitti_to_bag)
  add_custom_target(listereo_test_bag_one_frame DEPENDS ${one_frame_bag})
  add_dependencies(tests listereo_test_bag_one_frame listereo_replay_monitor listereo_nodelets)
  add_test(NAME replay_one_frame_bag COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_replay.sh ${one_frame_bag} ${test_model})
  # vehicle.launch driver:=false on the one-frame bag: its transforms, image_proc's rectification and the nodelet
  # bring up depth with Debian's packages only (scripts/check_vehicle.sh).
  add_test(NAME vehicle_launch_bag COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_vehicle.sh ${one_frame_bag} ${test_model})
  # On the 3-frame synthetic bag of src/eval (listereo_test_bag).
  add_test(NAME replay_multi_frame_bag COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_replay.sh
    ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/test_bags/sim_seed5_3.bag ${test_model})
endif()
