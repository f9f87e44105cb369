# ilgap_plots: gnuplot-iostream figures regenerated from a sweep's result files
# (docs/figures.md). gnuplot-iostream is header-only but uses Boost.Iostreams
# and Boost.Filesystem (Debian: libgnuplot-iostream-dev pulls them in).
find_package(Boost 1.74 REQUIRED COMPONENTS iostreams filesystem system)
file(GLOB ILGAP_PLOTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_plots STATIC ${ILGAP_PLOTS_SOURCES})
target_include_directories(ilgap_plots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_plots
  PUBLIC ilgap_stats ilgap_walker_experiments ilgap_sweep ilgap_bounds ilgap_instances ilgap_core
  PRIVATE Boost::iostreams Boost::filesystem Boost::system fmt::fmt nlohmann_json::nlohmann_json)
