# ilgap_stats: statistics of measured values (means with confidence intervals,
# correlation, exponent fits with bootstrap intervals), shared by the bounds,
# the sweeps, the walkers and the figures. It needs only Eigen, Boost.Math and
# the reproducible random stream of ilgap/rng.hpp.
file(GLOB ILGAP_STATS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilgap_stats STATIC ${ILGAP_STATS_SOURCES})
ilgap_export_library(ilgap_stats stats ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilgap_stats PUBLIC Eigen3::Eigen Boost::headers PRIVATE ilgap_core fmt::fmt)
