# ilgap_export_library(TARGET NAME INCLUDE_DIR): installs a static library and
# its public headers (INCLUDE_DIR/ilgap/...) and exports it as ilgap::NAME
# (lib/cmake/ilgap/ilgapConfig.cmake). Shared by the main and the fuzz projects.
include(GNUInstallDirs)
function(ilgap_export_library target name include_dir)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${include_dir}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT ilgapTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
