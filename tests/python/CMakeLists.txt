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
# Under the sanitizers (scripts/test.sh --sanitize) the extension is built with ASan and UBSan; a
# plain python3 is not, so the ASan runtime must come first in its library list: it is preloaded
# (LD_PRELOAD of the compiler's own libasan.so, the one the extension links, and libstdc++). Python allocates through
# malloc (PYTHONMALLOC=malloc) so that ASan sees every heap block; CPython and numpy keep their
# allocations to the end, so no leak report (as for the ROS tests).
set(_py_sanitizer_env "")
if(RFTAXIS_SANITIZE)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set(_asan_lib_name libasan.so)
  else()
    set(_asan_lib_name libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_asan_lib_name} OUTPUT_VARIABLE _asan_lib
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${_asan_lib}" OR NOT EXISTS "${_asan_lib}")
    message(FATAL_ERROR "RFTAXIS_SANITIZE with RFTAXIS_PYTHON: the ASan runtime ${_asan_lib_name} of ${CMAKE_CXX_COMPILER} "
                        "was not found (got '${_asan_lib}'); configure with -DRFTAXIS_PYTHON=OFF")
  endif()
  # ... and libstdc++ with it: ASan resolves the real __cxa_throw when it starts, and python3 does
  # not link libstdc++, so without it the first C++ exception stops the process ("CHECK failed:
  # asan_interceptors.cpp: real___cxa_throw != 0").
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE _stdcxx_lib
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(_stdcxx_lib "${_stdcxx_lib}" REALPATH)
  if(NOT EXISTS "${_stdcxx_lib}")
    message(FATAL_ERROR "RFTAXIS_SANITIZE with RFTAXIS_PYTHON: libstdc++.so of ${CMAKE_CXX_COMPILER} not found; "
                        "configure with -DRFTAXIS_PYTHON=OFF")
  endif()
  set(_py_sanitizer_env "LD_PRELOAD=${_asan_lib} ${_stdcxx_lib};PYTHONMALLOC=malloc;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t IN LISTS _py_tests)
  get_filename_component(name ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR} ${t})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${RFTAXIS_PYTHON_BUILD_DIR};RFTAXIS_CLI=$<TARGET_FILE:rftaxis_cli>;RFTAXIS_SOURCE_DIR=${PROJECT_SOURCE_DIR};RFTAXIS_BUILD_DIR=${PROJECT_BINARY_DIR};RFTAXIS_CMAKE=${CMAKE_COMMAND};PYTHONDONTWRITEBYTECODE=1")
  if(_py_sanitizer_env)
    set_property(TEST python.${name} APPEND PROPERTY ENVIRONMENT ${_py_sanitizer_env})
  endif()
endforeach()
