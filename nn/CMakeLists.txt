# Dense networks (ilgap_nn): multi-layer perceptrons with hand-derived
# backpropagation on Eigen, Adam/OAdam and weight files. Depends on core only
# (errors, JSON fields, the atomic writer); the walkers' neural learners use it.
file(GLOB ILGAP_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_nn STATIC ${ILGAP_NN_SOURCES})
ilgap_export_library(ilgap_nn nn ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_nn
  PUBLIC ilgap_core Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
