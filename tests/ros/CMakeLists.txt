# Tests of the ROS 1 adapter (apps/ros): units without a master, and graphs with a real rosmaster
# on a free loopback port (docs/ros.md, "Tests").
include(GoogleTest)
find_package(GTest REQUIRED)
find_program(RFTAXIS_ROSMASTER rosmaster PATHS /usr/bin NO_DEFAULT_PATH)
find_program(RFTAXIS_ROSLAUNCH roslaunch PATHS /usr/bin NO_DEFAULT_PATH)
find_program(RFTAXIS_ROSBAG rosbag PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RFTAXIS_ROSMASTER OR NOT RFTAXIS_ROSLAUNCH OR NOT RFTAXIS_ROSBAG)
  message(FATAL_ERROR "RFTAXIS_ROS tests need rosmaster, roslaunch and rosbag (python3-rosmaster, python3-roslaunch, "
                      "python3-rosbag): run scripts/install-deps.sh, or configure with -DRFTAXIS_ROS=OFF")
endif()

# Under the sanitizers, ROS's own libraries are not instrumented and keep their singletons to the
# end: no leak report for these tests (and the nodes they start).
set(_ros_env "")
if(RFTAXIS_SANITIZE)
  set(_ros_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()

# A C++17 GoogleTest executable over the adapter (ROS headers do not compile as C++20).
function(rftaxis_ros_test name)
  cmake_parse_arguments(T "" "" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE rftaxis_ros_adapter GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_compile_definitions(${name} PRIVATE RFTAXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RFTAXIS_ROS_DEVEL="${RFTAXIS_ROS_DEVEL}" RFTAXIS_ROS_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    RFTAXIS_ROSMASTER="${RFTAXIS_ROSMASTER}" RFTAXIS_ROSLAUNCH="${RFTAXIS_ROSLAUNCH}" RFTAXIS_ROSBAG="${RFTAXIS_ROSBAG}")
  rftaxis_warnings(${name})
  add_dependencies(${name} rftaxis_ros rftaxis_fake_robot)
endfunction()

# Graph tests: rosmaster + roslaunch + the nodes; each test in its own process (and master).
# The end-to-end and fault tests run the graph against a wall-clock limit and simulated time that
# runs faster than it: RUN_SERIAL, so that a CPU-heavy test beside them cannot starve the nodes
# (seen at load average 10: an episode 0.01 s over its limit, a step guard acting once).
rftaxis_ros_test(ros_e2e_test SOURCES ros_e2e_test.cpp ros_graph.cpp)
# ... and compares each episode's arrival with the simulator's (rftaxis simulate on the same file).
target_compile_definitions(ros_e2e_test PRIVATE RFTAXIS_CLI="$<TARGET_FILE:rftaxis_cli>")
add_dependencies(ros_e2e_test rftaxis_cli)
gtest_discover_tests(ros_e2e_test TEST_PREFIX "ros_e2e_test." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 700 FIXTURES_SETUP ros_e2e_bag LABELS ros RUN_SERIAL TRUE ENVIRONMENT "${_ros_env}")

# Units: no master (messages, conversion, parameters, odometry, controller, the loop offline).
rftaxis_ros_test(ros_units_test SOURCES ros_units_test.cpp)
gtest_discover_tests(ros_units_test TEST_PREFIX "ros_units_test." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS ros ENVIRONMENT "${_ros_env}")

# Faults through a relay in the test (each test its own master).
rftaxis_ros_test(ros_fault_test SOURCES ros_fault_test.cpp ros_graph.cpp)
gtest_discover_tests(ros_fault_test TEST_PREFIX "ros_fault_test." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 200 LABELS ros RUN_SERIAL TRUE ENVIRONMENT "${_ros_env}")

# The bag recorded by ros_e2e_test, read back with librosbag (needs that test's fixture).
rftaxis_ros_test(ros_bag_test SOURCES ros_bag_test.cpp)
gtest_discover_tests(ros_bag_test TEST_PREFIX "ros_bag_test." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED ros_e2e_bag LABELS ros ENVIRONMENT "${_ros_env}")

# ~drive: move_base against an action server in the test.
rftaxis_ros_test(ros_move_base_test SOURCES ros_move_base_test.cpp ros_graph.cpp)
gtest_discover_tests(ros_move_base_test TEST_PREFIX "ros_move_base_test." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 200 LABELS ros RUN_SERIAL TRUE ENVIRONMENT "${_ros_env}")

# The launch files parse and set what they should (roslaunch --dump-params; no master needed).
set(_launch_env "ROS_PACKAGE_PATH=${RFTAXIS_ROS_DEVEL}/share;ROS_HOME=${CMAKE_CURRENT_BINARY_DIR};ROS_LOG_DIR=${CMAKE_CURRENT_BINARY_DIR}/log")
add_test(NAME ros.robot_launch_parses
         COMMAND ${RFTAXIS_ROSLAUNCH} --dump-params ${RFTAXIS_ROS_DEVEL}/share/rftaxis_ros/launch/robot.launch
                 scenario:=/lab/taxis.yaml target_macs:=aa:bb:cc:dd:ee:ff drive:=move_base)
set_tests_properties(ros.robot_launch_parses PROPERTIES ENVIRONMENT "${_launch_env}" LABELS ros
  PASS_REGULAR_EXPRESSION "/rftaxis_ros/drive: move_base.*/rftaxis_ros/target_macs: aa:bb:cc:dd:ee:ff")
add_test(NAME ros.robot_launch_needs_its_scenario
         COMMAND ${RFTAXIS_ROSLAUNCH} --dump-params ${RFTAXIS_ROS_DEVEL}/share/rftaxis_ros/launch/robot.launch
                 target_macs:=aa:bb:cc:dd:ee:ff)
# (roslaunch 1.15 exits 0 on a missing arg; it says so instead, in an odd way)
set_tests_properties(ros.robot_launch_needs_its_scenario PROPERTIES ENVIRONMENT "${_launch_env}" LABELS ros
  PASS_REGULAR_EXPRESSION "Unable to load file|is not set" FAIL_REGULAR_EXPRESSION "/rftaxis_ros/scenario")
add_test(NAME ros.fake_robot_launch_parses
         COMMAND ${RFTAXIS_ROSLAUNCH} --dump-params ${RFTAXIS_ROS_DEVEL}/share/rftaxis_ros/launch/fake_robot.launch)
set_tests_properties(ros.fake_robot_launch_parses PROPERTIES ENVIRONMENT "${_launch_env}" LABELS ros
  PASS_REGULAR_EXPRESSION "scenarios/office.yaml.*/use_sim_time: true")

# rftaxis_ros alone: bad parameters, a capture interface that cannot be opened, SIGINT.
rftaxis_ros_test(ros_node_test SOURCES ros_node_test.cpp ros_graph.cpp)
gtest_discover_tests(ros_node_test TEST_PREFIX "ros_node_test." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 LABELS ros ENVIRONMENT "${_ros_env}")
