rftaxis_test(optim_test
  SOURCES
    estimators_test.cpp
    gains_test.cpp
    convergence_test.cpp
    sa_guards_test.cpp
    sa_rate_test.cpp
    chemotaxis_test.cpp
    chemotaxis_bump_test.cpp
    spall_quartic_test.cpp
    plane_fit_test.cpp
    sliding_plane_fit_test.cpp
    tracked_plane_fit_test.cpp
  LIBS rftaxis::optim rftaxis::experiment)
