file(GLOB ILGAP_INSTANCES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_instances STATIC ${ILGAP_INSTANCES_SOURCES})
ilgap_export_library(ilgap_instances instances ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_instances PUBLIC ilgap_core)
