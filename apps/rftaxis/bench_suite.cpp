#include "bench_suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "simulate_output.hpp"

namespace rftaxis::cli {

std::vector<AlgorithmVariant> bench_algorithms() {
  auto fdsa = [](const char* estimator) {
    return std::vector<experiment::Override>{{"taxis.algorithm", "fdsa"}, {"taxis.estimator", estimator}};
  };
  return {{"fdsa/central_difference", fdsa("central_difference"), false},
          {"fdsa/linear_fit", fdsa("linear_fit"), false},
          {"fdsa/linear_fit/calibrated",
           {{"taxis.algorithm", "fdsa"}, {"taxis.estimator", "linear_fit"}, {"taxis.gains", "calibrate"}},
           false},
          {"spsa", {{"taxis.algorithm", "spsa"}}, false},
          {"rdsa", {{"taxis.algorithm", "rdsa"}}, false},
          {"chemotaxis", {{"taxis.algorithm", "chemotaxis"}}, false},
          {"continuous", {{"taxis.algorithm", "continuous"}}, true},
          // search: a ground robot seeking one node (a flying or bridge scenario gives its row n/a)
          {"search", {{"taxis.algorithm", "search"}}, true}};
}

std::vector<std::filesystem::path> suite_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml" && e.path().filename().string().rfind("paper_", 0) != 0)
      files.push_back(e.path());
  if (ec || files.empty())
    throw ConfigError(dir.string(), 0, "--suite",
                      "no bench scenarios (*.yaml) here; pass --suite DIR");
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<QualityRow> run_quality_suite(const std::vector<std::filesystem::path>& scenarios,
                                          const QualityOptions& o) {
  std::vector<QualityRow> rows;
  for (const auto& file : scenarios) {
    for (const auto& variant : bench_algorithms()) {
      if (o.on_row) o.on_row(file.stem().string(), variant.label);
      QualityRow row;
      row.scenario = file.stem().string();
      row.algorithm = variant.label;
      row.seed = o.seed.value_or(0);
      row.runs = o.runs;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        // A variant the scenario refuses (search on a bridge) is refused at load: inside the try.
        const experiment::Scenario s = experiment::load_scenario(file, variant.overrides);
        row.seed = o.seed.value_or(s.seed);
        experiment::MonteCarloOptions mc;
        mc.runs = o.runs;
        mc.seed = row.seed;
        mc.threads = o.threads;
        const auto m = experiment::run_monte_carlo(s, mc);
        row.success_rate = m.success_rate();
        row.final_error_median_m = m.final_error_m.median();
        row.final_error_p90_m = m.final_error_m.quantile(0.9);
        row.estimate_error_median_m = m.estimate_error_m.median();
        row.path_ratio_median = m.path_ratio.median();
        row.reach_ratio_median = m.reach_ratio.median();
        row.packets_median = m.packets.median();
        row.time_median_s = m.time_s.median();
        row.half_radius_rate = m.fraction(m.estimates_within_half);
        row.local_ascent_ceiling = m.fraction(m.ascent_reaches);
        row.ascent_reach_ratio_median = m.ascent_reach_ratio.median();
        row.noticed_reach_ratio_median = m.noticed_reach_ratio.median();
        row.arrival_rate = m.fraction(m.arrivals);
        row.geodesic_median_m = m.geodesic_m.median();
        row.contacts_median = m.contacts.median();
        row.contacts_p90 = m.contacts.quantile(0.9);
        row.wall_crossings = m.wall_crossings;
      } catch (const ConfigError& e) {
        if (!variant.may_be_missing) throw;
        row.available = false;
        row.note = e.what();
      }
      row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

void print_quality_table(std::ostream& out, const std::vector<QualityRow>& rows) {
  out << "| scenario | algorithm | runs | success | est. within r/2 | final err. median [m] | final err. p90 [m] | "
         "estimate err. median [m] | geodesic [m] | path ratio | reach ratio | noticed reach ratio | declared | "
         "contacts median / p90 | wall crossings | packets | time [s] | ascent ceiling | ascent reach ratio |\n"
         "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[512];
  auto num = [](double v, const char* fmt) {
    if (std::isinf(v)) return std::string("inf");
    char b[32];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  std::vector<std::string> notes;
  for (const auto& r : rows) {
    if (!r.available) {
      std::snprintf(line, sizeof line, "| %s | %s | - | n/a | | | | | | | | | | | | | | | |\n", r.scenario.c_str(), r.algorithm.c_str());
      out << line;
      if (std::find(notes.begin(), notes.end(), r.algorithm + ": " + r.note) == notes.end())
        notes.push_back(r.algorithm + ": " + r.note);
      continue;
    }
    std::snprintf(line, sizeof line, "| %s | %s | %llu | %.2f | %.2f | %s | %s | %s | %s | %s | %s | %s | %.2f | %.0f / %.0f | %llu | %.0f | %.0f | %.2f | %s |\n",
                  r.scenario.c_str(), r.algorithm.c_str(), static_cast<unsigned long long>(r.runs), r.success_rate,
                  r.half_radius_rate,
                  num(r.final_error_median_m, "%.2f").c_str(), num(r.final_error_p90_m, "%.2f").c_str(),
                  num(r.estimate_error_median_m, "%.2f").c_str(), num(r.geodesic_median_m, "%.1f").c_str(),
                  num(r.path_ratio_median, "%.2f").c_str(),
                  num(r.reach_ratio_median, "%.2f").c_str(), num(r.noticed_reach_ratio_median, "%.2f").c_str(),
                  r.arrival_rate, r.contacts_median, r.contacts_p90, static_cast<unsigned long long>(r.wall_crossings),
                  r.packets_median, r.time_median_s,
                  r.local_ascent_ceiling, num(r.ascent_reach_ratio_median, "%.2f").c_str());
    out << line;
  }
  for (const auto& n : notes) out << "\nnote: " << n << "\n";
}

nlohmann::json quality_json(const std::vector<QualityRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json j{{"scenario", r.scenario}, {"algorithm", r.algorithm}, {"seed", r.seed},
                     {"runs", r.runs},         {"available", r.available}, {"wall_s", r.wall_s}};
    if (!r.available) {
      j["note"] = r.note;
    } else {
      j["success_rate"] = r.success_rate;
      j["final_error_m"] = {{"median", finite_or_null(r.final_error_median_m)},
                            {"p90", finite_or_null(r.final_error_p90_m)}};
      j["estimate_error_m"] = {{"median", finite_or_null(r.estimate_error_median_m)}};
      j["path_ratio"] = {{"median", finite_or_null(r.path_ratio_median)}};
      j["reach_ratio"] = {{"median", finite_or_null(r.reach_ratio_median)}};
      j["noticed_reach_ratio"] = {{"median", finite_or_null(r.noticed_reach_ratio_median)}};
      j["arrival_rate"] = r.arrival_rate;
      j["geodesic_m"] = {{"median", finite_or_null(r.geodesic_median_m)}};
      j["contacts"] = {{"median", r.contacts_median}, {"p90", r.contacts_p90}};
      j["wall_crossings"] = r.wall_crossings;
      j["packets"] = {{"median", r.packets_median}};
      j["time_s"] = {{"median", r.time_median_s}};
      j["estimate_within_half_radius"] = r.half_radius_rate;
      j["local_ascent_ceiling"] = r.local_ascent_ceiling;
      j["ascent_reach_ratio"] = {{"median", finite_or_null(r.ascent_reach_ratio_median)}};
    }
    a.push_back(std::move(j));
  }
  return a;
}

}  // namespace rftaxis::cli
