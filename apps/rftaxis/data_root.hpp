#pragma once
// Where `rftaxis bench` and `rftaxis paper` find their scenario files (bench/scenarios/*.yaml,
// tests/data/scenarios/multipath_room.yaml) when no --suite / --root is given, whatever the
// working directory. Candidates, in order:
//   1. <directory of the executable>/<RFTAXIS_DATA_FROM_BIN>: the installed copy
//      (`cmake --install` puts them in <prefix>/share/rftaxis, beside <prefix>/bin);
//   2. RFTAXIS_SOURCE_DIR: the source tree this binary was built from (a build-tree binary);
//   3. the working directory (the old behaviour: run from the repository root).
#include <filesystem>
#include <vector>

namespace rftaxis::cli {

/// The candidate roots above, in order (those that could be determined).
std::vector<std::filesystem::path> data_root_candidates();

/// The first candidate root under which `relative` exists. Throws ConfigError naming `option`
/// and every place searched when none has it.
std::filesystem::path find_data_root(const std::filesystem::path& relative, const char* option);

}  // namespace rftaxis::cli
