# Continuous-control walkers (MuJoCo). A separate target so that ilgap_core,
# the tabular library, never depends on MuJoCo.
find_package(mujoco 2.2 REQUIRED)
file(GLOB ILGAP_WALKERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_walkers STATIC ${ILGAP_WALKERS_SOURCES})
target_include_directories(ilgap_walkers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_walkers
  PUBLIC ilgap_core Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE mujoco::mujoco Threads::Threads)
target_compile_definitions(ilgap_walkers PRIVATE
  ILGAP_WALKERS_DIR="${PROJECT_SOURCE_DIR}/instances/walkers")
