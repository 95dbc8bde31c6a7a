rftaxis_test(experiment_test SOURCES scenario_test.cpp statistics_test.cpp survey_field_test.cpp LIBS rftaxis::experiment)
