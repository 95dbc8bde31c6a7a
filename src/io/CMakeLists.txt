# module io: captures (pcap/pcapng via libpcap) -> radiotap + 802.11 -> RssiFrame; UDP beacon.
# Floor-plan maps (ROS map_server YAML + PGM/PNG) -> world::OccupancyGrid. Measured surveys (tidy CSV).
# Depends on core and world. libpcap, libpng and yaml-cpp stay private: no public header includes them.
rftaxis_module(io
  SOURCES
    mac_address.cpp
    radiotap.cpp
    ieee80211.cpp
    rssi_frame.cpp
    capture_reader.cpp
    rssi_summary.cpp
    rssi_writer.cpp
    beacon.cpp
    map_file.cpp
    map_image.cpp
    map_pgm.cpp
    map_png.cpp
    survey_csv.cpp
  DEPS core world
  PRIVATE_LIBS PkgConfig::PCAP PkgConfig::PNG yaml-cpp)
