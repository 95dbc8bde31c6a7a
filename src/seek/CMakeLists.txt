rftaxis_module(seek SOURCES objective.cpp episode.cpp continuous.cpp peak_fit.cpp search.cpp DEPS core world radio robot optim locate)
