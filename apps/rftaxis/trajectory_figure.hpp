#pragma once
// A trajectory over the objective's large-scale field: true path, iterates, the robot's own
// (odometry) belief, the node(s), the optimum and the reported estimate.
#include <filesystem>
#include <vector>

#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/plot/figure.hpp"

namespace rftaxis::cli {

/// Heatmap of the objective (seek: mean dBm of the node; bridge: g) for episode `index`'s world.
plot::Heatmap objective_map(const experiment::Scenario& s, std::uint64_t seed, std::uint64_t index, double resolution_m);
/// Overlays one trace (path, iterates, estimate) onto a map; `label` prefixes the legend.
void add_trace(plot::Heatmap& map, const experiment::Trace& trace, const std::string& label, const std::string& color,
               bool with_odometry);
void render_trajectory(const experiment::Scenario& s, std::uint64_t seed, std::uint64_t index,
                       const experiment::Trace& trace, const experiment::EpisodeResult& result,
                       const std::filesystem::path& image);

/// search: one figure per decision in `dir` (belief_0000.png, ...): the belief it was made on, the
/// true path until then, where the robot was and the goal it chose. Returns the number written.
std::size_t render_belief_frames(const experiment::Scenario& s, const experiment::Trace& trace,
                                 const std::filesystem::path& dir);

}  // namespace rftaxis::cli
