pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
file(GLOB ILGAP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_core STATIC ${ILGAP_CORE_SOURCES})
ilgap_export_library(ilgap_core core ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers fmt::fmt
  PRIVATE PkgConfig::CLP PkgConfig::NLOPT SuiteSparse::CHOLMOD Threads::Threads)
# The staircase IPM's dense block kernels again for AVX2 + FMA and for
# AVX-512; the copy is chosen at run time (src/staircase_kernels.hpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  foreach(isa IN ITEMS avx2 avx512)
    add_library(ilgap_staircase_${isa} OBJECT src/staircase_kernels.cpp)
    target_compile_definitions(ilgap_staircase_${isa} PRIVATE ILGAP_KERNEL_NAMESPACE=${isa})
    target_link_libraries(ilgap_staircase_${isa} PRIVATE Eigen3::Eigen)
    target_sources(ilgap_core PRIVATE $<TARGET_OBJECTS:ilgap_staircase_${isa}>)
  endforeach()
  target_compile_options(ilgap_staircase_avx2 PRIVATE -mavx2 -mfma)
  # GCC 12 warns of an uninitialised variable inside its own AVX-512 intrinsics.
  target_compile_options(ilgap_staircase_avx512 PRIVATE -mavx512f -mavx512dq -mavx2 -mfma
    -Wno-maybe-uninitialized)
  set_source_files_properties(src/staircase_kernels.cpp TARGET_DIRECTORY ilgap_core
    PROPERTIES COMPILE_DEFINITIONS ILGAP_HAVE_ISA_KERNELS)
endif()
