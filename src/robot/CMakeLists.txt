# module robot: the RssiSource and Drive interfaces, the simulator, and the hardware-facing
# implementations (a capture-fed RssiSource, a scripted Drive). Depends on core, radio and io.
rftaxis_module(robot
  SOURCES
    simulated_robot.cpp
    scripted_drive.cpp
    navigating_drive.cpp
    capture_source.cpp
  DEPS core world radio io)
