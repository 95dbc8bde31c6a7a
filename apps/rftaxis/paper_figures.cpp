#include "paper_figures.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "field_figures.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/optim/gains.hpp"
#include "trajectory_figure.hpp"

namespace rftaxis::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

experiment::Scenario bench_scenario(const FigureOptions& o, const std::string& name,
                                    const std::vector<experiment::Override>& overrides = {}) {
  return experiment::load_scenario(o.root / "bench/scenarios" / name, overrides);
}

void render_both(const plot::Heatmap& map, const FigureOptions& o, const std::string& name) {
  plot::render(map, o.out / (name + ".png"));
  plot::render(map, o.out / (name + ".svg"));
}

// A polyline of segments separated by NaN (gnuplot breaks lines there).
void add_segment(plot::Series& s, const Vec3& a, const Vec3& b) {
  s.x.insert(s.x.end(), {a.x(), b.x(), kNaN});
  s.y.insert(s.y.end(), {a.y(), b.y(), kNaN});
}

// Room for the legend below a map drawn with `set size ratio -1`: the canvas is made tall enough
// for the plot at the map's aspect ratio plus `legend_rows` rows of the key.
void fit_canvas(plot::Heatmap& map, int legend_rows) {
  const double aspect = (map.ny * map.dy) / (map.nx * map.dx);
  map.height_px = static_cast<int>(aspect * (map.width_px - 300) + 200 + 24 * legend_rows);
}

// A white halo under every node's red cross, so that it shows on the red peak of its own field.
void halo_nodes(plot::Heatmap& map) {
  std::vector<plot::Marker> markers;
  for (const auto& m : map.markers) {
    if (m.label.rfind("node ", 0) == 0) markers.push_back({m.position, "", "pt 2 ps 3.3 lw 8 lc rgb 'white'"});
    markers.push_back(m);
  }
  map.markers = std::move(markers);
}

// One run over a map: the full true path (probe legs and steps) thin, the iterates x_k joined and
// thick, the reported estimate of the maximum as a large open circle.
void add_run(plot::Heatmap& map, const experiment::Trace& t, const std::string& label, const std::string& light,
             const std::string& color) {
  plot::Series path{label + " full path (probes and steps)", {}, {}, "lines", "lw 1 lc rgb '" + light + "'"};
  for (const auto& m : t.moves) path.x.push_back(m.true_position.x()), path.y.push_back(m.true_position.y());
  plot::Series iterates{label + " iterates x_k", {}, {}, "linespoints", "lw 2.5 pt 7 ps 0.6 lc rgb '" + color + "'"};
  for (const auto& it : t.iterates)
    iterates.x.push_back(it.true_position.x()), iterates.y.push_back(it.true_position.y());
  map.paths.push_back(path);
  map.paths.push_back(iterates);
  map.markers.push_back({t.estimate_true.head<2>(), label + " estimate of the maximum",
                         "pt 6 ps 3.5 lw 4 lc rgb '" + color + "'"});
}

}  // namespace

