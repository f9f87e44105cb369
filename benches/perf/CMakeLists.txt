# Performance benchmarks (not tests; run them with benches/perf/run.sh).
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benches/perf is not built")
  return()
endif()
add_executable(ilgap_perf_bench perf_bench.cpp)
target_link_libraries(ilgap_perf_bench PRIVATE ilgap_instances ilgap_core benchmark::benchmark)
add_executable(ilgap_perf_driver perf_driver.cpp)
target_link_libraries(ilgap_perf_driver PRIVATE ilgap_stats ilgap_bounds ilgap_instances ilgap_core CLI11::CLI11)
set_target_properties(ilgap_perf_bench ilgap_perf_driver PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/perf)
