# The sweep's CLI side (options, final files, figures), shared with the MPI driver (apps/mpi).
set(RFTAXIS_SWEEP_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sweep_app.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simulate_output.cpp)
add_library(rftaxis_sweep_app STATIC ${RFTAXIS_SWEEP_APP_SOURCES})
target_include_directories(rftaxis_sweep_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rftaxis_sweep_app PUBLIC rftaxis::rftaxis CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
rftaxis_warnings(rftaxis_sweep_app)
# Provenance: the version and `git describe` of the tree, baked in at configure time (no network).
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE RFTAXIS_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR RFTAXIS_GIT_DESCRIBE STREQUAL "")
  set(RFTAXIS_GIT_DESCRIBE "unknown")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sweep_app.cpp PROPERTIES COMPILE_DEFINITIONS
  "RFTAXIS_VERSION=\"${PROJECT_VERSION}\";RFTAXIS_GIT_DESCRIBE=\"${RFTAXIS_GIT_DESCRIBE}\"")

file(GLOB RFTAXIS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RFTAXIS_CLI_SOURCES ${RFTAXIS_SWEEP_APP_SOURCES})
add_executable(rftaxis_cli ${RFTAXIS_CLI_SOURCES})
set_target_properties(rftaxis_cli PROPERTIES OUTPUT_NAME rftaxis)
target_link_libraries(rftaxis_cli PRIVATE rftaxis_sweep_app rftaxis::rftaxis CLI11::CLI11 nlohmann_json::nlohmann_json)
rftaxis_warnings(rftaxis_cli)
install(TARGETS rftaxis_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `rftaxis bench` / `rftaxis paper` find their scenarios without --suite / --root from any working
# directory (apps/rftaxis/data_root.hpp): the installed copy beside the binary, else this source tree.
file(RELATIVE_PATH RFTAXIS_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/rftaxis)
target_compile_definitions(rftaxis_cli PRIVATE RFTAXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               RFTAXIS_DATA_FROM_BIN="${RFTAXIS_DATA_FROM_BIN}")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis/bench
        FILES_MATCHING PATTERN "*.yaml")
# bench --flat: the flat's scenarios and what they name (relative paths ../../examples/...).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/flat DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis/bench FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/maps ${PROJECT_SOURCE_DIR}/examples/surveys
        DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis/examples)
install(FILES ${PROJECT_SOURCE_DIR}/tests/data/scenarios/multipath_room.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis/tests/data/scenarios)
# The shipped scenarios and floor-plan maps (the demo's flat), with their licence notes.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.pgm" PATTERN "*.md")