Figure fading_figure(const FigureOptions& o) {
  const experiment::Scenario s = bench_scenario(o, "office_ground.yaml");
  const auto channel = experiment::episode_channel(s, s.seed, 0);  // the world of episode 0
  const auto target = static_cast<std::uint32_t>(*channel.find_node(s.objective.nodes.front()));
  const double lambda = channel.wavelength_m();
  // 2 m from the robot's start towards the node, a packet every lambda/20.
  const Vec3 a = s.robot.start;
  const Vec3 b = a + 2.0 * (channel.node(target).position - a).normalized();
  const auto rows = experiment::survey(channel, s.measurement, experiment::line_points(a, b, lambda / 20), {target},
                                       true, experiment::episode_stream_seed(s.seed, 0, Stream::kSensor));
  for (const char* ext : {".png", ".svg"})
    render_line_profile(channel, rows, target, a, 4.0 * lambda, o.out / (std::string("fig1_fading") + ext));
  // Fades (local minima of the true field below its 4-lambda mean by > 10 dB), spacing in lambda.
  std::vector<double> s_m, y;
  for (const auto& r : rows) {
    s_m.push_back((r.position - a).norm());
    y.push_back(r.received_dbm - r.mean_dbm);
  }
  int fades = 0;
  for (std::size_t i = 1; i + 1 < y.size(); ++i)
    if (y[i] < y[i - 1] && y[i] <= y[i + 1] && y[i] < -10) ++fades;
  return {"fig1_fading", "Figure 1 - small-scale fading along a line",
          "Packets (one per lambda/20) measured along 2 m from the robot's start (12, 5) m towards the node in "
          "bench/scenarios/office_ground.yaml (environment seed 21 = the scenario's seed; 24 Rayleigh plane waves at "
          "2.4 GHz, lambda = 12.5 cm; 2 dB noise, 1 dB quantisation, 5 % loss). The true field with fading varies on "
          "the scale of lambda/2 (" +
              fmt("%.0f fades deeper than 10 dB in 2 m = %.1f lambda, i.e. one per %.2f lambda", fades, 2.0 / lambda,
                  fades ? 2.0 / lambda / fades : 0.0) +
              "); the measured RSSI smoothed over 4 lambda follows the large-scale mean (dashed) within a few dB."};
}

Figure fdsa_steps_figure(const FigureOptions& o) {
  const experiment::Scenario s = bench_scenario(o, "paper_fdsa_steps.yaml");
  const int reps = o.quick ? 60 : 300;
  const optim::GainSchedule g{s.taxis.gains.a, s.taxis.gains.A, s.taxis.gains.alpha, s.taxis.gains.h,
                              s.taxis.gains.gamma};
  plot::Heatmap map = objective_map(s, s.seed, 0, o.quick ? 0.1 : 0.05);
  plot::Series path{"true path of repetition 0 (probe moves with motor noise)", {}, {}, "lines",
                    "lw 1 dt 2 lc rgb '#303030'"};
  plot::Series cross0{fmt("commanded probe cross x_0 +- h_0 e_i, h_0 = %.2f m", g.h_k(0)), {}, {}, "linespoints",
                      "lw 3 pt 1 ps 1.5 lc rgb '#000000'"};
  plot::Series cross1{fmt("probe cross x_1 +- h_1 e_i, h_1 = %.2f m", g.h_k(1)), {}, {}, "linespoints",
                      "lw 3 pt 1 ps 1.5 lc rgb '#8c2d04'"};
  plot::Series steps{fmt("steps a_k g_k (a_0 = %.2f, a_1 = %.2f)", g.a_k(0), g.a_k(1)), {}, {}, "linespoints",
                     "lw 4 pt 7 ps 1.2 lc rgb '#ff00ff'"};
  plot::Series cloud1{fmt("x_1 of %.0f repetitions", reps), {}, {}, "points", "pt 7 ps 0.5 lc rgb '#555555'"};
  plot::Series cloud2{fmt("x_2 of %.0f repetitions", reps), {}, {}, "points", "pt 7 ps 0.6 lc rgb '#b30000'"};
  Vec3 sum1 = Vec3::Zero(), sum2 = Vec3::Zero();
  double ss2 = 0;
  std::vector<Vec3> ends;
  for (int r = 0; r < reps; ++r) {
    experiment::Trace t;
    experiment::run_scenario_episode(s, s.seed, static_cast<std::uint64_t>(r), &t);
    if (t.iterates.size() < 3) continue;
    const Vec3 x1 = t.iterates[1].true_position, x2 = t.iterates[2].true_position;
    cloud1.x.push_back(x1.x()), cloud1.y.push_back(x1.y());
    cloud2.x.push_back(x2.x()), cloud2.y.push_back(x2.y());
    sum1 += x1, sum2 += x2;
    ends.push_back(x2);
    if (r != 0) continue;
    for (const auto& m : t.moves) path.x.push_back(m.true_position.x()), path.y.push_back(m.true_position.y());
    for (int k = 0; k < 2; ++k) {
      const Vec3 c = t.iterates[k].true_position;
      plot::Series& cross = k == 0 ? cross0 : cross1;
      for (int i = 0; i < 2; ++i) {
        const Vec3 e = Vec3::Unit(i) * g.h_k(k);
        add_segment(cross, c - e, c + e);
      }
      steps.x.push_back(c.x()), steps.y.push_back(c.y());
    }
    steps.x.push_back(x2.x()), steps.y.push_back(x2.y());
  }
  const Vec3 mean2 = sum2 / static_cast<double>(ends.size());
  for (const auto& e : ends) ss2 += (e - mean2).squaredNorm();
  const double spread = std::sqrt(ss2 / static_cast<double>(ends.size() - 1) / 2.0);
  map.paths = {path, cross0, cross1, steps, cloud1, cloud2};
  map.markers.push_back({s.robot.start.head<2>(), "start x_0", "pt 4 ps 2.5 lw 2 lc rgb '#000000'"});
  map.markers.push_back({mean2.head<2>(), "mean of x_2", "pt 6 ps 2.5 lw 3 lc rgb '#000000'"});
  halo_nodes(map);
  fit_canvas(map, 9);
  map.title = fmt("Two FDSA iterations (central differences, n = %.0f packets per point) from the same start, %.0f "
                  "repetitions",
                  s.taxis.packets_per_probe, reps);
  render_both(map, o, "fig2_fdsa_steps");
  const Vec3 mean1 = sum1 / static_cast<double>(ends.size());
  return {"fig2_fdsa_steps", "Figure 2 - two iterations of FDSA",
          "bench/scenarios/paper_fdsa_steps.yaml (seed 7; path loss 40 + 30 log10 d dB, no shadowing or fading, 2 dB "
          "noise, motor noise 0.05 m/sqrt(m)). From x_0 = (2.5, 2.5) m the robot probes the cross x_k +- h_k e_i "
          "(5 packets at each end), steps by a_k times the central-difference gradient, and repeats once. Repetition "
          "0 is drawn in full; the clouds are x_1 and x_2 of every repetition (episode seeds derive_seed(7, r)). " +
              fmt("Mean x_1 = (%.2f, %.2f) m, mean x_2 = (%.2f, %.2f) m, ", mean1.x(), mean1.y(), mean2.x(),
                  mean2.y()) +
              fmt("per-axis spread of x_2 = %.2f m.", spread)};
}

