rftaxis_module(experiment SOURCES scenario.cpp scenario_yaml.cpp summary_json.cpp calibration_run.cpp survey_field.cpp field_survey.cpp default_scenario.cpp yaml_reader.cpp statistics.cpp sa_rate.cpp monte_carlo.cpp sweep_spec.cpp sweep.cpp confidence.cpp
  DEPS core world radio io calibrate robot optim seek PUBLIC_LIBS nlohmann_json::nlohmann_json PRIVATE_LIBS yaml-cpp OpenSSL::Crypto)
