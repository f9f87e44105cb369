# The walker experiments: BC gaps, replay-estimate errors and the MM / RE games over N and
# seeds, and the resumable grid of them over environments and variants.
file(GLOB ILGAP_WALKER_EXPERIMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_walker_experiments STATIC ${ILGAP_WALKER_EXPERIMENT_SOURCES})
target_include_directories(ilgap_walker_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_walker_experiments PUBLIC ilgap_mujoco_walkers ilgap_walkers ilgap_stats ilgap_sweep ilgap_bounds ilgap_core fmt::fmt)
