file(GLOB ILGAP_INSTANCES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_instances STATIC ${ILGAP_INSTANCES_SOURCES})
target_include_directories(ilgap_instances PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_instances PUBLIC ilgap_core)
