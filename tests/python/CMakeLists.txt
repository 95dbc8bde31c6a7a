# The Python binding's tests (pytest), one CTest per file; each compares the binding with the
# built CLI. Only where the bindings are built (RFTAXIS_PYTHON).
if(NOT TARGET rftaxis_python)
  return()
endif()
file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t IN LISTS _py_tests)
  get_filename_component(name ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR} ${t})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${RFTAXIS_PYTHON_BUILD_DIR};RFTAXIS_CLI=$<TARGET_FILE:rftaxis_cli>;RFTAXIS_SOURCE_DIR=${PROJECT_SOURCE_DIR};RFTAXIS_BUILD_DIR=${PROJECT_BINARY_DIR};RFTAXIS_CMAKE=${CMAKE_COMMAND};PYTHONDONTWRITEBYTECODE=1")
endforeach()
