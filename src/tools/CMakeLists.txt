# Thin main()s. Each layer's benchmarks are compiled into listereo_bench and register themselves.
add_executable(listereo_bench
  bench/bench_registry.cpp
  bench/bench_main.cpp
  bench/bench_projection.cpp
  bench/bench_baselines.cpp)
target_link_libraries(listereo_bench listereo_core)
target_compile_definitions(listereo_bench PRIVATE LISTEREO_DATA_DIR="${LISTEREO_DATA_DIR}")

add_executable(listereo_project project_main.cpp)
target_link_libraries(listereo_project listereo_core yaml-cpp)
target_compile_definitions(listereo_project PRIVATE LISTEREO_DATA_DIR="${LISTEREO_DATA_DIR}"
  LISTEREO_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

install(TARGETS listereo_bench listereo_project RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
