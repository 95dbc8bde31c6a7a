rftaxis_test(locate_test SOURCES wall_counts_test.cpp exactness_test.cpp recovery_test.cpp LIBS rftaxis::locate)
