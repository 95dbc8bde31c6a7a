rftaxis_test(radio_test
  SOURCES path_loss_test.cpp walls_test.cpp shadowing_test.cpp fading_test.cpp measurement_test.cpp channel_test.cpp kriging_test.cpp antenna_test.cpp
  LIBS rftaxis::radio)
