# The Python module: the package python/ilgap (pure Python) around ilgap._ilgap
# (pybind11, src/), laid out in the build tree as installed, so that
# PYTHONPATH=build/python imports it (tests/python are its pytest tests).
file(GLOB ILGAP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(ilgap_python MODULE ${ILGAP_PYTHON_SOURCES})
target_link_libraries(ilgap_python PRIVATE ilgap_sweep ilgap_bounds ilgap_instances ilgap_core
                      fmt::fmt)
set_target_properties(ilgap_python PROPERTIES
  OUTPUT_NAME _ilgap
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/ilgap)
# Debian's python3 reads PREFIX/lib/python3/dist-packages for /usr (and
# /usr/local/lib/python3.X/dist-packages for /usr/local: set this there).
set(ILGAP_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python package ilgap, relative to the prefix")
install(TARGETS ilgap_python LIBRARY DESTINATION ${ILGAP_PYTHON_INSTALL_DIR}/ilgap)
install(FILES ilgap/__init__.py DESTINATION ${ILGAP_PYTHON_INSTALL_DIR}/ilgap)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/python/ilgap)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/ilgap/__init__.py
     ${PROJECT_BINARY_DIR}/python/ilgap/__init__.py SYMBOLIC)
