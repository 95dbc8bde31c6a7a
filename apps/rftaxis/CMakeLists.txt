file(GLOB RFTAXIS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rftaxis_cli ${RFTAXIS_CLI_SOURCES})
set_target_properties(rftaxis_cli PROPERTIES OUTPUT_NAME rftaxis)
target_link_libraries(rftaxis_cli PRIVATE rftaxis::rftaxis CLI11::CLI11 nlohmann_json::nlohmann_json)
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
