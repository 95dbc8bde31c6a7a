// Map YAML (ROS map_server format) -> MapImageOptions, and the whole map file -> OccupancyGrid.
#include "rftaxis/io/map_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "rftaxis/core/error.hpp"

namespace rftaxis::io {
namespace {

constexpr const char* kKeys[] = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"};

class YamlFields {
 public:
  YamlFields(const YAML::Node& root, std::string file) : root_(root), file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& reason) const {
    const int line = node && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw ConfigError(file_, line, key, reason);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const { fail(node(key), key, reason); }

  /// The key's node, or the root's when the key is absent (for its line).
  YAML::Node node(const std::string& key) const { return has(key) ? root_[key] : root_; }
  bool has(const std::string& key) const { return root_[key] && !root_[key].IsNull(); }

  void require(const std::string& key) const {
    if (!has(key)) fail(root_, key, "required key is missing");
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, key, "must be finite, got " + n.Scalar());
    return v;
  }
  double number(const std::string& key, double fallback) const { return has(key) ? number(root_[key], key) : fallback; }

  const std::string& file() const { return file_; }

 private:
  YAML::Node root_;
  std::string file_;
};

std::string text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

YAML::Node load_yaml(const std::filesystem::path& yaml_file) {
  std::ifstream in(yaml_file, std::ios::binary);
  if (!in) throw ConfigError(yaml_file.string(), 0, "<file>", "cannot open map file");
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(yaml_file.string(), e.mark.line >= 0 ? e.mark.line + 1 : 0, "<yaml>", e.msg);
  }
}

}  // namespace

MapYaml read_map_yaml(const std::filesystem::path& yaml_file) {
  const YAML::Node root = load_yaml(yaml_file);
  const std::string file = yaml_file.string();
  if (!root.IsMap())
    throw ConfigError(file, root.Mark().line >= 0 ? root.Mark().line + 1 : 1, "<top>",
                      "expected a mapping of map_server keys (image, resolution, origin, ...)");
  const YamlFields f(root, file);
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      f.fail(entry.first, key,
             "unknown key (map_server keys: image, resolution, origin, negate, occupied_thresh, free_thresh, mode)");
  }

  MapYaml out;
  out.yaml_file = yaml_file;
  MapImageOptions& o = out.options;

  f.require("image");
  const YAML::Node image = root["image"];
  if (!image.IsScalar() || image.Scalar().empty()) f.fail(image, "image", "expected the image's file name");
  out.image_file = yaml_file.parent_path() / image.Scalar();  // an absolute name stays as it is
  out.image_line = image.Mark().line >= 0 ? image.Mark().line + 1 : 0;

  f.require("resolution");
  o.resolution_m = f.number(root["resolution"], "resolution");
  if (o.resolution_m <= 0) f.fail("resolution", "must be > 0, got " + root["resolution"].Scalar());

  f.require("origin");
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3) f.fail(origin, "origin", "expected [x, y, yaw]");
  o.origin_m = Vec2(f.number(origin[0], "origin"), f.number(origin[1], "origin"));
  if (f.number(origin[2], "origin") != 0.0)
    f.fail(origin[2], "origin", "rotated maps are not supported (yaw must be 0, got " + origin[2].Scalar() + ")");

  if (f.has("negate")) {
    const YAML::Node n = root["negate"];
    bool ok = n.IsScalar();
    if (ok) {
      const std::string& v = n.Scalar();
      if (v == "0" || v == "1") {
        o.negate = v == "1";
      } else {
        try {
          o.negate = n.as<bool>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
      }
    }
    if (!ok) f.fail(n, "negate", "expected 0, 1, false or true");
  }

  o.occupied_thresh = f.number("occupied_thresh", o.occupied_thresh);
  if (o.occupied_thresh < 0 || o.occupied_thresh > 1)
    f.fail("occupied_thresh", "must be in [0, 1], got " + root["occupied_thresh"].Scalar());
  o.free_thresh = f.number("free_thresh", o.free_thresh);
  if (o.free_thresh < 0 || o.free_thresh > 1)
    f.fail("free_thresh", "must be in [0, 1], got " + root["free_thresh"].Scalar());
  if (o.free_thresh >= o.occupied_thresh)
    f.fail(f.has("free_thresh") ? "free_thresh" : "occupied_thresh",
           "free_thresh (" + text(o.free_thresh) + ") must be < occupied_thresh (" + text(o.occupied_thresh) + ")");

  if (f.has("mode")) {
    const YAML::Node m = root["mode"];
    const std::string v = m.IsScalar() ? m.Scalar() : "";
    if (v == "trinary") {
      o.mode = MapMode::kTrinary;
    } else if (v == "scale") {
      o.mode = MapMode::kScale;
    } else if (v == "raw") {
      o.mode = MapMode::kRaw;
    } else {
      f.fail(m, "mode", "unknown mode '" + v + "' (expected trinary, scale or raw)");
    }
  }
  o.validate(file);  // nothing left to find; keeps the two checks from drifting apart
  return out;
}

world::OccupancyGrid read_map_file(const std::filesystem::path& yaml_file) {
  const MapYaml map = read_map_yaml(yaml_file);
  std::ifstream in(map.image_file, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(map.image_file, ec))
    throw ConfigError(map.yaml_file.string(), map.image_line, "image",
                      "cannot open image file '" + map.image_file.string() + "'");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw ConfigError(map.image_file.string(), 0, "image", "read error");
  return parse_map_image(bytes, map.options, map.image_file.string());
}

}  // namespace rftaxis::io
