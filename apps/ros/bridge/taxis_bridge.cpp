#include "taxis_bridge.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/io/capture_reader.hpp"
#include "rftaxis/io/mac_address.hpp"
#include "rftaxis/robot/capture_source.hpp"
#include "rftaxis/seek/episode.hpp"
#include "rftaxis/seek/peak_fit.hpp"

namespace rftaxis::ros_bridge {

namespace {

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, 0, "~scenario", "cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// YAML for a flow sequence of node mappings at the origin.
std::string nodes_yaml(const std::vector<std::string>& names) {
  YAML::Emitter e;
  e << YAML::Flow << YAML::BeginSeq;
  for (const auto& n : names)
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << n << YAML::Key << "position" << YAML::Value
      << YAML::Flow << std::vector<double>{0.0, 0.0} << YAML::EndMap;
  e << YAML::EndSeq;
  return e.c_str();
}

// The names the objective refers to, from the YAML (empty when it has none).
std::vector<std::string> objective_names(const YAML::Node& root) {
  std::vector<std::string> out;
  const YAML::Node objective = root["objective"];
  if (!objective || !objective.IsMap()) return out;
  if (const YAML::Node seek = objective["seek"]; seek && seek.IsScalar()) out.push_back(seek.Scalar());
  if (const YAML::Node bridge = objective["bridge"]; bridge && bridge.IsSequence())
    for (const auto& n : bridge)
      if (n.IsScalar()) out.push_back(n.Scalar());
  return out;
}

// The completion of a partial scenario: what the loop does not use, made valid.
std::vector<experiment::Override> completion(const std::string& text, const std::string& file,
                                             const std::vector<std::string>& node_names) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "<yaml>", e.msg);
  }
  if (!root.IsMap()) return {};  // parse_scenario reports it
  std::vector<experiment::Override> fill;
  if (!root["nodes"]) {
    std::vector<std::string> names = node_names.empty() ? objective_names(root) : node_names;
    if (names.empty())
      throw ConfigError(file, 0, "objective",
                        "required when the scenario has no nodes (the loop must know what to seek)");
    fill.push_back({"nodes", nodes_yaml(names)});
  }
  if (!root["world"])
    fill.push_back({"world", "{dimensions: 2, bounds: {min: [-10000, -10000], max: [10000, 10000]}}"});
  return fill;
}

double longest_move(const experiment::Scenario& s) {
  using A = experiment::TaxisSpec::Algorithm;
  const auto& t = s.taxis;
  constexpr double kMargin = 0.5;
  switch (t.algorithm) {
    case A::kChemotaxis:
      return t.chemotaxis.run_length_m + kMargin;
    case A::kContinuous: {
      // Every control step is short (speed x control period); the one long move is the last: from
      // where the run ends to its estimate (seek::ContinuousTaxis::stop_at). Arrived, the estimate
      // is the accepted candidate (or its log-distance fit, within the fit's search radius of it)
      // and the robot is on or inside the ring of radius R = prominence_radius_m around it, or on
      // the orbit; out of budget, it may be up to one escape leg (escape_m) beyond that ring of the
      // candidate it reports. (It was a fixed 5 m + margin, shorter than the 8 m escape leg: issue
      // 26, item 2.)
      const auto& c = t.continuous;
      const double fit_shift = c.fit_peak ? seek::PeakFitOptions{}.search_radius_m : 0.0;
      const double longest = c.escape_m + 4.0 * c.prominence_radius_m / 3.0 + fit_shift + kMargin;
      // Never more than the world's diagonal: no move inside it is longer.
      const double diagonal = (s.world.bounds_max - s.world.bounds_min).head<2>().norm();
      return std::isfinite(diagonal) && diagonal > 0 ? std::min(longest, diagonal + kMargin) : longest;
    }
    default: {
      const double h = t.gains.calibrate ? 2.0 : t.gains.h;  // calibration's largest probe
      return t.max_step_m + 2.0 * std::sqrt(2.0) * h + kMargin;
    }
  }
}

}  // namespace

struct TaxisLoop::Impl {
  experiment::Scenario scenario;
  radio::Channel channel;
  seek::Objective objective;
  seek::EpisodeOptions options;
  TaxisSettings settings;
};

