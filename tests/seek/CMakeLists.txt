rftaxis_test(seek_test SOURCES objective_test.cpp taxis_experiment_test.cpp continuous_test.cpp peak_fit_test.cpp obstacle_taxis_test.cpp LIBS rftaxis::experiment)
rftaxis_test(search_test SOURCES search_test.cpp LIBS rftaxis::experiment)
