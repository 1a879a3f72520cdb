# Thin main()s. Each layer's benchmarks are compiled into listereo_bench and register themselves.
add_executable(listereo_bench
  bench/bench_registry.cpp
  bench/bench_main.cpp
  bench/bench_projection.cpp
  bench/bench_baselines.cpp)
target_link_libraries(listereo_bench listereo_core)

add_executable(listereo_project project_main.cpp)
target_link_libraries(listereo_project listereo_core yaml-cpp)

install(TARGETS listereo_bench listereo_project RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
