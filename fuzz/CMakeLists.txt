# libFuzzer targets for ilgap's input readers (docs/errors.md, fuzz/README.md).
# A separate project built with clang, so the main build stays g++-only:
#   CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz && cmake --build build-fuzz -j2
cmake_minimum_required(VERSION 3.25)
project(ilgap_fuzz VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

get_filename_component(ILGAP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
file(READ ${ILGAP_ROOT}/CMakeLists.txt ILGAP_TOP)
string(REGEX MATCH "project\\(ilgap VERSION ([0-9.]+)" _ ${ILGAP_TOP})
add_compile_definitions(ILGAP_VERSION="${CMAKE_MATCH_1}")

# Every library is instrumented for coverage and checked by ASan and UBSan;
# only the fuzz targets link libFuzzer's main.
set(ILGAP_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
add_compile_options(${ILGAP_FUZZ_SANITIZERS} -fsanitize=fuzzer-no-link)
add_link_options(${ILGAP_FUZZ_SANITIZERS})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
include(${ILGAP_ROOT}/cmake/ilgap_find_cholmod.cmake)
find_package(Threads REQUIRED)
find_package(fmt 9 REQUIRED)

include(${ILGAP_ROOT}/cmake/ilgap_export_library.cmake)  # the libraries declare their exports
add_subdirectory(${ILGAP_ROOT}/core core)
add_subdirectory(${ILGAP_ROOT}/instances instances)
add_subdirectory(${ILGAP_ROOT}/bounds bounds)
# Only the configuration reader of the sweep library: the rest of it reads no
# outside input.
add_library(ilgap_sweep_config STATIC ${ILGAP_ROOT}/benches/sweep/src/sweep_config.cpp)
target_include_directories(ilgap_sweep_config PUBLIC ${ILGAP_ROOT}/benches/sweep/include)
target_link_libraries(ilgap_sweep_config PUBLIC ilgap_instances ilgap_core)

foreach(target instance dataset sweep_config)
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ilgap_sweep_config ilgap_instances ilgap_core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
