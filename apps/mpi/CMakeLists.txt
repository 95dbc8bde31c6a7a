# rftaxis_sweep_mpi: `rftaxis sweep` over MPI ranks (docs/sweep.md). An adapter at the edge: it
# links the library and the sweep's CLI side, and only it links MPI.
add_executable(rftaxis_sweep_mpi rftaxis_sweep_mpi.cpp mpi_work_source.cpp)
target_link_libraries(rftaxis_sweep_mpi PRIVATE rftaxis_sweep_app MPI::MPI_CXX)
rftaxis_warnings(rftaxis_sweep_mpi)
install(TARGETS rftaxis_sweep_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
