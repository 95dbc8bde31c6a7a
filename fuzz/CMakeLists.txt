# libFuzzer targets (configure with -DRFTAXIS_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++; see
# scripts/fuzz.sh). The parser sources are compiled into each target itself so that they carry
# the fuzzer's coverage instrumentation and the sanitizers; they need no libpcap and no module library.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RFTAXIS_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(_io ${PROJECT_SOURCE_DIR}/src/io)
add_executable(radiotap_fuzz radiotap_fuzz.cpp
  ${_io}/radiotap.cpp ${_io}/ieee80211.cpp ${_io}/mac_address.cpp ${_io}/rssi_frame.cpp)
target_include_directories(radiotap_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(radiotap_fuzz PRIVATE -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(radiotap_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
rftaxis_warnings(radiotap_fuzz)

# map_fuzz: map images (PGM, PNG via libpng) through io::parse_map_image. libpng itself is the
# system's (not instrumented); our decoders, the error type and the grid are compiled in.
add_executable(map_fuzz map_fuzz.cpp
  ${_io}/map_image.cpp ${_io}/map_pgm.cpp ${_io}/map_png.cpp ${PROJECT_SOURCE_DIR}/src/core/error.cpp)
target_include_directories(map_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(map_fuzz PRIVATE Eigen3::Eigen PkgConfig::PNG)
target_compile_options(map_fuzz PRIVATE -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(map_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
rftaxis_warnings(map_fuzz)

# survey_fuzz: tidy survey CSV and node-position CSV through io::parse_survey_csv and
# io::parse_node_positions_csv (the reader and the error type compiled in).
add_executable(survey_fuzz survey_fuzz.cpp ${_io}/survey_csv.cpp ${PROJECT_SOURCE_DIR}/src/core/error.cpp)
target_include_directories(survey_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(survey_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(survey_fuzz PRIVATE -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(survey_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
rftaxis_warnings(survey_fuzz)

# locate_fuzz: a survey CSV as a recorded drive through the node belief (rftaxis locate's path): the
# reader, path order, binning, the belief and its posterior compiled in.
add_executable(locate_fuzz locate_fuzz.cpp ${_io}/survey_csv.cpp ${PROJECT_SOURCE_DIR}/src/calibrate/survey.cpp
  ${PROJECT_SOURCE_DIR}/src/locate/belief.cpp ${PROJECT_SOURCE_DIR}/src/locate/wall_counts.cpp
  ${PROJECT_SOURCE_DIR}/src/radio/walls.cpp ${PROJECT_SOURCE_DIR}/src/world/grid.cpp ${PROJECT_SOURCE_DIR}/src/core/error.cpp)
target_include_directories(locate_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(locate_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(locate_fuzz PRIVATE -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(locate_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
rftaxis_warnings(locate_fuzz)

# Issue 26, item 18: the scenario YAML, the sweep spec and the sweep journal. Their parsers reach
# most of the library (the scenario checks build the floor, the channel and the fields), so these
# link the module libraries, which a fuzz build instruments whole (-fsanitize=fuzzer-no-link and the
# sanitizers on every target: the top-level CMakeLists.txt). yaml-cpp and OpenSSL are the system's.
foreach(_target scenario_fuzz sweep_spec_fuzz sweep_journal_fuzz)
  add_executable(${_target} ${_target}.cpp)
  target_link_libraries(${_target} PRIVATE rftaxis::rftaxis)
  target_compile_options(${_target} PRIVATE -g -O1 -fno-omit-frame-pointer
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer,address,undefined)
  rftaxis_warnings(${_target})
endforeach()
