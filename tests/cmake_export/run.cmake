# ctest driver: install the build tree into a scratch prefix, then configure, build and run the
# consumer against it; and run the installed `rftaxis bench` from a scratch directory: it must use
# the installed scenarios (<prefix>/share/rftaxis/bench/scenarios), not the source tree's. Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR, SANITIZE (the installed static
# libraries of a sanitizer build need the consumer linked with the same runtime).
file(REMOVE_RECURSE ${WORK_DIR})
set(sanitize_flags "")
if(SANITIZE)
  set(sanitize_flags -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/cmake_export -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release ${sanitize_flags}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer computed the wrong power: ${rc}")
endif()
file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere)
execute_process(COMMAND ${WORK_DIR}/prefix/bin/rftaxis bench --runs 1 --no-quartic --json
                WORKING_DIRECTORY ${WORK_DIR}/elsewhere RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the installed rftaxis bench failed (${rc}): ${err}")
endif()
file(REAL_PATH ${WORK_DIR}/prefix/share/rftaxis/bench/scenarios installed_suite)
string(FIND "${err}" "bench: suite ${installed_suite}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "the installed rftaxis bench did not use ${installed_suite}: ${err}")
endif()
