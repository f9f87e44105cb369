pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
file(GLOB ILGAP_SEARCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_search STATIC ${ILGAP_SEARCH_SOURCES})
target_include_directories(ilgap_search PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_search PUBLIC ilgap_stats ilgap_sweep ilgap_bounds ilgap_instances ilgap_core
                      PRIVATE PkgConfig::NLOPT)
