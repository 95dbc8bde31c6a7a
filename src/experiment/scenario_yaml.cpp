#include "rftaxis/experiment/scenario_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include "rftaxis/core/error.hpp"
#include "yaml_reader.hpp"

namespace rftaxis::experiment {

std::string effective_scenario_yaml(const std::string& yaml, const std::string& source,
                                    const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "<yaml>", e.msg);
  }
  for (const Override& o : overrides) detail::apply_override(root, o.path, o.value);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace rftaxis::experiment
