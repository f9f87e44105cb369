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
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
# SuiteSparse's CHOLMOD (Debian: libsuitesparse-dev). SuiteSparse 5 ships
# neither a CMake package nor a pkg-config file, so the header and library
# are found directly; SuiteSparse 7's CMake package is preferred if present.
find_package(CHOLMOD CONFIG QUIET)
if(NOT TARGET SuiteSparse::CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION ${CHOLMOD_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES ${SUITESPARSE_CONFIG_LIBRARY})
  message(STATUS "CHOLMOD: ${CHOLMOD_LIBRARY}")
endif()
find_package(Threads REQUIRED)
find_package(fmt 9 REQUIRED)
option(ILGAP_WITH_MPI "Run sweeps across MPI ranks (OpenMPI: libopenmpi-dev)" OFF)
if(ILGAP_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

add_subdirectory(core)
add_subdirectory(stats)
add_subdirectory(instances)
add_subdirectory(bounds)
add_subdirectory(benches)
add_subdirectory(search)
add_subdirectory(plots)
add_subdirectory(cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