Figure trajectories_figure(const FigureOptions& o) {
  const experiment::Scenario cd = bench_scenario(o, "office_ground.yaml", {{"taxis.estimator", "central_difference"}});
  const experiment::Scenario lf = bench_scenario(o, "office_ground.yaml", {{"taxis.estimator", "linear_fit"}});
  // The episode shown: the first, scanning from 0, in which the outcome is the typical one of the
  // Monte Carlo comparison (CD misses, LF succeeds); the scanned counts go into the caption.
  const std::uint64_t scan = o.quick ? 6 : 20;
  std::uint64_t episode = 0, cd_ok = 0, lf_ok = 0, scanned = 0;
  bool found = false;
  for (std::uint64_t i = 0; i < scan; ++i) {
    const bool c = experiment::run_scenario_episode(cd, cd.seed, i).success;
    const bool l = experiment::run_scenario_episode(lf, lf.seed, i).success;
    cd_ok += c ? 1 : 0, lf_ok += l ? 1 : 0, ++scanned;
    if (!found && !c && l) episode = i, found = true;
  }
  experiment::Trace tcd, tlf;
  const auto rcd = experiment::run_scenario_episode(cd, cd.seed, episode, &tcd);
  const auto rlf = experiment::run_scenario_episode(lf, lf.seed, episode, &tlf);
  plot::Heatmap map = objective_map(cd, cd.seed, episode, o.quick ? 0.2 : 0.1);
  add_run(map, tcd, "naive CD:", "#ff99ff", "#ff00ff");
  add_run(map, tlf, "linear fit:", "#555555", "#000000");
  map.markers.push_back({cd.robot.start.head<2>(), "start", "pt 9 ps 2.5 lc rgb '#00cc00'"});
  halo_nodes(map);
  fit_canvas(map, 5);
  map.title = fmt("Ground robot, office with walls and multipath, episode %.0f: final error CD %.2f m, LF %.2f m",
                  static_cast<double>(episode), rcd.final_error_m, rlf.final_error_m);
  render_both(map, o, "fig3_trajectories");
  return {"fig3_trajectories", "Figure 3 - complete trajectories: naive central differences vs linear fit",
          "bench/scenarios/office_ground.yaml (seed 21; both runs on the same world and noise streams), FDSA with 100 "
          "iterations, 10 packets per probe, h = 0.75 m, max step 1 m. Background: the large-scale RSSI of the node "
          "(red cross); walls in black. Magenta: naive central differences (4 point probes per iteration); black: the "
          "linear fit over sweeps of 2h. Thin lines are the full true paths, thick lines the iterates, open circles the "
          "reported estimates of the maximum. " +
              fmt("Episode shown: %.0f, the first episode (scanning from 0) in which CD misses and LF succeeds, i.e. "
                  "the typical outcome; over episodes 0-%.0f CD succeeded in %.0f and LF in %.0f ",
                  static_cast<double>(episode), static_cast<double>(scanned - 1), static_cast<double>(cd_ok),
                  static_cast<double>(lf_ok)) +
              "(episode 0, for the record, goes the other way; docs/bench.md has 100 episodes). " +
              fmt("Here: final error CD %.2f m after %.0f m of path, LF %.2f m after %.0f m.", rcd.final_error_m,
                  rcd.path_length_m, rlf.final_error_m, rlf.path_length_m)};
}

