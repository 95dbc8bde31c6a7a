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
    survey_csv_test.cpp
  LIBS rftaxis::io PkgConfig::PCAP PkgConfig::PNG)
# The shipped flat map is what scripts/make_flat_map.py makes of the shared layout, byte for byte.
find_package(Python3 COMPONENTS Interpreter)
set(_flat_layout ${PROJECT_SOURCE_DIR}/../shared/data/rssi-maps/kolakowski-ble-robot/layout.csv)
if(Python3_Interpreter_FOUND AND EXISTS ${_flat_layout})
  add_test(NAME io.flat_map_reproduces COMMAND sh -c "\"$0\" \"$1\" \"$2\" \"$3\" >/dev/null && cmp \"$3/kolakowski_flat.pgm\" \"$4/kolakowski_flat.pgm\" && cmp \"$3/kolakowski_flat.yaml\" \"$4/kolakowski_flat.yaml\""
           ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_flat_map.py ${_flat_layout}
           ${CMAKE_CURRENT_BINARY_DIR}/flat_map ${PROJECT_SOURCE_DIR}/examples/maps)
endif()
# The shipped flat survey is what scripts/make_flat_survey.py makes of the shared dataset, byte for byte.
set(_flat_dataset ${PROJECT_SOURCE_DIR}/../shared/data/rssi-maps/kolakowski-ble-robot)
if(Python3_Interpreter_FOUND AND EXISTS ${_flat_dataset}/calibration_df.csv)
  add_test(NAME io.flat_survey_reproduces COMMAND sh -c "\"$0\" \"$1\" \"$2\" \"$3\" >/dev/null && for f in survey test anchors; do cmp \"$3/kolakowski_flat_$f.csv\" \"$4/kolakowski_flat_$f.csv\" || exit 1; done"
           ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_flat_survey.py ${_flat_dataset}
           ${CMAKE_CURRENT_BINARY_DIR}/flat_survey ${PROJECT_SOURCE_DIR}/examples/surveys)
endif()
