#include "paper_claims.hpp"

#include "paper_rate_claim.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <type_traits>

#include "bench_quartic.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/statistics.hpp"
#include "rftaxis/optim/run.hpp"
#include "rftaxis/optim/test_problems.hpp"
#include "rftaxis/radio/path_loss.hpp"

namespace rftaxis::cli {
namespace {

// snprintf with every integer promoted to double, so "%.0f" may print a count.
template <class T>
auto printf_arg(T v) {
  if constexpr (std::is_integral_v<T>) return static_cast<double>(v);
  else return v;
}
template <class... Args>
std::string fmt(const char* f, Args... args) {
  char b[256];
  std::snprintf(b, sizeof b, f, printf_arg(args)...);
  return b;
}

// ---- a known field: log-distance path loss around a node at the origin, Gaussian noise ----
// f(x) = P_tx - L0 - 10 gamma log10(|x| / d0); along a ray f(d) = c - (10 gamma / ln 10) ln d, so
// f' = -K/d, f''' = -2K/d^3, f^(5) = -24K/d^5 with K = 10 gamma / ln 10.
struct PathLossField {
  radio::LogDistancePathLoss model{3.0, 1.0, 40.0};
  double tx_power_dbm = 20.0;
  double sigma_db = 2.0;
  double mean(const Eigen::VectorXd& x) const { return tx_power_dbm - model.loss_db(x.norm()); }
  double operator()(const Eigen::VectorXd& x, Rng& rng) const { return mean(x) + sigma_db * rng.normal(); }
  double k() const { return 10.0 * model.exponent / std::numbers::ln10; }
};

// R central-difference estimates at x with half-length h and n packets per point.
std::vector<Eigen::VectorXd> cd_estimates(const PathLossField& f, const Eigen::VectorXd& x, double h, int n, int reps,
                                          std::uint64_t seed) {
  const optim::CentralDifference cd{n};
  Rng rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int r = 0; r < reps; ++r) {
    const optim::ProbePlan plan = cd.plan(static_cast<int>(x.size()), h, rng);
    const auto obs = optim::sample_plan(f, x, plan, rng);
    out.push_back(cd.estimate(plan, obs).gradient);
  }
  return out;
}

Claim variance_claim(const PathLossField& f, int reps) {
  const double h = 0.5, d = 5.0;
  const int n = 5;
  const Eigen::VectorXd x = Eigen::Vector2d(d, 0.0);
  const auto g = cd_estimates(f, x, h, n, reps, 101);
  const double theory = f.sigma_db * f.sigma_db / (2.0 * n * h * h);
  const double se = theory * std::sqrt(2.0 / (reps - 1));
  bool pass = true;
  std::string measured;
  for (int i = 0; i < 2; ++i) {
    std::vector<double> c;
    for (const auto& e : g) c.push_back(e(i));
    const double v = experiment::sample_moments(c).variance;
    pass = pass && std::abs(v - theory) <= 4 * se;
    measured += fmt(i == 0 ? "var g_x = %.3f" : ", var g_y = %.3f", v);
  }
  return {"Central-difference variance sigma^2/(2 n h^2) per component",
          fmt("%.3f (dB/m)^2 (sigma = %.0f dB, n = %.0f", theory, f.sigma_db, n) + fmt(", h = %.1f m)", h),
          measured,
          fmt("4 s.e. of a sample variance, 4 var sqrt(2/(R-1)) = %.3f", 4 * se),
          pass,
          fmt("path loss 40 + 30 log10 d dB, 5 m from the node, R = %.0f estimates, seed 101", reps)};
}

Claim bias_claim(const PathLossField& f) {
  // Noise-free central differences along the ray at d = 3 m, through the estimator itself.
  const double d = 3.0, k = f.k();
  PathLossField exact = f;
  exact.sigma_db = 0.0;
  const double f1 = -k / d, f3 = -2 * k / std::pow(d, 3), f5 = -24 * k / std::pow(d, 5);
  bool pass = true;
  std::string measured, theory;
  double previous_bias = 0;
  const double hs[] = {0.5, 0.25};
  double ratio = 0;
  double worst_tol = 0;
  for (double h : hs) {
    const auto g = cd_estimates(exact, Eigen::Vector2d(d, 0.0), h, 1, 1, 1);
    const double bias = g[0](0) - f1;
    const double predicted = h * h * f3 / 6.0;
    const double tol = 2.0 * std::abs(std::pow(h, 4) * f5 / 120.0);  // twice the next Taylor term
    worst_tol = std::max(worst_tol, tol);
    pass = pass && std::abs(bias - predicted) <= tol;
    measured += fmt("%sh = %.2f m: %.4f dB/m", measured.empty() ? "" : "; ", h, bias);
    theory += fmt("%sh = %.2f m: %.4f", theory.empty() ? "" : "; ", h, predicted);
    if (previous_bias != 0) ratio = previous_bias / bias;
    previous_bias = bias;
  }
  pass = pass && std::abs(ratio - 4.0) < 0.1;
  return {"Bias h^2 f'''/6 of central differences on f = -10 gamma log10 d (f''' = -20 gamma/(ln10 d^3))",
          theory + fmt(" dB/m; bias(h)/bias(h/2) = 4 (f''' = %.3f dB/m^3)", f3),
          measured + fmt("; ratio %.3f", ratio),
          fmt("next Taylor term x2: |h^4 f^(5)/60| <= %.4f dB/m; ratio within 0.1 of 4", worst_tol),
          pass,
          "gamma = 3, d = 3 m from the node, noise-free samples"};
}

Claim snr_claim(const PathLossField& f, int reps) {
  // SNR of the probe difference D = ybar+ - ybar-: E D / sd D = 2 h |f'| / (sigma sqrt(2/n)).
  const double d = 5.0, f1 = std::abs(f.k() / d);
  const int n = 5;
  bool pass = true;
  std::string measured, theory, tol_text;
  for (double h : {0.1, 0.5}) {
    const auto g = cd_estimates(f, Eigen::Vector2d(d, 0.0), h, n, reps, 202);
    std::vector<double> diff;
    for (const auto& e : g) diff.push_back(-2 * h * e(0));  // the field falls along +x
    const experiment::SampleMoments m = experiment::sample_moments(diff);
    const double snr = m.mean / std::sqrt(m.variance);
    const double predicted = h * f1 * std::sqrt(2.0 * n) / f.sigma_db;
    const double se = std::sqrt((1 + snr * snr / 2) / reps);
    // 2 h f' is the first term of f(d-h) - f(d+h); the exact difference differs by O(h^3).
    Eigen::VectorXd a = Eigen::Vector2d(d - h, 0), b = Eigen::Vector2d(d + h, 0);
    const double taylor = std::abs((f.mean(a) - f.mean(b)) - 2 * h * f1) / (f.sigma_db * std::sqrt(2.0 / n));
    pass = pass && std::abs(snr - predicted) <= 4 * se + taylor;
    measured += fmt("%sh = %.1f m: %.3f", measured.empty() ? "" : "; ", h, snr);
    theory += fmt("%sh = %.1f m: %.3f", theory.empty() ? "" : "; ", h, predicted);
    tol_text += fmt("%s+-%.3f", tol_text.empty() ? "" : ", ", 4 * se + taylor);
  }
  return {"SNR of a probe difference ~ h |f'| / sigma: h |f'| sqrt(2n) / sigma", theory, measured,
          "4 s.e. of the SNR estimate + the O(h^3) Taylor remainder: " + tol_text, pass,
          fmt("same field, |f'| = %.2f dB/m at 5 m, n = 5, R = %.0f, seed 202", f1, reps)};
}

// Student's t quantile with nu degrees of freedom at the probability Phi(z) of the standard
// normal quantile z: the Cornish-Fisher expansion of Abramowitz & Stegun 26.7.5 to 1/nu^3
// (error < 0.01 for z = 3, nu >= 9).
double student_t_quantile(double z, int nu) {
  const double n = nu, z2 = z * z;
  return z + z * (z2 + 1) / (4 * n) + z * ((5 * z2 + 16) * z2 + 3) / (96 * n * n) +
         z * (((3 * z2 + 19) * z2 + 17) * z2 - 15) / (384 * n * n * n);
}

// ---- Monte Carlo claims on scenarios ----
experiment::MonteCarloSummary monte_carlo(const experiment::Scenario& s, std::uint64_t runs, int threads) {
  experiment::MonteCarloOptions o;
  o.runs = runs;
  o.seed = s.seed;
  o.threads = threads;
  return experiment::run_monte_carlo(s, o);
}

}  // namespace

