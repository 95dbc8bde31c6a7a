find_package(benchmark REQUIRED)
add_executable(rftaxis_bench_field field_bench.cpp)
target_link_libraries(rftaxis_bench_field PRIVATE rftaxis::radio benchmark::benchmark benchmark::benchmark_main)
rftaxis_warnings(rftaxis_bench_field)

# Optional: rftaxis against ns-3 3.37's propagation models (Debian 12: apt-get install libns3-dev).
# Found by header and libraries (the Debian ns3-*.pc files carry malformed flags, and its CMake
# package wants GSL's development files); without them the target is simply not built.
find_path(NS3_INCLUDE_DIR ns3/propagation-loss-model.h)
find_library(NS3_CORE_LIBRARY NAMES ns3-core)
find_library(NS3_NETWORK_LIBRARY NAMES ns3-network)
find_library(NS3_MOBILITY_LIBRARY NAMES ns3-mobility)
find_library(NS3_PROPAGATION_LIBRARY NAMES ns3-propagation)
if(NS3_INCLUDE_DIR AND NS3_CORE_LIBRARY AND NS3_NETWORK_LIBRARY AND NS3_MOBILITY_LIBRARY AND NS3_PROPAGATION_LIBRARY)
  message(STATUS "ns-3 found (${NS3_PROPAGATION_LIBRARY}): building rftaxis_bench_ns3")
  add_executable(rftaxis_bench_ns3 ns3_bench.cpp)
  target_include_directories(rftaxis_bench_ns3 SYSTEM PRIVATE ${NS3_INCLUDE_DIR})
  target_link_libraries(rftaxis_bench_ns3 PRIVATE rftaxis::radio benchmark::benchmark
    ${NS3_PROPAGATION_LIBRARY} ${NS3_MOBILITY_LIBRARY} ${NS3_NETWORK_LIBRARY} ${NS3_CORE_LIBRARY})
  rftaxis_warnings(rftaxis_bench_ns3)
else()
  message(STATUS "ns-3 (libns3-dev) not found: rftaxis_bench_ns3 is not built")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/episode.cmake)

# Navigation planner (module world): plan / geodesic / projection / wavefront on a 600 x 400 grid.
add_executable(rftaxis_bench_planner world_planner_bench.cpp)
target_link_libraries(rftaxis_bench_planner PRIVATE rftaxis::world benchmark::benchmark benchmark::benchmark_main)
rftaxis_warnings(rftaxis_bench_planner)

# The node belief (module locate): cost per bin and per posterior at the flat's size.
add_executable(rftaxis_bench_locate locate_bench.cpp)
target_link_libraries(rftaxis_bench_locate PRIVATE rftaxis::locate benchmark::benchmark benchmark::benchmark_main)
rftaxis_warnings(rftaxis_bench_locate)
