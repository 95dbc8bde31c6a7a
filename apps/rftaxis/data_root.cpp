#include "data_root.hpp"

#include <string>
#include <system_error>

#include "rftaxis/core/error.hpp"

#ifndef RFTAXIS_SOURCE_DIR
#define RFTAXIS_SOURCE_DIR ""
#endif
#ifndef RFTAXIS_DATA_FROM_BIN
#define RFTAXIS_DATA_FROM_BIN "../share/rftaxis"
#endif

namespace rftaxis::cli {

std::vector<std::filesystem::path> data_root_candidates() {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // Linux; skipped elsewhere
  if (!ec && !exe.empty()) out.push_back((exe.parent_path() / RFTAXIS_DATA_FROM_BIN).lexically_normal());
  if (const std::string source = RFTAXIS_SOURCE_DIR; !source.empty()) out.emplace_back(source);
  out.emplace_back(".");
  return out;
}

std::filesystem::path find_data_root(const std::filesystem::path& relative, const char* option) {
  std::string searched;
  for (const auto& root : data_root_candidates()) {
    std::error_code ec;
    if (std::filesystem::exists(root / relative, ec)) return root;
    searched += (searched.empty() ? "" : ", ") + (root / relative).string();
  }
  throw ConfigError("", 0, option, "no " + relative.string() + " found (searched " + searched + "); pass " + option);
}

}  // namespace rftaxis::cli
