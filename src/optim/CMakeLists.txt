# module optim: gain schedules, convergence check, gradient estimators, the SA loop, chemotaxis.
# Knows nothing of radios or robots (docs/optim.md).
rftaxis_module(optim
  SOURCES
    leg_means.cpp
    perturbation.cpp
    central_difference.cpp
    linear_fit.cpp
    spsa.cpp
    rdsa.cpp
    estimator.cpp
    gains.cpp
    convergence.cpp
    stochastic_approximation.cpp
    chemotaxis.cpp
    plane_fit.cpp
    sliding_plane_fit.cpp
    test_problems.cpp
  DEPS core)