std::vector<Claim> compute_claims(const ClaimsOptions& o) {
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  const int reps = o.quick ? 1000 : 8000;
  const PathLossField field;
  std::vector<Claim> claims;
  say("estimator variance");
  claims.push_back(variance_claim(field, reps));
  say("estimator bias");
  claims.push_back(bias_claim(field));
  say("probe SNR");
  claims.push_back(snr_claim(field, reps));
  say("convergence rates");
  const int runs = o.quick ? 100 : 400, iterations = o.quick ? 1000 : 2000;
  claims.push_back(rate_claim({1.0, 1.0 / 6.0, 1.0, 0.0, runs, iterations}));
  claims.push_back(rate_claim({0.602, 0.101, 2.0, 10.0, runs, iterations}));
  claims.push_back(rate_claim({0.9, 0.15, 2.0, 10.0, runs, iterations}));

  const auto room_file = o.root / "tests/data/scenarios/multipath_room.yaml";
  auto room = [&](const std::vector<experiment::Override>& ov) { return experiment::load_scenario(room_file, ov); };
  const std::uint64_t mc = o.quick ? 48 : 100;
  say("ground: naive central differences vs linear fit");
  const auto ground_cd = monte_carlo(room({{"taxis.estimator", "central_difference"}}), mc, o.threads);
  const auto ground_lf = monte_carlo(room({{"taxis.estimator", "linear_fit"}}), mc, o.threads);
  {
    const double diff = ground_lf.success_rate() - ground_cd.success_rate(), se = experiment::success_rate_se_difference(ground_lf, ground_cd);
    claims.push_back({"Ground robot in multipath: naive central differences fail, the linear fit over a sweep works",
                      "fading is a fixed bias at each probe point; a sweep of 2h >> lambda averages it: "
                      "success(LF) > success(CD) (paper: ~0.85 vs ~0.5)",
                      fmt("success CD %.2f, LF %.2f (median final error %.2f m", ground_cd.success_rate(),
                          ground_lf.success_rate(), ground_cd.final_error_m.median()) +
                          fmt(" vs %.2f m)", ground_lf.final_error_m.median()),
                      fmt("LF - CD = %.2f > 3 s.e. of the difference = %.2f", diff, 3 * se), diff > 3 * se,
                      fmt("tests/data/scenarios/multipath_room.yaml, seed 5, %.0f episodes each", double(mc))});
  }
  say("flying: hover jitter");
  const std::vector<experiment::Override> fly = {{"taxis.estimator", "central_difference"},
                                                 {"robot.platform", "flying"},
                                                 {"robot.hover_jitter_m", "0.2"}};
  const auto flying_cd = monte_carlo(room(fly), mc, o.threads);
  {
    const double diff = flying_cd.success_rate() - ground_cd.success_rate(), se = experiment::success_rate_se_difference(flying_cd, ground_cd);
    const double se_p = std::sqrt(std::max(flying_cd.success_rate() * (1 - flying_cd.success_rate()), 0.01) /
                                  static_cast<double>(mc));
    const bool pass = diff > 3 * se && flying_cd.success_rate() >= 0.9 - 3 * se_p;
    claims.push_back({"Flying robot: hover jitter (0.2 m > lambda = 0.125 m) turns fading into noise; naive CD works",
                      "n packets average the jittered fading: success(CD, flying) ~ 1.0 > success(CD, ground)",
                      fmt("success flying CD %.2f vs ground CD %.2f (median final error %.2f m)",
                          flying_cd.success_rate(), ground_cd.success_rate(), flying_cd.final_error_m.median()),
                      fmt("flying - ground = %.2f > 3 s.e. = %.2f, and flying >= 0.9 - 3 s.e. (%.2f)", diff, 3 * se,
                          0.9 - 3 * se_p),
                      pass,
                      fmt("multipath_room.yaml + robot.platform=flying, hover_jitter_m=0.2; %.0f episodes", double(mc))});
  }
  say("bridging end point");
  {
    experiment::Scenario s =
        room({{"radio.fading.model", "none"}, {"taxis.estimator", "linear_fit"}, {"taxis.iterations", "80"}});
    s.channel.nodes = {{"a", Vec3(2, 7, 0), 20.0}, {"b", Vec3(12, 7, 0), 20.0}};
    s.robot.start = Vec3(6, 2, 0);
    s.objective = {experiment::ObjectiveSpec::Kind::kBridge, {"a", "b"}};
    experiment::Trace trace;
    experiment::run_scenario_episode(s, s.seed, 0, &trace);
    const Vec3 midpoint(7, 7, 0);
    const double optimum_off = (trace.optimum - midpoint).norm();
    const auto m = monte_carlo(s, o.quick ? 16 : 40, o.threads);
    const bool pass = optimum_off < 0.1 && m.final_error_m.median() < 0.5 * s.success_radius_m;
    claims.push_back(
        {"Bridging two equal nodes: the robot ends at the equal-signal, max-sum point",
         "equal nodes, no walls, no shadowing: the midpoint (7, 7) m",
         fmt("numerical optimum %.2f m from the midpoint; median final error %.2f m, success %.2f", optimum_off,
             m.final_error_m.median(), m.success_rate()),
         "optimum within 0.1 m (grid 0.1 m); median final error < half the success radius (0.5 m)", pass,
         fmt("multipath_room.yaml, fading none, nodes (2,7) and (12,7), start (6,2), LF, %.0f episodes",
             double(m.runs))});
  }
  say("skewed quartic: SPSA vs FDSA");
  {
    // Spall (1992, sec. 4): with the same gains, SPSA and FDSA reach the same asymptotic MSE in the
    // same number of iterations, and FDSA spends 2p measurements per iteration to SPSA's 2: the
    // ratio of measurements at equal loss tends to p. That is the whole of the theory's value; the
    // tolerance is the sampling error of the measured ratio R = N_F(L_S) / N_S, where L_S is SPSA's
    // mean loss at N_S = 2000 and N_F(L) the FDSA budget at which FDSA's mean loss curve reaches L
    // (log-log interpolation between two curve points where the curve falls like N^-b, b local).
    // Delta method: ln R moves by 1/b times the relative error of L_S and of the curve there, so
    //   se(ln R) = sqrt((se_S / L_S)^2 + (se_F / L_F)^2) / b,
    // with se_F / L_F the larger relative s.e. of the two bracketing curve points (they share
    // seeds, so the interpolated point's error is no larger). The standard errors are themselves
    // estimated from n runs of a heavy-tailed loss, so the interval uses Student's t with n - 1
    // degrees of freedom at the 3-sigma level (two-sided 0.27 %): t = 3.35 for n = 25, 3.16 for
    // n = 50 (Abramowitz & Stegun 26.7.5). PASS when p lies in R exp(+-t se(ln R)).
    // Seeds 1..10 and 1998, 50 runs: R = 5.6 .. 12.2 (geometric mean 8.1: at 2000 measurements the
    // ratio is still below its limit p), |ln(R/p)| / se <= 2.9; 25 runs (--quick): <= 1.9; 10 runs:
    // <= 3.3.
    QuarticOptions q;
    q.runs = o.quick ? 25 : 50;
    q.budgets = {2000};
    q.fdsa_curve = {1000, 2000, 5000, 10000, 20000, 50000, 100000};
    const auto r = run_quartic_comparison(q);
    const auto& e = r.equivalence.front();
    const QuarticCell* spsa = r.find("spsa", e.spsa_measurements);
    const double p = r.p;
    double se_ln = std::numeric_limits<double>::infinity();
    if (e.fdsa_measurements) {
      for (std::size_t i = 0; i + 1 < r.fdsa_curve.size(); ++i) {
        const QuarticCell &a = r.fdsa_curve[i], &b = r.fdsa_curve[i + 1];
        if (a.mean >= e.spsa_loss && b.mean <= e.spsa_loss) {
          const double local_b = std::log(a.mean / b.mean) / std::log(double(b.measurements) / a.measurements);
          const double rel_f = std::max(a.se / a.mean, b.se / b.mean), rel_s = spsa->se / spsa->mean;
          se_ln = std::sqrt(rel_s * rel_s + rel_f * rel_f) / local_b;
          break;
        }
      }
    }
    const double ratio = e.fdsa_measurements ? e.ratio() : std::numeric_limits<double>::infinity();
    const double t = student_t_quantile(3.0, q.runs - 1);
    const double lo = ratio * std::exp(-t * se_ln), hi = ratio * std::exp(t * se_ln);
    const bool pass = std::isfinite(se_ln) && std::abs(std::log(ratio / p)) <= t * se_ln;
    claims.push_back({"SPSA needs about p times fewer loss measurements than FDSA (Spall 1992), skewed quartic p = 10",
                      "measurement ratio FDSA/SPSA at equal mean loss -> p = 10 (asymptotic, same gains)",
                      fmt("SPSA at 2000: L/L0 = %.4f +- %.4f; FDSA needs %.0f measurements for it: ratio %.1f", e.spsa_loss,
                          spsa->se, e.fdsa_measurements.value_or(-1), ratio),
                      fmt("p within R exp(+-t se(ln R)), delta method, se(ln R) = %.3f, t(3 sigma, %.0f dof) = ", se_ln,
                          q.runs - 1) + fmt("%.2f: [%.1f, %.1f]", t, lo, hi),
                      pass,
                      fmt("a = 0.2, A = 10%% of iterations, alpha = 0.602, h = 0.2, gamma = 0.101; %.0f runs, seed 1998",
                          q.runs)});
  }
  return claims;
}

namespace {
std::string cell(const std::string& s) {  // a Markdown table cell: escape the column separator
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}
}  // namespace

void write_claims_markdown(std::ostream& out, const std::vector<Claim>& claims) {
  out << "| # | claim | theory | simulation | tolerance | result | setup |\n|---|---|---|---|---|---|---|\n";
  int passed = 0, i = 0;
  for (const auto& c : claims) {
    passed += c.pass ? 1 : 0;
    out << "| " << ++i << " | " << cell(c.claim) << " | " << cell(c.theory) << " | " << cell(c.simulation) << " | "
        << cell(c.tolerance) << " | **" << (c.pass ? "PASS" : "FAIL") << "** | " << cell(c.setup) << " |\n";
  }
  out << "\n" << passed << " of " << claims.size() << " claims pass.\n";
}

}  // namespace rftaxis::cli
