# io tests. The oracle and library-check tests read ../shared/data/captures (RFTAXIS_SHARED_DIR);
# the hostile-input tests read tests/data/io/corpus.
rftaxis_test(io_test
  SOURCES
    mac_address_test.cpp
    radiotap_test.cpp
    ieee80211_test.cpp
    hostile_input_test.cpp
    oracle_test.cpp
    beacon_test.cpp
    rssi_output_test.cpp
    map_file_test.cpp
    map_image_test.cpp
  LIBS rftaxis::io PkgConfig::PCAP PkgConfig::PNG)
