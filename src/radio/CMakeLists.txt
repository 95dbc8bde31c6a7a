rftaxis_module(radio SOURCES path_loss.cpp antenna.cpp walls.cpp shadowing.cpp fading.cpp channel.cpp measurement.cpp kriging.cpp measured_field.cpp
  DEPS core PRIVATE_LIBS nanoflann::nanoflann)
# The vectorised field kernels call std::sqrt; errno is never read, and without -fno-math-errno GCC
# keeps a branch to set it, which stops the loops from vectorising. Results are unchanged
# (sqrt is correctly rounded either way).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(fading.cpp shadowing.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
endif()
