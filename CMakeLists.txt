cmake_minimum_required(VERSION 3.25)
project(rftaxis VERSION 0.1.0 DESCRIPTION "Gradient-based RSSI taxis for network robotics" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RFTAXIS_BUILD_TESTS "Build the test suite" ON)
option(RFTAXIS_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(RFTAXIS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RFTAXIS_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The ROS 1 nodes (apps/ros, docs/ros.md): on by default where Debian's roscpp is installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RFTAXIS_ROSCPP QUIET roscpp)
option(RFTAXIS_ROS "Build the ROS 1 nodes (apps/ros) and their tests" ${RFTAXIS_ROSCPP_FOUND})
# The Python package (python/, docs/python.md): on by default where Python 3 + numpy + pybind11 are found.
include(cmake/rftaxis_python.cmake)
# Under the sanitizers too: the tests load the ASan-built extension into python3 with the ASan
# runtime preloaded (LD_PRELOAD, tests/python/CMakeLists.txt).
if(RFTAXIS_PYTHON_FOUND)
  set(_python_default ON)
else()
  set(_python_default OFF)
endif()
option(RFTAXIS_PYTHON "Build the Python bindings (python/) and their tests" ${_python_default})
# The MPI sweep driver (apps/mpi, docs/sweep.md): on by default where Debian's OpenMPI is installed.
find_package(MPI QUIET COMPONENTS CXX)
option(RFTAXIS_MPI "Build rftaxis_sweep_mpi (apps/mpi) and its tests" ${MPI_CXX_FOUND})
# Which optional suites this build has, said where build.sh shows it (a suite dropped because its
# packages are missing is a warning; scripts/test.sh turns each ON, so there it is an error).
set(_suites_built "")
set(_suites_off "")
foreach(_suite_found IN ITEMS "ROS;RFTAXIS_ROSCPP_FOUND;roscpp" "MPI;MPI_CXX_FOUND;OpenMPI" "PYTHON;RFTAXIS_PYTHON_FOUND;Python 3 + numpy + pybind11")
  list(GET _suite_found 0 _suite)
  list(GET _suite_found 1 _found)
  list(GET _suite_found 2 _what)
  if(RFTAXIS_${_suite})
    list(APPEND _suites_built ${_suite})
  else()
    list(APPEND _suites_off ${_suite})
    if(NOT ${_found})
      message(WARNING "${_what} not found: the ${_suite} suite is not built. scripts/install-deps.sh installs it; "
                      "-DRFTAXIS_${_suite}=OFF says that is meant.")
    endif()
  endif()
endforeach()
message(STATUS "rftaxis suites built: library + CLI ${_suites_built}; off: ${_suites_off}")

include(GNUInstallDirs)
include(cmake/rftaxis_module.cmake)

# Every dependency is a Debian package (scripts/install-deps.sh); nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)  # libnanoflann-dev: KD-tree neighbour queries (radio/kriging)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # libssl-dev: SHA-256 of sweep specs and journal lines
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

if(RFTAXIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# A fuzz build (scripts/fuzz.sh) instruments every module for libFuzzer's coverage and the
# sanitizers: the scenario, sweep spec and journal targets link the module libraries (fuzz/).
if(RFTAXIS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Modules, in dependency order (each links only to those above it).
add_subdirectory(src/core)
add_subdirectory(src/world)
add_subdirectory(src/radio)
add_subdirectory(src/io)
add_subdirectory(src/calibrate)
add_subdirectory(src/plot)
add_subdirectory(src/robot)
add_subdirectory(src/optim)
add_subdirectory(src/locate)
add_subdirectory(src/seek)
add_subdirectory(src/experiment)

# The one public library target: rftaxis::rftaxis = all modules.
add_library(rftaxis INTERFACE)
add_library(rftaxis::rftaxis ALIAS rftaxis)
get_property(_modules GLOBAL PROPERTY RFTAXIS_MODULES)
target_link_libraries(rftaxis INTERFACE ${_modules})

add_subdirectory(apps/rftaxis)
if(RFTAXIS_PYTHON)
  if(NOT RFTAXIS_PYTHON_FOUND)
    message(FATAL_ERROR "RFTAXIS_PYTHON=ON needs Python 3 with numpy and headers, and pybind11: run scripts/install-deps.sh, "
                        "or configure with -DRFTAXIS_PYTHON=OFF")
  endif()
  add_subdirectory(python)
endif()

if(RFTAXIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RFTAXIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RFTAXIS_FUZZ)
  add_subdirectory(fuzz)
endif()
if(RFTAXIS_ROS)
  add_subdirectory(apps/ros)
endif()
if(RFTAXIS_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "RFTAXIS_MPI is ON but OpenMPI (libopenmpi-dev, openmpi-bin) is not found: run "
                        "scripts/install-deps.sh, or configure with -DRFTAXIS_MPI=OFF")
  endif()
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_subdirectory(apps/mpi)
endif()

# Installation: headers, libraries, the CLI and a CMake package config.
install(DIRECTORY include/rftaxis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rftaxis ${_modules} EXPORT rftaxisTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT rftaxisTargets NAMESPACE rftaxis:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rftaxis)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/rftaxisConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rftaxisConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rftaxis)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rftaxisConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rftaxisConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rftaxisConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rftaxis)
