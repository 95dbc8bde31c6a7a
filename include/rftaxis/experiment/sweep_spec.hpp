#pragma once
// A sweep spec (docs/sweep.md): a base scenario, axes over any scenario key (values or a range;
// several keys zipped into one axis), episodes per point and a master seed. The points are the
// cartesian product of the axes, the first axis varying slowest. A point is the base scenario with
// one `--set key=value` override per axis key (experiment/scenario.hpp's override machinery), so a
// point's episode k is exactly episode k of `simulate --scenario BASE --set ... --seed SEED`.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::experiment {

/// One axis: one key, or several zipped keys that advance together. values[j][i] is the YAML text
/// (flow style) of key i at step j.
struct SweepAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;
  /// Every key's values are numbers (the axis can be a figure's abscissa: its first key).
  bool numeric = false;
};

/// The largest sweep (issue 26), checked before anything is allocated for its points or episodes:
/// each point is loaded once to check it and keeps its scenario and floor while the sweep runs, and
/// each episode takes a journal line (~250 bytes), 8 bytes of index and, at the end, its point's
/// statistics (runs values each). 1e5 points, 1e7 episodes: a journal of ~2.5 GB.
inline constexpr std::uint64_t kMaxSweepPoints = 100'000;
inline constexpr std::uint64_t kMaxSweepEpisodes = 10'000'000;

/// A file a sweep's points read (Scenario::inputs), by its bytes.
struct SweepInput {
  std::filesystem::path file;  ///< absolute
  std::string sha256;          ///< hex SHA-256 of its bytes when the spec was read
};

/// Something a sweep's identity hashes that can change outside its spec (an input file, the base
/// scenario, the build): its name and a value (a SHA-256, a version), so that a refusal to resume
/// can say which one changed.
struct SweepIdentityItem {
  std::string name;
  std::string value;
};

struct SweepSpec {
  std::string file;                      ///< where the spec was read from
  std::string text;                      ///< the spec's bytes (hashed into the provenance)
  std::string base_file;                 ///< base scenario file (absolute or relative to cwd); empty = built-in
  std::string base_text;                 ///< its bytes
  std::vector<Override> base_overrides;  ///< `set:` applied to every point, before the axes
  std::vector<SweepAxis> axes;
  std::uint64_t runs = 0;  ///< episodes per point
  std::uint64_t seed = 1;  ///< master seed (default: the base scenario's)
  /// What `simulate` notes, over the points: each point's Scenario::notes (once), then "KEY is
  /// ignored by taxis.algorithm=ALG" (with "(at N of M points)" when not at all of them). Not part
  /// of the identity.
  std::vector<std::string> notes;
  /// radio.survey's fields, shared by every point that reads the same survey for the same nodes and
  /// world: read and kriged once, not once per point (copies of the spec share it).
  std::shared_ptr<SurveyFieldCache> survey_cache = std::make_shared<SurveyFieldCache>();
  /// Every file any point reads (map YAML and image, survey and node CSVs), each once, in the order
  /// the points first read them, with its hash: part of the identity (issue 26).
  std::vector<SweepInput> inputs;

  std::size_t point_count() const;
  std::uint64_t episode_count() const { return runs * point_count(); }
  /// The axis steps of point p (index per axis), first axis slowest.
  std::vector<std::size_t> point_steps(std::size_t p) const;
  /// Every (key, value) of point p, in axis order.
  std::vector<Override> point_overrides(std::size_t p) const;
  /// The scenario of point p (throws ConfigError).
  Scenario point_scenario(std::size_t p) const;
  /// The keys of every axis, flattened (the tidy output's leading columns).
  std::vector<std::string> columns() const;
  /// A canonical description of what the sweep computes (base scenario bytes, overrides, points,
  /// runs, seed, the bytes of every input file): equal identities produce equal episodes with the
  /// same build; what a resumed output is checked against (the CLI adds the build's version).
  std::string identity() const;
  /// The base scenario and each input by name (absolute path) and SHA-256.
  std::vector<SweepIdentityItem> identity_items() const;
};

/// Reads and validates a spec: strict keys, non-empty axes, no key twice, runs >= 1, at most
/// kMaxSweepPoints points and kMaxSweepEpisodes episodes (before any point is loaded), every point's
/// scenario valid, and no axis key that every point's algorithm ignores (identical points). Throws
/// ConfigError naming the spec file, line and key.
SweepSpec load_sweep_spec(const std::filesystem::path& file);
SweepSpec parse_sweep_spec(const std::string& yaml, const std::string& file);

}  // namespace rftaxis::experiment
