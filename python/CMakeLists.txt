# The Python package `rftaxis` (docs/python.md): the extension module rftaxis._rftaxis over the
# library, plus the pure-Python half (python/rftaxis/). An adapter at the edge: it links the
# library; nothing in the library knows of it.
#
# Build tree: ${PROJECT_BINARY_DIR}/python is an importable package root
#   (PYTHONPATH=build/python python3 -c "import rftaxis").
# Install: ${CMAKE_INSTALL_PREFIX}/${RFTAXIS_PYTHON_INSTALL_DIR}/rftaxis (component `python`).
set(RFTAXIS_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the rftaxis Python package, relative to the prefix")
set(RFTAXIS_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")

pybind11_add_module(rftaxis_python MODULE NO_EXTRAS
  src/module.cpp src/errors.cpp src/scenario.cpp src/simulate.cpp src/rssi.cpp src/calibrate.cpp src/locate.cpp)
target_link_libraries(rftaxis_python PRIVATE rftaxis::rftaxis)
rftaxis_warnings(rftaxis_python)
set_target_properties(rftaxis_python PROPERTIES OUTPUT_NAME _rftaxis
                      LIBRARY_OUTPUT_DIRECTORY ${RFTAXIS_PYTHON_BUILD_DIR}/rftaxis)

# The pure-Python files beside the module, so the build tree imports as installed.
set(_py_files __init__.py _rftaxis.pyi py.typed)
set(_py_outputs "")
foreach(f IN LISTS _py_files)
  add_custom_command(OUTPUT ${RFTAXIS_PYTHON_BUILD_DIR}/rftaxis/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/rftaxis/${f} ${RFTAXIS_PYTHON_BUILD_DIR}/rftaxis/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rftaxis/${f})
  list(APPEND _py_outputs ${RFTAXIS_PYTHON_BUILD_DIR}/rftaxis/${f})
endforeach()
add_custom_target(rftaxis_python_files ALL DEPENDS ${_py_outputs})
add_dependencies(rftaxis_python rftaxis_python_files)

install(TARGETS rftaxis_python LIBRARY DESTINATION ${RFTAXIS_PYTHON_INSTALL_DIR}/rftaxis COMPONENT python)
list(TRANSFORM _py_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/rftaxis/)
install(FILES ${_py_files} DESTINATION ${RFTAXIS_PYTHON_INSTALL_DIR}/rftaxis COMPONENT python)
