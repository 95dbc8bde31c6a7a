#include "rftaxis/experiment/summary_json.hpp"

#include <cmath>

namespace rftaxis::experiment {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string algorithm_label(const Scenario& s) {
  std::string a = to_string(s.taxis.algorithm);
  if (s.taxis.algorithm == TaxisSpec::Algorithm::kFdsa) {
    a.push_back('/');
    a.append(to_string(s.taxis.estimator));
  }
  return a;
}

nlohmann::json summary_json(const Scenario& s, std::uint64_t seed, const MonteCarloSummary& m) {
  using nlohmann::json;
  auto mp = [](const Quantiles& q) {
    return json{{"median", finite_or_null(q.median())}, {"p90", finite_or_null(q.quantile(0.9))}};
  };
  auto med = [](const Quantiles& q) { return json{{"median", finite_or_null(q.median())}}; };
  return json{{"scenario", s.source},
              {"algorithm", algorithm_label(s)},
              {"seed", seed},
              {"runs", m.runs},
              {"success_radius_m", s.success_radius_m},
              {"success_rate", m.success_rate()},
              {"final_error_m", mp(m.final_error_m)},
              {"estimate_error_m", mp(m.estimate_error_m)},
              {"path_length_m", med(m.path_length_m)},
              {"geodesic_m", mp(m.geodesic_m)},
              {"contacts", mp(m.contacts)},
              {"wall_crossings", m.wall_crossings},
              {"path_ratio", med(m.path_ratio)},
              {"reach_ratio", mp(m.reach_ratio)},
              {"noticed_reach_ratio", mp(m.noticed_reach_ratio)},
              {"packets", med(m.packets)},
              {"time_s", med(m.time_s)},
              {"estimate_within_half_radius", m.fraction(m.estimates_within_half)},
              {"local_ascent_ceiling", m.fraction(m.ascent_reaches)},
              {"ascent_reach_ratio", mp(m.ascent_reach_ratio)},
              {"arrivals", m.arrivals},
              {"false_arrival_rate",
               m.arrivals ? static_cast<double>(m.false_arrivals) / static_cast<double>(m.arrivals) : 0.0}};
}

}  // namespace rftaxis::experiment
