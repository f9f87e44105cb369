file(GLOB ILGAP_BOUNDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_bounds STATIC ${ILGAP_BOUNDS_SOURCES})
ilgap_export_library(ilgap_bounds bounds ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_bounds PUBLIC ilgap_core)
