find_package(Catch2 2 REQUIRED)
find_package(rapidcheck REQUIRED)
include(Catch)

add_library(ilgap_test_main STATIC main.cpp)
target_link_libraries(ilgap_test_main PUBLIC Catch2::Catch2)

file(GLOB ILGAP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(ilgap_unit_tests ${ILGAP_UNIT_TESTS})
target_link_libraries(ilgap_unit_tests PRIVATE ilgap_test_main ilgap_stats ilgap_search ilgap_bounds ilgap_instances ilgap_core)
target_link_libraries(ilgap_unit_tests PRIVATE ilgap_walker_experiments ilgap_mujoco_walkers ilgap_walkers ilgap_nn)
# The sweep partition is tested in-process; the MPI tests exist where MPI is built.
target_link_libraries(ilgap_unit_tests PRIVATE ilgap_sweep)
# The figure builders are tested on their data, before drawing (test_curve_figures).
target_link_libraries(ilgap_unit_tests PRIVATE ilgap_plots)
if(ILGAP_WITH_MPI)
  set_source_files_properties(unit/test_sweep_shards.cpp PROPERTIES
    COMPILE_DEFINITIONS "ILGAP_MPIEXEC=\"${MPIEXEC_EXECUTABLE}\"")
endif()
target_compile_definitions(ilgap_unit_tests PRIVATE
  ILGAP_BINARY="$<TARGET_FILE:ilgap>" ILGAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ilgap_unit_tests ilgap)
# --warn NoTests: a test whose name CTest cannot hand back to Catch fails
# instead of passing with nothing run.
if(ILGAP_WITH_MUJOCO)
  # Only this file asks (its no-MuJoCo case), so the other files compile alike in both builds.
  set_source_files_properties(unit/test_walkers.cpp PROPERTIES COMPILE_DEFINITIONS ILGAP_WITH_MUJOCO)
  catch_discover_tests(ilgap_unit_tests EXTRA_ARGS --warn NoTests PROPERTIES LABELS unit)
else()
  # The Hopper and Walker2d cases ([mujoco]) need MuJoCo.
  catch_discover_tests(ilgap_unit_tests TEST_SPEC "~[mujoco]" EXTRA_ARGS --warn NoTests PROPERTIES LABELS unit)
endif()

# Property-based tests of the paper's statements (RapidCheck; docs/properties.md).
file(GLOB ILGAP_PROPERTY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/properties/*.cpp)
add_executable(ilgap_property_tests ${ILGAP_PROPERTY_TESTS})
target_link_libraries(ilgap_property_tests PRIVATE
  ilgap_test_main ilgap_bounds ilgap_instances ilgap_core rapidcheck rapidcheck_catch fmt::fmt)
catch_discover_tests(ilgap_property_tests EXTRA_ARGS --warn NoTests PROPERTIES LABELS property)
# The reproducibility property runs ilgap::run_sweep in-process.
target_link_libraries(ilgap_property_tests PRIVATE ilgap_sweep)

# The Python module's pytest tests (tests/python), one CTest test per file so
# that they run in parallel; each compares the bindings with the CLI binary.
if(TARGET ilgap_python)
  ilgap_require_python_modules(pytest)
  file(GLOB ILGAP_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file IN LISTS ILGAP_PYTHON_TESTS)
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${test_name} PROPERTIES LABELS python
      ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;ILGAP_BINARY=$<TARGET_FILE:ilgap>")
  endforeach()
endif()

# `cmake --install` into a temporary prefix, then the installed binary, an
# outside CMake project on ilgap::core and the installed Python module.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                              ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                              $<$<TARGET_EXISTS:ilgap_python>:${Python3_EXECUTABLE}>)
set_tests_properties(install PROPERTIES LABELS install)
