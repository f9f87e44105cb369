# Continuous-control walkers. ilgap_walkers holds the environment interface,
# rollouts, ARS, BC, the membership oracles, the replay estimate and the
# compass-gait walker (Boost.Odeint), and needs no MuJoCo; ilgap_mujoco_walkers
# adds the MuJoCo Hopper and Walker2d: src/mujoco_env.cpp with MuJoCo
# (ILGAP_WITH_MUJOCO), else src/mujoco_absent.cpp, whose models refuse to load
# with one line saying why. ilgap_core, the tabular library, depends on neither.
file(GLOB ILGAP_WALKERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM ILGAP_WALKERS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/mujoco_env.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/mujoco_absent.cpp)
add_library(ilgap_walkers STATIC ${ILGAP_WALKERS_SOURCES})
ilgap_export_library(ilgap_walkers walkers ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_walkers
  PUBLIC ilgap_stats ilgap_nn ilgap_core Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Boost::headers
  PRIVATE Threads::Threads)

if(ILGAP_WITH_MUJOCO)
  add_library(ilgap_mujoco_walkers STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/mujoco_env.cpp)
  target_link_libraries(ilgap_mujoco_walkers PUBLIC ilgap_walkers PRIVATE mujoco::mujoco)
else()
  add_library(ilgap_mujoco_walkers STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/mujoco_absent.cpp)
  target_link_libraries(ilgap_mujoco_walkers PUBLIC ilgap_walkers)
endif()
set_target_properties(ilgap_mujoco_walkers PROPERTIES EXPORT_NAME mujoco_walkers)
install(TARGETS ilgap_mujoco_walkers EXPORT ilgapTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
