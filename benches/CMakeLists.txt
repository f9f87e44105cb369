file(GLOB ILGAP_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/src/*.cpp)
add_library(ilgap_sweep STATIC ${ILGAP_SWEEP_SOURCES})
ilgap_export_library(ilgap_sweep sweep ${CMAKE_CURRENT_SOURCE_DIR}/sweep/include)
target_link_libraries(ilgap_sweep PUBLIC ilgap_stats ilgap_bounds ilgap_instances ilgap_core PRIVATE Threads::Threads)
add_subdirectory(perf)  # performance benchmarks; built only where Google Benchmark is found

# Rate sweeps of the linear-expert setting (docs/linear.md).
file(GLOB ILGAP_LINEAR_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/linear/src/*.cpp)
add_library(ilgap_linear_sweep STATIC ${ILGAP_LINEAR_SWEEP_SOURCES})
target_include_directories(ilgap_linear_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/linear/include)
target_link_libraries(ilgap_linear_sweep PUBLIC ilgap_stats ilgap_sweep ilgap_bounds ilgap_instances ilgap_core)
add_subdirectory(walkers)  # walker experiments (compass gait, MuJoCo walkers)
