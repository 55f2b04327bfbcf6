# Google Benchmark suite (docs/performance.md). Built only with -DROVER_BUILD_BENCHMARKS=ON;
# scripts/bench.sh configures, builds and runs it and prints the table.
#
#   rover_bench_core   the C++ core, linked from the rover_core objects
#   rover_bench_capi   the public C API, linked against librover-mdp.so
#   rover_bench_probe  fixed-work driver for callgrind, allocation counts and
#                      behaviour fingerprints (hotpath_check.sh)
if(ROVER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)

  set(ROVER_BENCH_CORE_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers Threads::Threads)

  add_executable(rover_bench_core bench_core.cpp alloc_counter.cpp $<TARGET_OBJECTS:rover_core>)
  target_include_directories(rover_bench_core PRIVATE
    ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include ${PCG_INCLUDE_DIR})
  target_link_libraries(rover_bench_core PRIVATE benchmark::benchmark ${ROVER_BENCH_CORE_DEPS})

  add_executable(rover_bench_capi bench_capi.cpp alloc_counter.cpp)
  target_link_libraries(rover_bench_capi PRIVATE rover-mdp benchmark::benchmark Threads::Threads)

  add_executable(rover_bench_probe bench_probe.cpp alloc_counter.cpp $<TARGET_OBJECTS:rover_core>)
  target_include_directories(rover_bench_probe PRIVATE
    ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include ${PCG_INCLUDE_DIR})
  target_link_libraries(rover_bench_probe PRIVATE ${ROVER_BENCH_CORE_DEPS})

  foreach(t rover_bench_core rover_bench_capi rover_bench_probe)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
  endforeach()

  # A quick smoke run so that a broken benchmark shows up in ctest (label
  # "bench"); the real measurements are scripts/bench.sh's.
  add_test(NAME bench.smoke_core
           COMMAND rover_bench_core --benchmark_min_time=0.01 --benchmark_filter=Step|Episode|Investigate|Leave)
  add_test(NAME bench.probe_alloc COMMAND rover_bench_probe alloc)
  set_tests_properties(bench.smoke_core bench.probe_alloc PROPERTIES LABELS bench TIMEOUT 300)
endif()
