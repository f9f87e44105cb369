file(GLOB ILGAP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ilgap ${ILGAP_CLI_SOURCES})
target_link_libraries(ilgap PRIVATE ilgap_plots ilgap_search ilgap_sweep ilgap_bounds ilgap_instances ilgap_core CLI11::CLI11)

target_link_libraries(ilgap PRIVATE ilgap_linear_sweep)
target_link_libraries(ilgap PRIVATE ilgap_walker_experiments ilgap_mujoco_walkers ilgap_walkers)
target_compile_definitions(ilgap PRIVATE ILGAP_PRESET_DIR="${PROJECT_SOURCE_DIR}/benches/sweeps")
set_target_properties(ilgap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(ILGAP_WITH_MPI)
  # Sweeps across the ranks of an MPI job (cli/mpi/sweep_ranks.cpp, the only MPI code).
  target_sources(ilgap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mpi/sweep_ranks.cpp)
  target_link_libraries(ilgap PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ilgap PRIVATE ILGAP_WITH_MPI)
endif()
