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
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_package(Threads REQUIRED)
find_package(fmt 9 REQUIRED)
option(ILGAP_WITH_MPI "Run sweeps across MPI ranks (OpenMPI: libopenmpi-dev)" OFF)
if(ILGAP_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# The data ilgap ships, laid out in the build tree as it is installed
# (PREFIX/share/ilgap): the binaries find it relative to their own location
# (ilgap/data_dir.hpp), in the build tree through these links.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/ilgap)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/benches/sweeps ${PROJECT_BINARY_DIR}/share/ilgap/sweeps SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/instances/walkers ${PROJECT_BINARY_DIR}/share/ilgap/walkers
     SYMBOLIC)

add_subdirectory(core)
add_subdirectory(stats)
add_subdirectory(instances)
add_subdirectory(bounds)
add_subdirectory(benches)
add_subdirectory(search)
add_subdirectory(plots)
add_subdirectory(cli)
option(ILGAP_WITH_PYTHON "The Python module ilgap (pybind11-dev, python3-numpy)" ON)
if(ILGAP_WITH_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 REQUIRED CONFIG)
  add_subdirectory(python)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
