# module calibrate: fit the radio model to a measured survey (log-distance law per node and pooled,
# semivariogram with an exponential model and nugget, intervals that respect spatial correlation,
# residual statistics). Eigen's solvers and its unsupported Levenberg-Marquardt; no other library.
rftaxis_module(calibrate
  SOURCES survey.cpp regression.cpp law_fit.cpp semivariogram.cpp intervals.cpp correlated_fit.cpp residual_stats.cpp calibration.cpp radio_block.cpp held_out.cpp maximum.cpp
  DEPS core radio io)
