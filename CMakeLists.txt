cmake_minimum_required(VERSION 3.25)
project(ilgap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_definitions(ILGAP_VERSION="${PROJECT_VERSION}")
# The static libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# ilgap's own libraries are static; the only run path is the one MPI's link
# flags carry, which `cmake --install` cannot rewrite, so there is nothing to rewrite.
set(CMAKE_BUILD_WITH_INSTALL_RPATH ON)
# A function that falls off its end without a value is undefined behaviour: an error.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                    -Werror=return-type)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
include(cmake/ilgap_find_cholmod.cmake)
find_package(Threads REQUIRED)
find_package(fmt 9 REQUIRED)
option(ILGAP_WITH_MPI "Run sweeps across MPI ranks (OpenMPI: libopenmpi-dev)" OFF)
if(ILGAP_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
# The MuJoCo walkers (Hopper, Walker2d) where MuJoCo is installed; without it
# every other part builds and the Hopper and Walker2d commands exit 2 saying so.
find_package(mujoco 2.2 QUIET)
option(ILGAP_WITH_MUJOCO "The MuJoCo walkers (libmujoco-dev, libqhull-dev)" ${mujoco_FOUND})
if(ILGAP_WITH_MUJOCO AND NOT mujoco_FOUND)
  find_package(mujoco 2.2 REQUIRED)  # fails, naming what is missing
endif()

include(cmake/ilgap_export_library.cmake)

# The data ilgap ships, laid out in the build tree as it is installed
# (PREFIX/share/ilgap): the binaries find it relative to their own location
# (ilgap/data_dir.hpp), in the build tree through these links.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/ilgap)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/benches/sweeps ${PROJECT_BINARY_DIR}/share/ilgap/sweeps SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/instances/walkers ${PROJECT_BINARY_DIR}/share/ilgap/walkers
     SYMBOLIC)

add_subdirectory(core)
add_subdirectory(nn)
add_subdirectory(stats)
add_subdirectory(walkers)
add_subdirectory(instances)
add_subdirectory(bounds)
add_subdirectory(benches)
add_subdirectory(search)
add_subdirectory(plots)
add_subdirectory(cli)
option(ILGAP_WITH_PYTHON "The Python module ilgap (pybind11-dev, python3-numpy)" ON)
if(ILGAP_WITH_PYTHON)
  # Debian's pybind11, numpy and pytest serve Debian's interpreter; a python3
  # earlier on PATH (pyenv, conda) would get a module that cannot import numpy.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  include(cmake/ilgap_require_python_modules.cmake)
  ilgap_require_python_modules(numpy)
  find_package(pybind11 2.10 REQUIRED CONFIG)
  add_subdirectory(python)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# `cmake --install build --prefix DIR`: bin/ilgap, lib/libilgap_*.a,
# include/ilgap, share/ilgap (presets, walker models and experts), the Python
# package, and lib/cmake/ilgap for find_package(ilgap) (docs/formats.md, "Installed layout").
install(DIRECTORY benches/sweeps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ilgap/sweeps)
install(DIRECTORY instances/walkers/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ilgap/walkers)
include(CMakePackageConfigHelpers)
set(ILGAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ilgap)
install(EXPORT ilgapTargets NAMESPACE ilgap:: DESTINATION ${ILGAP_CMAKE_DIR})
configure_package_config_file(cmake/ilgapConfig.cmake.in ${PROJECT_BINARY_DIR}/ilgapConfig.cmake
  INSTALL_DESTINATION ${ILGAP_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ilgapConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ilgapConfig.cmake ${PROJECT_BINARY_DIR}/ilgapConfigVersion.cmake
  cmake/ilgap_find_cholmod.cmake DESTINATION ${ILGAP_CMAKE_DIR})

# cpack -G DEB: the installed tree as a Debian package.
set(CPACK_PACKAGE_NAME ilgap)
set(CPACK_PACKAGE_CONTACT "ilgap maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Exact checks of imitation-learning rates (BC, MM, RE)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