TaxisLoop::TaxisLoop(const std::string& scenario_file, const std::vector<std::string>& node_names) {
  const std::string text = read_text(scenario_file);
  experiment::Scenario s = experiment::parse_scenario(text, scenario_file, completion(text, scenario_file, node_names));
  if (s.world.dimensions != 2)
    throw ConfigError(
        scenario_file, 0, "world.dimensions",
        "rftaxis_ros drives a ground base in the plane: must be 2, got " + std::to_string(s.world.dimensions));
  if (s.robot.platform != experiment::RobotSpec::Platform::kGround)
    throw ConfigError(scenario_file, 0, "robot.platform", "rftaxis_ros drives a ground base: must be ground");
  if (s.taxis.algorithm == experiment::TaxisSpec::Algorithm::kSearch)
    throw ConfigError(scenario_file, 0, "taxis.algorithm",
                      "search is not available on rftaxis_ros yet (it needs the map frame and a belief topic: "
                      "issue 24); run it with rftaxis simulate");
  // The loop needs the wavelength and the node indices; the channel's realisation is never used.
  radio::Channel channel = radio::Channel::realize(s.channel, derive_seed(s.seed, Stream::kChannel));
  seek::Objective objective = experiment::make_objective(s, channel);
  seek::EpisodeOptions options = experiment::episode_options(s, channel);
  TaxisSettings st;
  st.source = scenario_file;
  st.seed = s.seed;
  for (const auto& n : s.channel.nodes) st.node_names.push_back(n.name);
  st.objective_nodes = s.objective.nodes;
  st.algorithm = experiment::to_string(s.taxis.algorithm);
  using A = experiment::TaxisSpec::Algorithm;
  st.goto_style = s.taxis.algorithm == A::kFdsa || s.taxis.algorithm == A::kSpsa || s.taxis.algorithm == A::kRdsa;
  st.speed_mps = s.robot.speed_mps;
  st.packet_rate_hz = s.measurement.packet_rate_hz;
  st.success_radius_m = s.success_radius_m;
  st.max_step_m = s.taxis.max_step_m;
  st.longest_move_m = longest_move(s);
  impl_ = std::make_unique<Impl>(Impl{std::move(s), std::move(channel), objective, options, std::move(st)});
}

TaxisLoop::~TaxisLoop() = default;
TaxisLoop::TaxisLoop(TaxisLoop&&) noexcept = default;
TaxisLoop& TaxisLoop::operator=(TaxisLoop&&) noexcept = default;

const TaxisSettings& TaxisLoop::settings() const { return impl_->settings; }

void TaxisLoop::set_speed_mps(double speed_mps) {
  if (!(speed_mps > 0.0 && std::isfinite(speed_mps))) throw Error("TaxisLoop::set_speed_mps: must be > 0");
  impl_->options.speed_mps = speed_mps;
  impl_->options.continuous.speed_mps = speed_mps;
}

LoopReport TaxisLoop::run(robot::Drive& drive, robot::RssiSource& source, std::uint64_t seed,
                          const LoopObserver& observer) const {
  Rng rng(derive_seed(seed, Stream::kPerturbation));
  seek::EpisodeObserver o;
  o.on_iterate = observer.on_iterate;
  o.on_reading = observer.on_reading;
  const seek::EpisodeSummary s = seek::run_episode(impl_->objective, impl_->options, drive, source, rng, o);
  LoopReport r;
  r.iterations = s.iterations;
  r.holds = s.holds;
  r.packets_used = s.packets_used;
  r.time_s = s.time_s;
  r.estimate = s.estimate;
  r.termination = s.termination;
  r.arrived = s.arrived;
  r.uncertainty_m = s.uncertainty_m;
  return r;
}

std::optional<std::string> canonical_mac(const std::string& text) {
  const auto mac = io::MacAddress::parse(text);
  if (!mac) return std::nullopt;
  return mac->to_string();
}

std::unique_ptr<robot::RssiSource> open_monitor_source(const std::string& interface,
                                                       const std::vector<std::pair<std::string, std::uint32_t>>& macs,
                                                       double epoch_unix_s, std::function<double()> now_s) {
  robot::CaptureSourceOptions o;
  for (const auto& [text, node] : macs) {
    const auto mac = io::MacAddress::parse(text);
    if (!mac) throw ConfigError("rftaxis_ros", 0, "~target_macs", "not a MAC address: '" + text + "'");
    o.nodes[*mac] = node;
  }
  o.time.epoch_s = epoch_unix_s;
  o.time.scale = 1.0;
  o.time.offset_s = 0.0;
  o.steady_at = [now_s = std::move(now_s)](double robot_s) {
    const double ahead_s = robot_s - now_s();
    return std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(ahead_s));
  };
  io::LiveOptions live;
  live.buffer_timeout_ms = 20;  // poll's deadline overrun (docs/robot.md, "Live")
  return std::make_unique<robot::CaptureRssiSource>(io::CaptureReader::open_live(interface, live), std::move(o));
}

}  // namespace rftaxis::ros_bridge
