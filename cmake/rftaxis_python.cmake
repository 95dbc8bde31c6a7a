# Finds what the Python bindings (python/, docs/python.md) need: a Python 3 interpreter that can
# import numpy, its development headers and pybind11 (Debian: python3-dev python3-numpy
# pybind11-dev). Sets RFTAXIS_PYTHON_FOUND. Without -DPython3_EXECUTABLE=..., the interpreter is
# the first `python3` on PATH that imports numpy, else /usr/bin/python3 (a pyenv or venv python3
# without numpy earlier on PATH is passed over rather than turning the bindings off).
set(RFTAXIS_PYTHON_FOUND FALSE)
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(_rftaxis_path_python3 NAMES python3 NO_CACHE)
  foreach(_candidate IN ITEMS ${_rftaxis_path_python3} /usr/bin/python3)
    if(EXISTS "${_candidate}")
      execute_process(COMMAND "${_candidate}" -c "import numpy, sys; print(sys.executable)"
                      RESULT_VARIABLE _rc OUTPUT_VARIABLE _exe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(_rc EQUAL 0 AND _exe)
        set(Python3_EXECUTABLE "${_exe}" CACHE FILEPATH "Python 3 interpreter for the bindings")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(RFTAXIS_PYTHON_FOUND TRUE)
  else()
    message(STATUS "pybind11 (pybind11-dev) not found: the Python bindings are not built")
  endif()
else()
  message(STATUS "Python 3 with numpy and headers not found: the Python bindings are not built")
endif()