Figure bridge_figure(const FigureOptions& o) {
  const std::uint64_t episode = 0;
  const experiment::Scenario s = bench_scenario(o, "bridge_2d.yaml");
  experiment::Trace t;
  const auto r = experiment::run_scenario_episode(s, s.seed, episode, &t);
  const double res = o.quick ? 0.2 : 0.1;
  plot::Heatmap map = objective_map(s, s.seed, episode, res);
  // The line of equal large-scale signal, f1 = f2: marching squares on f1 - f2 over the map's grid.
  const auto channel =
      experiment::episode_channel(s, s.seed, episode);
  const std::size_t a = *channel.find_node(s.objective.nodes[0]), b = *channel.find_node(s.objective.nodes[1]);
  auto at = [&](int ix, int iy) { return Vec3(map.x0 + ix * map.dx, map.y0 + iy * map.dy, 0.0); };
  std::vector<double> diff(static_cast<std::size_t>(map.nx) * map.ny);
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix)
      diff[static_cast<std::size_t>(iy) * map.nx + ix] = channel.mean_dbm(a, at(ix, iy)) - channel.mean_dbm(b, at(ix, iy));
  auto d = [&](int ix, int iy) { return diff[static_cast<std::size_t>(iy) * map.nx + ix]; };
  plot::Series equal{"equal signal f1 = f2 (large-scale field)", {}, {}, "lines", "lw 3 lc rgb '#ffcc00'"};
  for (int iy = 0; iy + 1 < map.ny; ++iy)
    for (int ix = 0; ix + 1 < map.nx; ++ix) {
      const int cx[4] = {ix, ix + 1, ix + 1, ix}, cy[4] = {iy, iy, iy + 1, iy + 1};
      std::vector<Vec3> cut;
      for (int e = 0; e < 4; ++e) {
        const double v0 = d(cx[e], cy[e]), v1 = d(cx[(e + 1) % 4], cy[(e + 1) % 4]);
        if ((v0 < 0) == (v1 < 0)) continue;
        const double u = v0 / (v0 - v1);
        cut.push_back(at(cx[e], cy[e]) + u * (at(cx[(e + 1) % 4], cy[(e + 1) % 4]) - at(cx[e], cy[e])));
      }
      for (std::size_t k = 0; k + 1 < cut.size(); k += 2) add_segment(equal, cut[k], cut[k + 1]);
    }
  map.paths.push_back(equal);
  add_run(map, t, "robot:", "#555555", "#000000");
  map.markers.push_back({t.optimum.head<2>(), "max-sum point on f1 = f2", "pt 4 ps 3 lw 3 lc rgb '#ff00ff'"});
  map.markers.push_back({s.robot.start.head<2>(), "start", "pt 9 ps 2.5 lc rgb '#00cc00'"});
  halo_nodes(map);
  fit_canvas(map, 5);
  map.title = fmt("Bridging two nodes with FDSA (linear fit), episode 0: the relay ends %.2f m from the max-sum point",
                  r.final_error_m);
  render_both(map, o, "fig4_bridge");
  const double fa = channel.mean_dbm(a, t.optimum) - s.measurement.sensitivity_dbm;
  const double fb = channel.mean_dbm(b, t.optimum) - s.measurement.sensitivity_dbm;
  return {"fig4_bridge", "Figure 4 - bridging two nodes",
          "bench/scenarios/bridge_2d.yaml (seed 41, episode 0; walls, 2 dB shadowing, Rayleigh multipath). "
          "Background: the minimised objective g = |f1 - f2| - |f1 + f2| = -2 min(f1, f2) on the large-scale field "
          "(f in dB above the -95 dBm sensitivity). Gold: the line of equal signal f1 = f2 (marching squares "
          "on the same field). Black: the robot's iterates (thick) and full path (thin). Magenta square: the max-sum point on it, " +
              fmt("where f1 = %.1f dB and f2 = %.1f dB; ", fa, fb) +
              fmt("the robot (FDSA with the linear fit, 100 iterations) ends %.2f m from it after %.0f m of path.",
                  r.final_error_m, r.path_length_m)};
}

}  // namespace rftaxis::cli

