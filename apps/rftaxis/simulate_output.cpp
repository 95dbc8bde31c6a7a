#include "simulate_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/field_survey.hpp"

namespace rftaxis::cli {

void print_summary_table(std::ostream& out, const experiment::Scenario& s, std::uint64_t seed,
                         const experiment::MonteCarloSummary& m) {
  char line[256];
  out << "scenario " << s.source << ", algorithm " << algorithm_label(s) << ", seed " << seed << ", " << m.runs
      << " runs\n";
  auto row = [&](const char* name, double median, double p90, const char* unit) {
    std::snprintf(line, sizeof line, "  %-22s median %10.3f   p90 %10.3f  %s\n", name, median, p90, unit);
    out << line;
  };
  std::snprintf(line, sizeof line, "  %-22s %.3f  (within %.2f m of the optimum)\n", "success rate", m.success_rate(),
                s.success_radius_m);
  out << line;
  row("final error", m.final_error_m.median(), m.final_error_m.quantile(0.9), "m");
  row("estimate error", m.estimate_error_m.median(), m.estimate_error_m.quantile(0.9), "m");
  std::snprintf(line, sizeof line, "  %-22s %.3f  (estimate within %.2f m)\n", "half-radius success",
                m.fraction(m.estimates_within_half), 0.5 * s.success_radius_m);
  out << line;
  std::snprintf(line, sizeof line, "  %-22s %.3f  (worlds where noise-free steepest ascent from the start reaches it)\n",
                "local-ascent ceiling", m.fraction(m.ascent_reaches));
  out << line;
  row("path length", m.path_length_m.median(), m.path_length_m.quantile(0.9), "m");
  row("geodesic", m.geodesic_m.median(), m.geodesic_m.quantile(0.9), "m (shortest obstacle-free path to within the radius)");
  row("path ratio", m.path_ratio.median(), m.path_ratio.quantile(0.9), "(path / geodesic)");
  row("reach ratio", m.reach_ratio.median(), m.reach_ratio.quantile(0.9), "(path to first arrival / geodesic; inf = never)");
  row("contacts", m.contacts.median(), m.contacts.quantile(0.9), "(moves stopped by an obstacle)");
  std::snprintf(line, sizeof line, "  %-22s %llu  (true path segments crossing a blocking wall: must be 0)\n", "wall crossings",
                static_cast<unsigned long long>(m.wall_crossings));
  out << line;
  row("noticed reach ratio", m.noticed_reach_ratio.median(), m.noticed_reach_ratio.quantile(0.9),
      "(whole path / geodesic when the robot declared it was there and was right; inf = otherwise)");
  row("ascent reach ratio", m.ascent_reach_ratio.median(), m.ascent_reach_ratio.quantile(0.9),
      "(the same for noise-free steepest ascent; inf = trapped)");
  row("packets", m.packets.median(), m.packets.quantile(0.9), "");
  row("time", m.time_s.median(), m.time_s.quantile(0.9), "s");
  if (m.arrivals > 0) {
    std::snprintf(line, sizeof line, "  %-22s %llu of %llu runs; %llu of them more than %.2f m off (false arrivals)\n",
                  "declared arrival", static_cast<unsigned long long>(m.arrivals), static_cast<unsigned long long>(m.runs),
                  static_cast<unsigned long long>(m.false_arrivals), s.success_radius_m);
    out << line;
  }
}

void write_episode_header(std::ostream& out) {
  out << "episode,seed,success,final_error_m,estimate_error_m,path_length_m,path_ratio,reach_ratio,packets,time_s,"
         "iterations,holds,arrived,uncertainty_m,rejected_peaks,ascent_reaches,ascent_reach_ratio,noticed_reach_ratio,noise_sigma_db,sweep_noise_sigma_db,"
         "gain_fallback,geodesic_m,contacts,wall_crossings,termination\n";
}

void write_episode_row(std::ostream& out, const experiment::EpisodeResult& r) {
  char line[512];
  std::snprintf(line, sizeof line, "%llu,%llu,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%ld,%.3f,%d,%d,%d,%.3f,%d,%d,%.6f,%.6f,%.4f,%.4f,%d,%.6f,%ld,%ld,%s\n",
                static_cast<unsigned long long>(r.index), static_cast<unsigned long long>(r.seed), r.success ? 1 : 0,
                r.final_error_m, r.estimate_error_m, r.path_length_m, r.path_ratio(), r.reach_ratio(), r.packets,
                r.time_s, r.iterations, r.holds, r.arrived ? 1 : 0, r.uncertainty_m, r.rejected_peaks, r.ascent_reaches ? 1 : 0,
                r.ascent_reach_ratio(), r.noticed_reach_ratio(), r.noise_sigma_db, r.sweep_noise_sigma_db,
                r.gain_fallback ? 1 : 0, r.geodesic_m,
                r.contacts, r.wall_crossings, r.termination.c_str());
  out << line << std::flush;  // results are written as they go
}

void write_trace_csv(const std::string& file, const experiment::Scenario& s, const experiment::Trace& trace) {
  std::ofstream out(file);
  if (!out) throw Error("cannot write " + file);
  const bool d3 = s.world.dimensions == 3;
  out << "kind,time_s,k,node,rssi_dbm,true_x_m,true_y_m" << (d3 ? ",true_z_m" : "") << ",odom_x_m,odom_y_m"
      << (d3 ? ",odom_z_m" : "") << "\n";
  char buf[64];
  auto v = [&](const Vec3& p) {
    std::string o;
    for (int i = 0; i < (d3 ? 3 : 2); ++i) {
      std::snprintf(buf, sizeof buf, ",%.4f", p[i]);
      o += buf;
    }
    return o;
  };
  const std::string empty3 = d3 ? ",,," : ",,";
  for (const auto& m : trace.moves) out << "move," << m.time_s << ",,,," << v(m.true_position).substr(1) << v(m.odometry) << "\n";
  for (const auto& it : trace.iterates) out << "iterate,," << it.k << ",,," << v(it.true_position).substr(1) << v(it.odometry) << "\n";
  // Samples in full (round-trip) precision: `field --points` at their true positions must give back
  // exactly their readings when noise, rounding and loss are off.
  for (const auto& sm : trace.samples) {
    out << "sample," << experiment::round_trip(sm.time_s) << ",," << s.channel.nodes[sm.node].name << ","
        << experiment::round_trip(sm.rssi_dbm);
    for (int i = 0; i < (d3 ? 3 : 2); ++i) out << "," << experiment::round_trip(sm.true_position[i]);
    out << v(sm.odometry) << "\n";
  }
  out << "optimum,,,,," << v(trace.optimum).substr(1) << empty3 << "\n";
  out << "estimate,,,,," << v(trace.estimate_true).substr(1) << empty3 << "\n";
}

}  // namespace rftaxis::cli
