rftaxis_test(robot_test SOURCES simulated_robot_test.cpp navigating_drive_test.cpp LIBS rftaxis::robot)
# Capture replay: CaptureRssiSource + ScriptedDrive, and a real capture from ../shared
# (RFTAXIS_SHARED_DIR) through seek::run_episode.
rftaxis_test(capture_replay_test SOURCES capture_replay_test.cpp LIBS rftaxis::seek rftaxis::robot)
