#include "rftaxis/seek/peak_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/radio/fast_math.hpp"

namespace rftaxis::seek {

namespace {

struct Sample {
  VecN offset;  // x_j - x0
  double value;
};

// Fixed capacity (p <= 3: at most 5 unknowns c, n, b), so no solve allocates.
constexpr int kMaxUnknowns = 2 + kMaxSpatialDim;
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxUnknowns, kMaxUnknowns>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxUnknowns, 1>;

struct Trial {
  double cost = std::numeric_limits<double>::infinity();
  SmallVector beta;  // c, n, b...
};

// The samples as columns (offsets per axis, values, weights), padded with weight-0 samples at the
// origin to a multiple of four for the lane sums; `log` is the log-distance column's scratch.
struct Columns {
  int p = 0;
  std::size_t padded = 0;
  std::array<std::vector<double>, kMaxSpatialDim> x;  // axes beyond p: zeros
  std::vector<double> value, weight, log;
};

Columns columns_of(const std::vector<Sample>& s, int p) {
  Columns c;
  c.p = p;
  c.padded = (s.size() + 3) / 4 * 4;
  for (auto& axis : c.x) axis.assign(c.padded, 0.0);
  c.value.assign(c.padded, 0.0);
  c.weight.assign(c.padded, 0.0);
  c.log.assign(c.padded, 0.0);
  for (std::size_t j = 0; j < s.size(); ++j) {
    for (int i = 0; i < p; ++i) c.x[static_cast<std::size_t>(i)][j] = s[j].offset[i];
    c.value[j] = s[j].value;
  }
  return c;
}

// L_j = -5 log10(|x_j - q|^2 + s^2), element-wise (vectorised; fast_ln is within 1 ulp of ln).
RFTAXIS_SIMD_CLONES
void log_column(const double* x, const double* y, const double* z, std::size_t n, double qx, double qy, double qz,
                double core2, double* out) {
  constexpr double kMinusFiveOverLn10 = -2.17147240951625913825;  // -5 / ln 10
  for (std::size_t j = 0; j < n; ++j) {
    const double dx = x[j] - qx, dy = y[j] - qy, dz = z[j] - qz;
    out[j] = kMinusFiveOverLn10 * radio::fast_ln(dx * dx + dy * dy + dz * dz + core2);
  }
}

// sum w L^2, sum w L y, sum w L and sum w L x_i in four lanes each (n a multiple of 4).
RFTAXIS_SIMD_CLONES
void log_sums(const double* l, const double* w, const double* v, const double* x, const double* y, const double* z,
              std::size_t n, double* out) {
  radio::Lanes4 ll = {0, 0, 0, 0}, ly = ll, l0 = ll, lx = ll, lyy = ll, lz = ll;
  for (std::size_t b = 0; b < n; b += 4) {
    radio::Lanes4 lb, wb, vb, xb, yb, zb;
    radio::load4(lb, l + b), radio::load4(wb, w + b), radio::load4(vb, v + b);
    radio::load4(xb, x + b), radio::load4(yb, y + b), radio::load4(zb, z + b);
    const radio::Lanes4 wl = wb * lb;
    ll += wl * lb, ly += wl * vb, l0 += wl, lx += wl * xb, lyy += wl * yb, lz += wl * zb;
  }
  out[0] = radio::combine4(ll), out[1] = radio::combine4(ly), out[2] = radio::combine4(l0);
  out[3] = radio::combine4(lx), out[4] = radio::combine4(lyy), out[5] = radio::combine4(lz);
}

// The normal equations of (c, n, b) for fixed weights: every entry but those of the log-distance
// column L_j = -5 log10(|x_j - q|^2 + s^2) is independent of q and s, so they are summed once.
struct Normal {
  Small fixed;      // sum w z z' and, in its last column, sum w z y, z = (1, x - x0)
  double yy = 0.0;  // sum w y^2
};

Normal fixed_part(const std::vector<Sample>& s, const std::vector<double>& w) {
  const int p = static_cast<int>(s.front().offset.size());
  Normal n;
  n.fixed = Small::Zero(p + 1, p + 2);
  SmallVector z(p + 1);
  for (std::size_t j = 0; j < s.size(); ++j) {
    z[0] = 1.0;
    z.tail(p) = s[j].offset;
    for (int a = 0; a <= p; ++a) {
      for (int b = 0; b <= p; ++b) n.fixed(a, b) += w[j] * z[a] * z[b];
      n.fixed(a, p + 1) += w[j] * s[j].value * z[a];
    }
    n.yy += w[j] * s[j].value * s[j].value;
  }
  return n;
}

// Weighted LS for beta = (c, n, b) with q and the core s fixed; cost = sum w r^2.
Trial solve_at(Columns& c, const Normal& fixed, const VecN& q, double core_m) {
  const int p = static_cast<int>(q.size());
  const int m = 2 + p;
  log_column(c.x[0].data(), c.x[1].data(), c.x[2].data(), c.padded, q[0], p > 1 ? q[1] : 0.0, p > 2 ? q[2] : 0.0,
             core_m * core_m, c.log.data());
  double sums[6];
  log_sums(c.log.data(), c.weight.data(), c.value.data(), c.x[0].data(), c.x[1].data(), c.x[2].data(), c.padded, sums);
  const double ll = sums[0], ly = sums[1];
  // Order (c, n, b): rows/cols 0 and 2.. from `fixed`, 1 the log column.
  Small ata(m, m);
  SmallVector aty(m);
  ata(0, 0) = fixed.fixed(0, 0);
  ata(0, 1) = ata(1, 0) = sums[2];
  ata(1, 1) = ll;
  aty[0] = fixed.fixed(0, p + 1);
  aty[1] = ly;
  for (int i = 0; i < p; ++i) {
    ata(0, 2 + i) = ata(2 + i, 0) = fixed.fixed(0, 1 + i);
    ata(1, 2 + i) = ata(2 + i, 1) = sums[3 + i];
    for (int k = 0; k < p; ++k) ata(2 + i, 2 + k) = fixed.fixed(1 + i, 1 + k);
    aty[2 + i] = fixed.fixed(1 + i, p + 1);
  }
  const Eigen::LDLT<Small> ldlt(ata);
  Trial t;
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return t;
  t.beta = ldlt.solve(aty);
  if (!t.beta.allFinite()) return t;
  t.cost = std::max(0.0, fixed.yy - t.beta.dot(aty));  // sum w r^2 at the LS solution
  return t;
}

double residual(const Sample& s, const VecN& q, const SmallVector& beta, double core_m) {
  const int p = static_cast<int>(q.size());
  double model = beta[0] - beta[1] * 5.0 * std::log10((s.offset - q).squaredNorm() + core_m * core_m);
  for (int i = 0; i < p; ++i) model += beta[2 + i] * s.offset[i];
  return s.value - model;
}

// Calls f(q) for every q on the grid {centre + step * i}, |i_k| <= half, with |q| <= limit.
template <class F>
void for_each_grid_point(const VecN& centre, double step, int half, double limit, F&& f) {
  const int p = static_cast<int>(centre.size());
  std::array<int, kMaxSpatialDim> idx{};
  for (int i = 0; i < p; ++i) idx[static_cast<std::size_t>(i)] = -half;
  for (;;) {
    VecN q = centre;
    for (int i = 0; i < p; ++i) q[i] += step * idx[static_cast<std::size_t>(i)];
    if (q.norm() <= limit + 1e-12) f(q);
    int i = 0;
    while (i < p && ++idx[static_cast<std::size_t>(i)] > half) idx[static_cast<std::size_t>(i++)] = -half;
    if (i == p) break;
  }
}

// Best q on the grid {centre + step * i}, |i_k| <= half, |q| <= limit, for core s.
VecN search(Columns& c, const Normal& fixed, const VecN& centre, double step, int half, double limit, double core_m,
            Trial& best, VecN best_q) {
  for_each_grid_point(centre, step, half, limit, [&](const VecN& q) {
    const Trial t = solve_at(c, fixed, q, core_m);
    if (t.cost < best.cost) best = t, best_q = q;
  });
  return best_q;
}

// The grid {centre + step * i}, |i_k| <= half, re-centred on its best point until that point is
// interior (a pattern search: it ends in a local minimum of the cost over the step-spaced grid
// around `centre`), within |q| <= limit, for core s. At most 8 re-centrings.
VecN local_search(Columns& c, const Normal& fixed, VecN centre, double step, int half, double limit, double core_m,
                  Trial& best) {
  const int p = static_cast<int>(centre.size());
  for (int round = 0; round < 8; ++round) {
    const Trial before = best;
    const VecN q = search(c, fixed, centre, step, half, limit, core_m, best, centre);
    bool edge = false;
    for (int i = 0; i < p; ++i) edge = edge || std::abs(q[i] - centre[i]) > (half - 0.5) * step;
    if (!edge || !(best.cost < before.cost)) return q;
    centre = q;
  }
  return centre;
}

// The best (q, core) on the 0.25 m grid over the whole search ball, every core radius profiled.
void coarse_search(Columns& c, const Normal& fixed, const PeakFitOptions& o, VecN& q, double& core, Trial& best) {
  const double coarse = 0.25;
  const int half = static_cast<int>(std::ceil(o.search_radius_m / coarse));
  for (const double s : o.core_radii_m) {
    const double before = best.cost;
    q = search(c, fixed, VecN::Zero(static_cast<int>(q.size())), coarse, half, o.search_radius_m, s, best, q);
    if (best.cost < before) core = s;
  }
}

// The default search's coarse stage: every (q, core) of the 0.25 m grid is scored on at most
// kCoarseSamples of the samples (evenly thinned), the kShortlist best are scored again on all of
// them (`c`, `fixed`), and the best of those is the start of the refinement.
constexpr std::size_t kCoarseSamples = 500;
constexpr std::size_t kShortlist = 4;

void shortlist_search(const std::vector<Sample>& near, Columns& c, const Normal& fixed, const PeakFitOptions& o,
                      VecN& q, double& core, Trial& best) {
  const int p = static_cast<int>(q.size());
  const std::size_t stride = (near.size() + kCoarseSamples - 1) / kCoarseSamples;
  std::vector<Sample> few;
  for (std::size_t j = 0; j < near.size(); j += stride) few.push_back(near[j]);
  Columns thin = columns_of(few, p);
  std::fill(thin.weight.begin(), thin.weight.begin() + static_cast<std::ptrdiff_t>(few.size()), 1.0);
  const Normal thin_fixed = fixed_part(few, std::vector<double>(few.size(), 1.0));
  struct Candidate {
    double cost;
    VecN q;
    double core;
  };
  std::vector<Candidate> shortlist;  // ascending cost, at most kShortlist
  const double coarse = 0.25;
  const int half = static_cast<int>(std::ceil(o.search_radius_m / coarse));
  for (const double s : o.core_radii_m) {
    for_each_grid_point(VecN::Zero(p), coarse, half, o.search_radius_m, [&](const VecN& at) {
      const double cost = solve_at(thin, thin_fixed, at, s).cost;
      if (!std::isfinite(cost) || (shortlist.size() == kShortlist && !(cost < shortlist.back().cost))) return;
      if (shortlist.size() == kShortlist) shortlist.pop_back();
      const auto pos = std::find_if(shortlist.begin(), shortlist.end(), [&](const Candidate& k) { return cost < k.cost; });
      shortlist.insert(pos, Candidate{cost, at, s});
    });
  }
  for (const auto& k : shortlist) {
    const Trial t = solve_at(c, fixed, k.q, k.core);
    if (t.cost < best.cost) best = t, q = k.q, core = k.core;
  }
}

}  // namespace

std::optional<PeakFit> fit_log_distance_peak(std::span<const optim::PlaneSample> samples, const VecN& x0,
                                             const PeakFitOptions& o) {
  if (!(o.radius_m > 0.0 && o.search_radius_m > 0.0 && o.max_samples > 0) || o.core_radii_m.empty())
    throw Error("fit_log_distance_peak: radii and sample cap must be > 0, and a core radius given");
  for (const double core : o.core_radii_m)
    if (!(core > 0.0 && std::isfinite(core))) throw Error("fit_log_distance_peak: core radii must be > 0");
  const int p = static_cast<int>(x0.size());
  std::vector<Sample> near;
  for (const auto& h : samples) {
    VecN d = h.position - x0;
    if (d.norm() <= o.radius_m && std::isfinite(h.value)) near.push_back({std::move(d), h.value});
  }
  if (near.size() < 20) return std::nullopt;
  if (static_cast<int>(near.size()) > o.max_samples) {  // thin evenly, keeping the path order
    std::vector<Sample> thinned;
    thinned.reserve(o.max_samples);
    for (int i = 0; i < o.max_samples; ++i) thinned.push_back(near[i * near.size() / o.max_samples]);
    near.swap(thinned);
  }
  std::vector<double> w(near.size(), 1.0);
  Columns columns = columns_of(near, p);
  VecN q = VecN::Zero(p);
  Trial best;
  double scale = 0.0, core = o.core_radii_m.front();
  for (int pass = 0; pass <= o.robust_iterations; ++pass) {
    best = Trial{};
    const Normal fixed = fixed_part(near, w);
    std::copy(w.begin(), w.end(), columns.weight.begin());
    if (o.full_search_every_pass) {
      // The reference: 0.25 m over the whole ball for every core radius, then 5 cm and 1 cm
      // around the best with its core, in every pass.
      coarse_search(columns, fixed, o, q, core, best);
      q = search(columns, fixed, q, 0.05, 5, o.search_radius_m, core, best, q);
      q = search(columns, fixed, q, 0.01, 5, o.search_radius_m, core, best, q);
    } else {
      // The first pass shortlists cells and cores on at most kCoarseSamples of the samples (the
      // 0.25 m grid resolves the first harmonic, not the fading) and picks among them on all of
      // them; every pass then refines locally (a reweighting moves the minimum by centimetres).
      if (pass == 0) {
        shortlist_search(near, columns, fixed, o, q, core, best);
        q = local_search(columns, fixed, q, 0.05, 3, o.search_radius_m, core, best);
      }
      q = local_search(columns, fixed, q, 0.01, pass == 0 ? 3 : 2, o.search_radius_m, core, best);
    }
    if (!std::isfinite(best.cost)) return std::nullopt;
    std::vector<double> r(near.size());
    for (std::size_t j = 0; j < near.size(); ++j) r[j] = std::abs(residual(near[j], q, best.beta, core));
    scale = optim::robust_scale(r);
    if (pass == o.robust_iterations || !(scale > 0.0)) break;
    optim::huber_weights(r, o.huber_k * scale, w);
  }
  if (!(best.beta[1] > 0.0)) return std::nullopt;
  if (q.norm() > o.search_radius_m - 0.05) return std::nullopt;  // on the edge: the peak is elsewhere
  PeakFit f;
  f.position = x0 + q;
  f.level_db = best.beta[0];
  f.exponent = best.beta[1];
  f.tilt_db_per_m = best.beta.tail(p);
  f.residual_scale_db = scale;
  f.core_m = core;
  f.samples = static_cast<int>(near.size());
  return f;
}

}  // namespace rftaxis::seek