namespace rftaxis::cli {

std::vector<Figure> continuous_tradeoff_figures(const FigureOptions& o) {
  // Continuous taxis in the multipath room (tests/data/scenarios/multipath_room.yaml, seed 5):
  // success and reach ratio against the window length W, for three weave amplitudes A.
  const std::vector<double> windows = o.quick ? std::vector<double>{1.5, 6.0} : std::vector<double>{1.5, 3.0, 6.0, 10.0};
  const std::vector<double> amplitudes = {0.1, 0.2, 0.4};
  const std::uint64_t runs = o.quick ? 6 : 40;
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c"};
  plot::XYPlot success{"Continuous taxis, ground robot in the multipath room: success within 1 m (" +
                           std::to_string(runs) + " episodes per point)",
                       "window length W [m]", "success rate [%]", {}, 1200, 600};
  plot::XYPlot reach{"Continuous taxis: median reach ratio (path to first arrival / straight line)",
                     "window length W [m]", "median reach ratio", {}, 1200, 600};
  std::string table;
  for (std::size_t ia = 0; ia < amplitudes.size(); ++ia) {
    const std::string label = fmt("weave amplitude A = %.2f m", amplitudes[ia]);
    plot::Series s{label, {}, {}, "linespoints", std::string("lw 2 pt 7 lc rgb '") + colors[ia] + "'"};
    plot::Series r = s;
    for (double w : windows) {
      const auto scenario = experiment::load_scenario(
          o.root / "tests/data/scenarios/multipath_room.yaml",
          {{"taxis.algorithm", "continuous"}, {"taxis.continuous.window_m", fmt("%g", w)},
           {"taxis.continuous.weave_amplitude_m", fmt("%g", amplitudes[ia])}});
      experiment::MonteCarloOptions mc;
      mc.runs = runs;
      mc.seed = scenario.seed;
      mc.threads = 2;
      const auto m = experiment::run_monte_carlo(scenario, mc);
      s.x.push_back(w), s.y.push_back(100.0 * m.success_rate());
      const double rr = m.reach_ratio.median();
      r.x.push_back(w), r.y.push_back(std::isfinite(rr) ? rr : kNaN);
      table += fmt("W %.1f m, A %.2f m: success %.2f, reach ratio %.2f; ", w, amplitudes[ia], m.success_rate(), rr);
      if (o.progress) o.progress(fmt("continuous trade-off W = %.1f m, A = %.2f m", w, amplitudes[ia]));
    }
    success.series.push_back(s);
    reach.series.push_back(r);
  }
  for (const auto* p : {&success, &reach}) {
    const std::string name = p == &success ? "fig5a_continuous_success" : "fig5b_continuous_reach";
    plot::render(*p, o.out / (name + ".png"));
    plot::render(*p, o.out / (name + ".svg"));
  }
  const std::string where = fmt("tests/data/scenarios/multipath_room.yaml (seed 5: a 14 m room, one node, Rayleigh "
                                "multipath, ground robot 7.8 m away), taxis.algorithm continuous, weave period %g m. ",
                                experiment::ContinuousSpec{}.weave_period_m);
  return {{"fig5a_continuous_success", "Figure 5a - continuous taxis: success against window length and weave",
           where + "Measured: " + table},
          {"fig5b_continuous_reach", "Figure 5b - continuous taxis: reach ratio against window length and weave",
           where + "Same runs as 5a. A longer window averages more of the frozen fading (bias ~ W^-3/2) but reacts "
                   "later; a larger weave makes the lateral slope observable (variance ~ 1/A^2) at the price of path."}};
}

Figure continuous_vs_fdsa_figure(const FigureOptions& o) {
  const experiment::Scenario lf = bench_scenario(o, "office_ground.yaml", {{"taxis.estimator", "linear_fit"}});
  const experiment::Scenario ct = bench_scenario(o, "office_ground.yaml", {{"taxis.algorithm", "continuous"}});
  const std::uint64_t episode = 0;
  experiment::Trace tlf, tct;
  const auto rlf = experiment::run_scenario_episode(lf, lf.seed, episode, &tlf);
  const auto rct = experiment::run_scenario_episode(ct, ct.seed, episode, &tct);
  plot::Heatmap map = objective_map(lf, lf.seed, episode, o.quick ? 0.2 : 0.1);
  add_run(map, tlf, "FDSA linear fit:", "#555555", "#000000");
  plot::Series cpath{"continuous: path", {}, {}, "lines", "lw 2.5 lc rgb '#ff00ff'"};
  for (const auto& m : tct.moves) cpath.x.push_back(m.true_position.x()), cpath.y.push_back(m.true_position.y());
  map.paths.push_back(cpath);
  map.markers.push_back({tct.estimate_true.head<2>(), "continuous: estimate", "pt 6 ps 3.5 lw 4 lc rgb '#ff00ff'"});
  map.markers.push_back({lf.robot.start.head<2>(), "start", "pt 9 ps 2.5 lc rgb '#00cc00'"});
  halo_nodes(map);
  fit_canvas(map, 4);
  map.title = fmt("Office, episode 0: FDSA linear fit %.2f m off after %.0f m; continuous %.2f m off after %.0f m",
                  rlf.final_error_m, rlf.path_length_m, rct.final_error_m, rct.path_length_m);
  render_both(map, o, "fig6_continuous_vs_fdsa");
  return {"fig6_continuous_vs_fdsa", "Figure 6 - continuous taxis beside the paper's FDSA",
          "bench/scenarios/office_ground.yaml (seed 21), episode 0 for both (same world and noise streams). Black: FDSA "
          "with the linear-fit estimator (sweeps of 2h, 100 iterations); magenta: continuous taxis " +
              fmt("(weave %g m / %g m, window %g m), which never stops to probe. ", ct.taxis.continuous.weave_amplitude_m,
                  ct.taxis.continuous.weave_period_m, ct.taxis.continuous.window_m) +
              fmt("FDSA: final error %.2f m, path %.0f m, %.0f s; continuous: final error %.2f m, ", rlf.final_error_m,
                  rlf.path_length_m, rlf.time_s, rct.final_error_m) +
              fmt("path %.0f m, %.0f s.", rct.path_length_m, rct.time_s)};
}

}  // namespace rftaxis::cli
