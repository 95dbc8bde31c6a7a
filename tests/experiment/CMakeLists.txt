rftaxis_test(experiment_test SOURCES scenario_test.cpp statistics_test.cpp survey_field_test.cpp sweep_test.cpp LIBS rftaxis::experiment)
# Issue 23: the node belief's credible regions on simulated drives.
rftaxis_test(locate_calibration_test SOURCES locate_calibration_test.cpp LIBS rftaxis::experiment)
# Issue 12: every algorithm on maze-like worlds keeps clear of what blocks the robot.
rftaxis_test(maze_property_test SOURCES maze_property_test.cpp LIBS rftaxis::experiment)
