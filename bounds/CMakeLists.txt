file(GLOB ILGAP_BOUNDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_bounds STATIC ${ILGAP_BOUNDS_SOURCES})
target_include_directories(ilgap_bounds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_bounds PUBLIC ilgap_core)
