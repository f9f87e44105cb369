pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
file(GLOB ILGAP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_core STATIC ${ILGAP_CORE_SOURCES})
target_include_directories(ilgap_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers fmt::fmt
  PRIVATE PkgConfig::CLP PkgConfig::NLOPT Threads::Threads)
add_subdirectory(walkers)
