# End-to-end checks of the rftaxis command line (exit codes, outputs), driven by a shell script.
add_test(NAME cli.end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rftaxis_cli>
                                      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
set_tests_properties(cli.end_to_end PROPERTIES TIMEOUT 300)
add_test(NAME cli.paper_bench COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_bench_test.sh $<TARGET_FILE:rftaxis_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paper_bench_out)
# Issue 26, item 5: one full (not --quick) claims check: every claim of `rftaxis paper` at its full
# size passes: exit 0, no claim FAILS (about 33 s wall with --threads 2 on the 2-core machine, figures included).
add_test(NAME cli.paper_full COMMAND $<TARGET_FILE:rftaxis_cli> paper --threads 2 --out ${CMAKE_CURRENT_BINARY_DIR}/paper_full_out)
set_tests_properties(cli.paper_full PROPERTIES TIMEOUT 900
  FAIL_REGULAR_EXPRESSION "FAILS")
add_test(NAME cli.one_world COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/one_world_test.sh $<TARGET_FILE:rftaxis_cli>
                                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/one_world_out)
add_test(NAME cli.calibrate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_test.sh $<TARGET_FILE:rftaxis_cli>
                                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/calibrate_out)
set_tests_properties(cli.calibrate PROPERTIES TIMEOUT 300)
# Issue 23: rftaxis locate (the Kolakowski drive, the honesty check, bad input).
add_test(NAME cli.locate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/locate_test.sh $<TARGET_FILE:rftaxis_cli>
                                  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/locate_out)
set_tests_properties(cli.locate PROPERTIES TIMEOUT 300)
# Issue 16: rftaxis sweep (resume after SIGKILL, torn lines, bad specs, simulate's episodes).
add_test(NAME cli.sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:rftaxis_cli>
                                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_out)
set_tests_properties(cli.sweep PROPERTIES TIMEOUT 300)
# Issue 26: the docs name no function or type the code does not have.
add_test(NAME docs.names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_names_test.sh ${PROJECT_SOURCE_DIR})
# Issue 26: scripts/test.sh builds every optional suite or fails, unless one is switched off explicitly.
add_test(NAME scripts.suites COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/suites_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                                      ${CMAKE_CURRENT_BINARY_DIR}/suites_out)
set_tests_properties(scripts.suites PROPERTIES TIMEOUT 300)
if(RFTAXIS_MPI)
  if(NOT MPIEXEC_EXECUTABLE)
    message(FATAL_ERROR "RFTAXIS_MPI tests need mpiexec (openmpi-bin): run scripts/install-deps.sh, or configure with -DRFTAXIS_MPI=OFF")
  endif()
  add_test(NAME cli.sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi_test.sh $<TARGET_FILE:rftaxis_sweep_mpi>
                                       $<TARGET_FILE:rftaxis_cli> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                                       ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi_out)
  set_tests_properties(cli.sweep_mpi PROPERTIES TIMEOUT 300)
  # Under the sanitizers: OpenMPI's own libraries and plugins (not instrumented) keep allocations to
  # the end of MPI_Finalize; LeakSanitizer reports them, not ours. No leak report for this test.
  if(RFTAXIS_SANITIZE)
    set_tests_properties(cli.sweep_mpi PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
# Issue 26: the rate claims of `rftaxis paper` against a tolerance fixed before the run.
rftaxis_test(paper_claims_test SOURCES paper_claims_test.cpp ${PROJECT_SOURCE_DIR}/apps/rftaxis/paper_rate_claim.cpp
  LIBS rftaxis::rftaxis)
target_include_directories(paper_claims_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/rftaxis)
