# Episode throughput and Monte Carlo thread speed-up (bench/episode_bench.cpp; docs/bench.md).
# Included from bench/CMakeLists.txt (which has found Google Benchmark).
add_executable(rftaxis_bench_episode ${CMAKE_CURRENT_SOURCE_DIR}/episode_bench.cpp)
target_link_libraries(rftaxis_bench_episode PRIVATE rftaxis::experiment benchmark::benchmark
                      benchmark::benchmark_main)
target_compile_definitions(rftaxis_bench_episode PRIVATE RFTAXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rftaxis_warnings(rftaxis_bench_episode)

# The measured flat (radio.survey) against its synthetic twin (bench/survey_bench.cpp; docs/calibrate.md).
add_executable(rftaxis_bench_survey ${CMAKE_CURRENT_SOURCE_DIR}/survey_bench.cpp)
target_link_libraries(rftaxis_bench_survey PRIVATE rftaxis::experiment benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(rftaxis_bench_survey PRIVATE RFTAXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rftaxis_warnings(rftaxis_bench_survey)

# A scenario's field over a list of points: the baseline of the Python binding's throughput
# (bench/scenario_field_bench.cpp, bench/python_field_bench.py; docs/python.md).
add_executable(rftaxis_bench_scenario_field ${CMAKE_CURRENT_SOURCE_DIR}/scenario_field_bench.cpp)
target_link_libraries(rftaxis_bench_scenario_field PRIVATE rftaxis::experiment benchmark::benchmark)
rftaxis_warnings(rftaxis_bench_scenario_field)
