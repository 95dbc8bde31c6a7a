#include "bench_flat.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/statistics.hpp"

namespace rftaxis::cli {

Vec2 field_maximum(const experiment::Scenario& s) {
  const auto channel = experiment::episode_channel(s, s.seed, 0);
  const auto node = channel.find_node(s.objective.nodes.front());
  if (!node) throw ConfigError(s.source, 0, "objective.seek", "unknown node");
  const auto plan = experiment::make_floor_plan(s);
  const double step = 0.05;
  Vec2 best = s.world.bounds_min.head<2>();
  double best_dbm = -std::numeric_limits<double>::infinity();
  for (double y = s.world.bounds_min.y(); y <= s.world.bounds_max.y(); y += step)
    for (double x = s.world.bounds_min.x(); x <= s.world.bounds_max.x(); x += step) {
      const Vec3 p(x, y, 0.0);
      if (!plan.free(p)) continue;
      const double v = channel.mean_dbm(*node, p);
      if (v > best_dbm) best_dbm = v, best = p.head<2>();
    }
  return best;
}

std::vector<FlatMaximumRow> run_flat_maximum_suite(const std::vector<std::filesystem::path>& scenarios,
                                                   const QualityOptions& o) {
  std::vector<FlatMaximumRow> rows;
  for (const auto& file : scenarios) {
    Vec2 maximum = Vec2::Zero();
    bool have_maximum = false;
    for (const auto& variant : bench_algorithms()) {
      if (o.on_row) o.on_row(file.stem().string() + " (maximum)", variant.label);
      FlatMaximumRow row;
      row.scenario = file.stem().string();
      row.algorithm = variant.label;
      row.runs = o.runs;
      try {
        const experiment::Scenario s = experiment::load_scenario(file, variant.overrides);
        if (!have_maximum) maximum = field_maximum(s), have_maximum = true;
        const auto node = std::find_if(s.channel.nodes.begin(), s.channel.nodes.end(),
                                       [&](const radio::Node& n) { return n.name == s.objective.nodes.front(); });
        row.maximum = maximum;
        row.maximum_from_node_m = (maximum - node->position.head<2>()).norm();
        const auto floor = experiment::make_floor(s);
        const std::uint64_t seed = o.seed.value_or(s.seed);
        std::vector<double> final_max(o.runs), estimate_max(o.runs);
        std::vector<char> ok_node(o.runs), ok_max(o.runs);
        const int threads = std::max(1, o.threads);
        std::vector<std::thread> pool;
        for (int w = 0; w < threads; ++w)
          pool.emplace_back([&, w] {
            for (std::uint64_t k = static_cast<std::uint64_t>(w); k < o.runs; k += static_cast<std::uint64_t>(threads)) {
              experiment::Trace trace;
              const auto r = experiment::run_scenario_episode(s, seed, k, &trace, floor.get());
              const Vec2 end = trace.moves.back().true_position.head<2>();
              final_max[k] = (end - maximum).norm();
              estimate_max[k] = (trace.estimate_true.head<2>() - maximum).norm();
              ok_node[k] = r.success;
              ok_max[k] = final_max[k] <= s.success_radius_m;
            }
          });
        for (auto& t : pool) t.join();
        experiment::Quantiles fq, eq;
        for (std::uint64_t k = 0; k < o.runs; ++k) {
          fq.add(final_max[k]), eq.add(estimate_max[k]);
          row.success_vs_node += ok_node[k], row.success_vs_maximum += ok_max[k];
        }
        row.success_vs_node /= static_cast<double>(o.runs);
        row.success_vs_maximum /= static_cast<double>(o.runs);
        row.final_error_vs_maximum_median_m = fq.median();
        row.estimate_error_vs_maximum_median_m = eq.median();
      } catch (const ConfigError&) {
        if (!variant.may_be_missing) throw;
        row.available = false;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

void print_flat_maximum_table(std::ostream& out, const std::vector<FlatMaximumRow>& rows) {
  out << "| scenario | algorithm | runs | field maximum [m] | maximum from the anchor [m] | success (anchor) | "
         "success (maximum) | final err. from maximum, median [m] | estimate err. from maximum, median [m] |\n"
         "|---|---|---:|---|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const auto& r : rows) {
    if (!r.available) {
      std::snprintf(line, sizeof line, "| %s | %s | - | n/a | | | | | |\n", r.scenario.c_str(), r.algorithm.c_str());
    } else {
      std::snprintf(line, sizeof line, "| %s | %s | %llu | (%.2f, %.2f) | %.2f | %.2f | %.2f | %.2f | %.2f |\n",
                    r.scenario.c_str(), r.algorithm.c_str(), static_cast<unsigned long long>(r.runs), r.maximum.x(),
                    r.maximum.y(), r.maximum_from_node_m, r.success_vs_node, r.success_vs_maximum,
                    r.final_error_vs_maximum_median_m, r.estimate_error_vs_maximum_median_m);
    }
    out << line;
  }
}

nlohmann::json flat_maximum_json(const std::vector<FlatMaximumRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json j{{"scenario", r.scenario}, {"algorithm", r.algorithm}, {"runs", r.runs}, {"available", r.available}};
    if (r.available) {
      j["field_maximum"] = {r.maximum.x(), r.maximum.y()};
      j["maximum_from_node_m"] = r.maximum_from_node_m;
      j["success_vs_node"] = r.success_vs_node;
      j["success_vs_maximum"] = r.success_vs_maximum;
      j["final_error_vs_maximum_m"] = {{"median", r.final_error_vs_maximum_median_m}};
      j["estimate_error_vs_maximum_m"] = {{"median", r.estimate_error_vs_maximum_median_m}};
    }
    a.push_back(std::move(j));
  }
  return a;
}

}  // namespace rftaxis::cli
