rftaxis_test(calibrate_test SOURCES fits_test.cpp coverage_test.cpp flat_test.cpp pattern_test.cpp LIBS rftaxis::calibrate rftaxis::experiment)
