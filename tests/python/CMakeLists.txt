# The Python binding's tests (pytest), one CTest per file; each compares the binding with the
# built CLI. Only where the bindings are built (RFTAXIS_PYTHON).
if(NOT TARGET rftaxis_python)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _pytest_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _pytest_rc EQUAL 0)
  message(FATAL_ERROR "The Python tests need pytest (python3-pytest) for ${Python3_EXECUTABLE}: run scripts/install-deps.sh, "
                      "or configure with -DRFTAXIS_PYTHON=OFF")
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
