#include "rftaxis/locate/belief.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/simd.hpp"
#include "rftaxis/radio/fast_math.hpp"

namespace rftaxis::locate {
namespace {

constexpr std::size_t kTileCells = 64;
constexpr double kSnapHeightTolerance_m = 1e-9;  // a receiver this close to the antenna plane is in it   // cells
                                                 // folded together (their statistics stay in L1/L2)
constexpr std::size_t kQueueBins = 32;           // bins queued before add() folds them in
constexpr double kTenOverLn10 = 4.34294481903251827651;

[[noreturn]] void fail(const std::string& key, const std::string& reason) {
  throw ConfigError("<locate options>", 0, key, reason);
}

void check_prior(const GaussianPrior& p, const std::string& key) {
  if (!std::isfinite(p.mean)) fail("prior." + key + ".mean", "must be finite");
  if (!(std::isfinite(p.sd) && p.sd > 0.0)) fail("prior." + key + ".sd", "must be finite and > 0");
}

// The statistics of one tile of cells for the queued bins (see the header): element-wise over the
// cells, so the compiler vectorises every loop; no sum crosses cells, so the bits do not depend on the
// vector width.
struct TileInput {
  std::size_t cells;
  const double* x;
  const double* y;
  double bx, by, bz;  // the bin's position
  double rssi;
  const std::uint16_t* half_walls;
  const double* heights;
  std::size_t n_heights;
  double reference_z, log_d0_db, min_d2;
  std::size_t layer;  // stride between height layers
};

struct TileStats {
  double *sw, *sa, *sww, *swa, *saa, *swy, *say;
  double *su, *suu, *suw, *sua, *suy;
};

// The sums of one bin over a tile: per cell (w, a and their products with each other and y) and, for one
// height, the terms of u. Four-lane GNU vectors (GCC does not vectorise these loops by itself); every
// pointer is restrict (the arrays are distinct, and a dozen pointers are more than its run-time alias
// checks cover). Always inlined: each caller's AVX2 clone gets its own AVX2 copy (a call would run SSE2).
[[gnu::always_inline]] inline void add_cell_sums(const TileStats& st, const double* __restrict w_in,
                                                 const double* __restrict a_in, double y, std::size_t n) {
  using simd::Lanes4;
  Lanes4 yv;
  simd::splat4(yv, y);
  double* __restrict sw = st.sw;
  double* __restrict sa = st.sa;
  double* __restrict sww = st.sww;
  double* __restrict swa = st.swa;
  double* __restrict saa = st.saa;
  double* __restrict swy = st.swy;
  double* __restrict say = st.say;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Lanes4 w, a, acc;
    simd::load4(w, w_in + i);
    simd::load4(a, a_in + i);
    const auto add = [&](double* p, const Lanes4& v) {
      simd::load4(acc, p + i);
      acc += v;
      simd::store4(p + i, acc);
    };
    add(sw, w);
    add(sa, a);
    add(sww, w * w);
    add(swa, w * a);
    add(saa, a * a);
    add(swy, w * yv);
    add(say, a * yv);
  }
  for (; i < n; ++i) {
    const double w = w_in[i], a = a_in[i];
    sw[i] += w, sa[i] += a, sww[i] += w * w, swa[i] += w * a, saa[i] += a * a, swy[i] += w * y, say[i] += a * y;
  }
}

[[gnu::always_inline]] inline void add_height_sums(const TileStats& st, std::size_t offset,
                                                   const double* __restrict u_in, const double* __restrict w_in,
                                                   const double* __restrict a_in, double y, std::size_t n) {
  using simd::Lanes4;
  Lanes4 yv;
  simd::splat4(yv, y);
  double* __restrict su = st.su + offset;
  double* __restrict suu = st.suu + offset;
  double* __restrict suw = st.suw + offset;
  double* __restrict sua = st.sua + offset;
  double* __restrict suy = st.suy + offset;
  std::size_t c = 0;
  for (; c + 4 <= n; c += 4) {
    Lanes4 u, w, a, acc;
    simd::load4(u, u_in + c);
    simd::load4(w, w_in + c);
    simd::load4(a, a_in + c);
    const auto add = [&](double* p, const Lanes4& v) {
      simd::load4(acc, p + c);
      acc += v;
      simd::store4(p + c, acc);
    };
    add(su, u);
    add(suu, u * u);
    add(suw, u * w);
    add(sua, u * a);
    add(suy, u * yv);
  }
  for (; c < n; ++c) {
    const double u = u_in[c];
    su[c] += u, suu[c] += u * u, suw[c] += u * w_in[c], sua[c] += u * a_in[c], suy[c] += u * y;
  }
}

// A receiver anywhere: the distance terms computed for every cell (one log per cell, and per cell and height).
RFTAXIS_SIMD_CLONES void fold_tile(const TileInput& in, const TileStats& st, double* __restrict dh2,
                                   double* __restrict w_out, double* __restrict a_out, double* __restrict u_out) {
  const std::size_t n = in.cells;
  const double min_d2 = in.min_d2, log_d0_db = in.log_d0_db, bx = in.bx, by = in.by;
  const double* __restrict cx = in.x;
  const double* __restrict cy = in.y;
  const std::uint16_t* __restrict half_walls = in.half_walls;
  // The wall counts in a loop of their own (a uint16 -> double conversion beside the double loads keeps
  // GCC from vectorising the loop below).
  for (std::size_t i = 0; i < n; ++i) w_out[i] = -0.5 * static_cast<double>(half_walls[i]);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = cx[i] - bx, dy = cy[i] - by;
    const double d2 = dx * dx + dy * dy;
    dh2[i] = d2;
    // a = 10 log10(max(d_h, d_min) / d0) = 5 log10(max(d_h^2, d_min^2)) - 10 log10 d0
    a_out[i] = 0.5 * kTenOverLn10 * radio::fast_ln(d2 > min_d2 ? d2 : min_d2) - log_d0_db;
  }
  add_cell_sums(st, w_out, a_out, in.rssi, n);
  for (std::size_t h = 0; h < in.n_heights; ++h) {
    const double dz = in.reference_z + in.heights[h] - in.bz;
    const double dz2 = dz * dz;
    for (std::size_t c = 0; c < n; ++c) {
      const double d2 = dh2[c] + dz2;
      // u = -10 log10(max(d, d_min) / d0)
      u_out[c] = log_d0_db - 0.5 * kTenOverLn10 * radio::fast_ln(d2 > min_d2 ? d2 : min_d2);
    }
    add_height_sums(st, h * in.layer, u_out, w_out, a_out, in.rssi, n);
  }
}

// A receiver snapped to a cell centre: a and u read from the translation-invariant kernels (Belief's
// kernel_a_, kernel_u_) instead of computed, so no log is taken per hypothesis.
struct KernelInput {
  std::size_t cells;
  double rssi;
  const std::uint16_t* half_walls;
  const double* a;         // kernel_a_ at this tile's first cell's offset, then contiguous
  const double* const* u;  // per height: kernel_u_[h] at the same offset
  std::size_t n_heights;
  std::size_t layer;
};

RFTAXIS_SIMD_CLONES void fold_tile_kernel(const KernelInput& in, const TileStats& st, double* __restrict w_out) {
  const std::size_t n = in.cells;
  const std::uint16_t* __restrict half_walls = in.half_walls;
  for (std::size_t i = 0; i < n; ++i) w_out[i] = -0.5 * static_cast<double>(half_walls[i]);
  add_cell_sums(st, w_out, in.a, in.rssi, n);
  for (std::size_t h = 0; h < in.n_heights; ++h) add_height_sums(st, h * in.layer, in.u[h], w_out, in.a, in.rssi, n);
}

}  // namespace

void RadioPrior::validate() const {
  check_prior(p0_dbm, "p0_dbm");
  check_prior(exponent, "exponent");
  check_prior(wall_loss_db, "wall_loss_db");
  check_prior(pattern_exponent, "pattern_exponent");
  if (!(std::isfinite(noise_sd_db) && noise_sd_db > 0.0)) fail("prior.noise_sd_db", "must be finite and > 0 dB");
  if (!(std::isfinite(noise_dof) && noise_dof > 0.0)) fail("prior.noise_dof", "must be finite and > 0");
}

void LocateOptions::validate() const {
  if (!(std::isfinite(grid_m) && grid_m >= 0.01 && grid_m <= 10.0)) fail("grid_m", "must be in [0.01, 10] m");
  if (heights_m.empty() || heights_m.size() > 64) fail("heights_m", "needs 1 to 64 heights");
  for (std::size_t i = 0; i < heights_m.size(); ++i) {
    if (!(std::isfinite(heights_m[i]) && heights_m[i] >= -20.0 && heights_m[i] <= 50.0))
      fail("heights_m", "every height must be in [-20, 50] m above the robot's antenna");
    if (i > 0 && !(heights_m[i] > heights_m[i - 1])) fail("heights_m", "heights must increase");
  }
  if (!(std::isfinite(bin_m) && bin_m >= 0.0 && bin_m <= 100.0)) fail("bin_m", "must be in [0, 100] m");
  if (!(std::isfinite(weight) && weight >= 0.0 && weight <= 1.0))
    fail("weight", "must be in [0, 1] (0: from correlation_m)");
  if (!(std::isfinite(correlation_m) && correlation_m >= 0.0 && correlation_m <= 1000.0))
    fail("correlation_m", "must be in [0, 1000] m");
  if (!(std::isfinite(reference_distance_m) && reference_distance_m > 0.0))
    fail("reference_distance_m", "must be > 0 m");
  if (!(std::isfinite(min_distance_m) && min_distance_m > 0.0 && min_distance_m <= 10.0))
    fail("min_distance_m", "must be in (0, 10] m");
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) fail("radius_m", "must be > 0 m");
  if (!(max_memory_bytes > 0.0)) fail("max_memory_bytes", "must be > 0");
  prior.validate();
}

std::vector<Bin> bin_readings(const std::vector<PathReading>& readings, double bin_m) {
  std::vector<Bin> bins;
  long long current = -1;
  Vec3 sum_p = Vec3::Zero();
  double sum_y = 0.0;
  std::size_t k = 0;
  double last_path = 0.0;
  const auto close = [&] {
    if (k == 0) return;
    bins.push_back({sum_p / static_cast<double>(k), sum_y / static_cast<double>(k), k, last_path});
    sum_p.setZero(), sum_y = 0.0, k = 0;
  };
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const PathReading& r = readings[i];
    // bin_m = 0: one bin per reading.
    const long long id = bin_m > 0.0 ? static_cast<long long>(std::floor(r.path_m / bin_m)) : static_cast<long long>(i);
    if (id != current) close(), current = id;
    sum_p += r.position, sum_y += r.rssi_dbm, ++k, last_path = r.path_m;
  }
  close();
  return bins;
}

double belief_memory_bytes(const world::GridGeometry& grid, std::size_t heights) {
  const double cells = static_cast<double>(grid.size());
  // statistics (7 per cell, 5 per cell and height), the posterior (2 per cell and height, 1 per cell),
  // the queued bins' wall counts
  // + the kernels of snapped receivers: (2 nx - 1) (2 ny - 1) values for a and for each height's u
  const double kernel = (2.0 * grid.width - 1.0) * (2.0 * grid.height - 1.0) * (1.0 + static_cast<double>(heights));
  return cells * 8.0 * (7.0 + 5.0 * static_cast<double>(heights) + 2.0 * static_cast<double>(heights) + 1.0) +
         cells * 2.0 * static_cast<double>(kQueueBins) + 8.0 * kernel;
}

Belief::Belief(world::GridGeometry grid, std::vector<WallSegment> walls, double reference_z_m, LocateOptions options)
    : grid_(grid), walls_(grid, std::move(walls)), reference_z_m_(reference_z_m), options_(std::move(options)) {
  options_.validate();
  const double need = belief_memory_bytes(grid_, options_.heights_m.size());
  if (need > options_.max_memory_bytes) {
    std::ostringstream os;
    os << "the belief over " << grid_.width << " x " << grid_.height << " cells x " << options_.heights_m.size()
       << " heights needs " << need / 1e6 << " MB, more than the limit of " << options_.max_memory_bytes / 1e6
       << " MB: use a coarser grid or fewer heights";
    fail("grid_m", os.str());
  }
  // The prior in the basis x' = (1, u, w, a): theta' = T theta with T adding q to n.
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t(1, 3) = 1.0;
  const RadioPrior& p = options_.prior;
  const Eigen::Vector4d sd = p.sd();
  const Eigen::Matrix4d cov = t * sd.cwiseAbs2().asDiagonal() * t.transpose();
  const double s0sq = p.noise_sd_db * p.noise_sd_db;
  prior_precision_ = s0sq * cov.inverse();
  prior_mean_ = t * p.mean();
  prior_rhs_ = prior_precision_ * prior_mean_;
  prior_quad_ = prior_mean_.dot(prior_rhs_);
  prior_log_det_ = std::log(prior_precision_.determinant());
  prior_a_ = 0.5 * p.noise_dof;
  prior_b_ = 0.5 * p.noise_dof * s0sq;

  const std::size_t cells = grid_.size(), layers = cells * options_.heights_m.size();
  cell_x_.resize(cells), cell_y_.resize(cells);
  for (int iy = 0; iy < grid_.height; ++iy)
    for (int ix = 0; ix < grid_.width; ++ix) {
      const Vec2 c = grid_.centre_of({ix, iy});
      cell_x_[grid_.linear({ix, iy})] = c.x(), cell_y_[grid_.linear({ix, iy})] = c.y();
    }
  if (options_.snap_receivers) build_kernels();
  for (auto* v : {&sw_, &sa_, &sww_, &swa_, &saa_, &swy_, &say_}) v->assign(cells, 0.0);
  for (auto* v : {&su_, &suu_, &suw_, &sua_, &suy_}) v->assign(layers, 0.0);
  queue_.reserve(kQueueBins);
}

void Belief::build_kernels() {
  const int kw = 2 * grid_.width - 1, kh = 2 * grid_.height - 1;
  const double res = grid_.resolution_m, log_d0_db = 10.0 * std::log10(options_.reference_distance_m);
  const double min_d2 = options_.min_distance_m * options_.min_distance_m;
  const std::size_t size = static_cast<std::size_t>(kw) * static_cast<std::size_t>(kh);
  kernel_a_.resize(size);
  kernel_u_.assign(options_.heights_m.size(), std::vector<double>(size));
  for (int oy = 0; oy < kh; ++oy)
    for (int ox = 0; ox < kw; ++ox) {
      const double dx = res * (ox - (grid_.width - 1)), dy = res * (oy - (grid_.height - 1));
      const double d2 = dx * dx + dy * dy;
      const std::size_t k = static_cast<std::size_t>(oy) * static_cast<std::size_t>(kw) + static_cast<std::size_t>(ox);
      // The formulas of fold_tile, for a receiver at a cell centre in the antenna plane (dz = h).
      kernel_a_[k] = 0.5 * kTenOverLn10 * radio::fast_ln(d2 > min_d2 ? d2 : min_d2) - log_d0_db;
      for (std::size_t h = 0; h < options_.heights_m.size(); ++h) {
        const double d2h = d2 + options_.heights_m[h] * options_.heights_m[h];
        kernel_u_[h][k] = log_d0_db - 0.5 * kTenOverLn10 * radio::fast_ln(d2h > min_d2 ? d2h : min_d2);
      }
    }
}

void Belief::add(const Bin& input) {
  if (queue_.size() == kQueueBins) flush();
  const std::size_t cells = grid_.size();
  Bin bin = input;
  world::CellIndex at{-1, -1};
  if (options_.snap_receivers) {
    const world::CellIndex c = grid_.cell_of(bin.position.head<2>());
    if (grid_.contains(c) && std::abs(bin.position.z() - reference_z_m_) <= kSnapHeightTolerance_m) {
      const Vec2 centre = grid_.centre_of(c);
      bin.position = Vec3(centre.x(), centre.y(), reference_z_m_);
      at = c;
    }
  }
  queue_.push_back(bin);
  queue_cells_.push_back(at);
  queue_walls_.resize(queue_.size() * cells);
  std::span<std::uint16_t> w(queue_walls_.data() + (queue_.size() - 1) * cells, cells);
  if (walls_.empty())
    std::fill(w.begin(), w.end(), std::uint16_t{0});
  else
    walls_.half_walls_from(input.position.head<2>(),
                           w);  // from where it was: a snapped receiver would sit on map lines
}

void Belief::flush() {
  if (queue_.empty()) return;
  // Tiles are pieces of one grid row (the kernels' offsets are contiguous along a row).
  const auto width = static_cast<std::size_t>(grid_.width);
  for (std::size_t iy = 0; iy < static_cast<std::size_t>(grid_.height); ++iy)
    for (std::size_t ix = 0; ix < width; ix += kTileCells)
      fold(iy * width + ix, iy * width + std::min(width, ix + kTileCells));
  for (const Bin& b : queue_) {
    n_ += 1.0, sy_ += b.rssi_dbm, syy_ += b.rssi_dbm * b.rssi_dbm;
    ++bins_, readings_ += b.readings;
  }
  // The design effect's double sum, one new bin at a time: sum_ij exp(-|x_i - x_j| / d_c).
  const double dc = options_.correlation_m;
  for (const Bin& b : queue_) {
    if (dc > 0.0) {
      double row = 0.0;
      for (const Bin& old : history_) row += std::exp(-(old.position.head<2>() - b.position.head<2>()).norm() / dc);
      correlation_sum_ += 1.0 + 2.0 * row;
    }
    history_.push_back(b);
  }
  queue_.clear();
  queue_cells_.clear();
  queue_walls_.clear();
}

void Belief::fold(std::size_t first, std::size_t last) {
  const std::size_t cells = grid_.size();
  double dh2[kTileCells], w[kTileCells], a[kTileCells], u[kTileCells];
  const TileStats st{sw_.data() + first,  sa_.data() + first,  sww_.data() + first, swa_.data() + first,
                     saa_.data() + first, swy_.data() + first, say_.data() + first, su_.data() + first,
                     suu_.data() + first, suw_.data() + first, sua_.data() + first, suy_.data() + first};
  const auto width = static_cast<std::size_t>(grid_.width);
  const std::size_t row = first / width, col = first % width;
  const std::size_t kw = 2 * width - 1;
  const double* u_rows[64];
  for (std::size_t b = 0; b < queue_.size(); ++b) {
    const Bin& bin = queue_[b];
    const world::CellIndex at = queue_cells_[b];
    if (at.x >= 0) {
      // Kernel offset of this tile's first cell from the receiver's cell.
      const std::size_t k0 = (row + static_cast<std::size_t>(grid_.height - 1) - static_cast<std::size_t>(at.y)) * kw +
                             (col + width - 1 - static_cast<std::size_t>(at.x));
      for (std::size_t h = 0; h < options_.heights_m.size(); ++h) u_rows[h] = kernel_u_[h].data() + k0;
      const KernelInput kin{last - first,
                            bin.rssi_dbm,
                            queue_walls_.data() + b * cells + first,
                            kernel_a_.data() + k0,
                            u_rows,
                            options_.heights_m.size(),
                            cells};
      fold_tile_kernel(kin, st, w);
      continue;
    }
    const TileInput in{last - first,
                       cell_x_.data() + first,
                       cell_y_.data() + first,
                       bin.position.x(),
                       bin.position.y(),
                       bin.position.z(),
                       bin.rssi_dbm,
                       queue_walls_.data() + b * cells + first,
                       options_.heights_m.data(),
                       options_.heights_m.size(),
                       reference_z_m_,
                       10.0 * std::log10(options_.reference_distance_m),
                       options_.min_distance_m * options_.min_distance_m,
                       cells};
    fold_tile(in, st, dh2, w, a, u);
  }
}

double Belief::log_evidence(std::size_t c, std::size_t h, double wt, Eigen::Vector4d* mean, Eigen::Matrix4d* precision,
                            double* a_n, double* b_n) const {
  const std::size_t k = h * grid_.size() + c;
  Eigen::Matrix4d s;
  s << n_, su_[k], sw_[c], sa_[c],        //
      su_[k], suu_[k], suw_[k], sua_[k],  //
      sw_[c], suw_[k], sww_[c], swa_[c],  //
      sa_[c], sua_[k], swa_[c], saa_[c];
  const Eigen::Vector4d t(sy_, suy_[k], swy_[c], say_[c]);
  // The tempered likelihood: every statistic weighted by w (LocateOptions::weight).
  const Eigen::Matrix4d lambda = prior_precision_ + wt * s;
  const Eigen::LLT<Eigen::Matrix4d> llt(lambda);
  const Eigen::Vector4d rhs = prior_rhs_ + wt * t;
  const Eigen::Vector4d z = llt.matrixL().solve(rhs);
  const double an = prior_a_ + 0.5 * wt * n_;
  // b_n = b0 + (y^T y + m0^T L0 m0 - m_n^T L_n m_n) / 2, and m_n^T L_n m_n = |L^-1 rhs|^2; never below b0's
  // share of rounding (the bracket is a sum of squares in exact arithmetic).
  const double bn = prior_b_ + 0.5 * std::max(0.0, wt * syy_ + prior_quad_ - z.squaredNorm());
  const Eigen::Matrix4d l = llt.matrixL();
  const double diag = l(0, 0) * l(1, 1) * l(2, 2) * l(3, 3);
  const double log_det = 2.0 * std::log(diag);  // log |Lambda_n|
  if (mean) *mean = llt.solve(rhs);
  if (precision) *precision = lambda;
  if (a_n) *a_n = an;
  if (b_n) *b_n = bn;
  return -0.5 * log_det - an * std::log(bn);  // + the constant shared by every hypothesis (posterior())
}

Posterior Belief::posterior_at(double weight, const std::uint8_t* live) const {
  const double an = prior_a_ + 0.5 * weight * n_;
  const double constant = -0.5 * weight * n_ * std::log(2.0 * std::numbers::pi) + 0.5 * prior_log_det_ +
                          prior_a_ * std::log(prior_b_) + std::lgamma(an) - std::lgamma(prior_a_);
  Posterior p;
  p.grid = grid_;
  p.heights_m = options_.heights_m;
  p.reference_z_m = reference_z_m_;
  p.bins = bins_, p.readings = readings_;
  p.evidence_weight = weight;
  const std::size_t cells = grid_.size(), heights = options_.heights_m.size();
  p.log_evidence.resize(cells * heights);
  for (std::size_t h = 0; h < heights; ++h)
    for (std::size_t c = 0; c < cells; ++c)
      p.log_evidence[h * cells + c] = live != nullptr && live[c] == 0
                                          ? -std::numeric_limits<double>::infinity()
                                          : constant + log_evidence(c, h, weight, nullptr, nullptr, nullptr, nullptr);
  const double top = *std::max_element(p.log_evidence.begin(), p.log_evidence.end());
  p.probability.resize(p.log_evidence.size());
  double total = 0.0;
  for (std::size_t k = 0; k < p.log_evidence.size(); ++k) total += p.probability[k] = std::exp(p.log_evidence[k] - top);
  p.cell_probability.assign(cells, 0.0);
  p.height_probability.assign(heights, 0.0);
  for (std::size_t h = 0; h < heights; ++h)
    for (std::size_t c = 0; c < cells; ++c) {
      const double v = p.probability[h * cells + c] /= total;
      p.cell_probability[c] += v;
      p.height_probability[h] += v;
    }
  return p;
}

Posterior Belief::posterior(double weight) {
  flush();
  if (!(weight > 0.0 && weight <= 1.0))
    throw Error("locate: the likelihood's weight must be in (0, 1], got " + std::to_string(weight));
  last_weight_ = weight;
  return posterior_at(weight);
}

double Belief::evidence_weight() const {
  if (options_.weight > 0.0) return options_.weight;
  if (options_.correlation_m <= 0.0 || bins_ == 0) return 1.0;
  return static_cast<double>(bins_) / correlation_sum_;
}

Posterior Belief::posterior() {
  flush();
  return posterior(evidence_weight());
}

Posterior Belief::posterior(std::span<const std::uint8_t> live_cells) {
  flush();
  if (live_cells.size() != grid_.size())
    throw Error("locate: the live cells must cover the grid (" + std::to_string(grid_.size()) + "), got " +
                std::to_string(live_cells.size()));
  if (std::none_of(live_cells.begin(), live_cells.end(), [](std::uint8_t v) { return v != 0; }))
    throw Error("locate: no live cell");
  last_weight_ = evidence_weight();
  return posterior_at(last_weight_, live_cells.data());
}

RadioEstimate Belief::radio_estimate(const world::CellIndex& cell, std::size_t height) {
  flush();
  Eigen::Vector4d m;
  Eigen::Matrix4d lambda;
  double an = 0.0, bn = 0.0;
  log_evidence(grid_.linear(cell), height, last_weight_, &m, &lambda, &an, &bn);
  Eigen::Matrix4d t_inv = Eigen::Matrix4d::Identity();
  t_inv(1, 3) = -1.0;  // n = (n + q) - q
  RadioEstimate e;
  e.theta = t_inv * m;
  const double sigma2 = an > 1.0 ? bn / (an - 1.0) : bn / an;
  const Eigen::Matrix4d cov = t_inv * (sigma2 * lambda.inverse()) * t_inv.transpose();
  e.theta_sd = cov.diagonal().cwiseSqrt();
  e.sigma_db = std::sqrt(sigma2);
  return e;
}

Vec3 Posterior::mean_m() const {
  Vec2 m = Vec2::Zero();
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) m += cell_probability[grid.linear({ix, iy})] * grid.centre_of({ix, iy});
  return {m.x(), m.y(), reference_z_m + height_mean_m()};
}

Vec3 Posterior::map_m() const {
  const auto k =
      static_cast<std::size_t>(std::max_element(probability.begin(), probability.end()) - probability.begin());
  const std::size_t cells = grid.size(), c = k % cells, h = k / cells;
  const Vec2 centre = grid.centre_of({static_cast<int>(c % static_cast<std::size_t>(grid.width)),
                                      static_cast<int>(c / static_cast<std::size_t>(grid.width))});
  return {centre.x(), centre.y(), reference_z_m + heights_m[h]};
}

double Posterior::height_mean_m() const {
  double m = 0.0;
  for (std::size_t h = 0; h < heights_m.size(); ++h) m += height_probability[h] * heights_m[h];
  return m;
}

double Posterior::height_sd_m() const {
  const double m = height_mean_m();
  double v = 0.0;
  for (std::size_t h = 0; h < heights_m.size(); ++h)
    v += height_probability[h] * (heights_m[h] - m) * (heights_m[h] - m);
  return std::sqrt(v);
}

Posterior::Region Posterior::region(double level) const {
  std::vector<double> sorted = cell_probability;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  Region r;
  r.level = level;
  double mass = 0.0;
  std::size_t k = 0;
  while (k < sorted.size() && mass < level) mass += sorted[k++];
  r.cells = k;
  r.threshold = k > 0 ? sorted[k - 1] : 0.0;
  r.area_m2 = static_cast<double>(k) * grid.resolution_m * grid.resolution_m;
  r.radius_m = std::sqrt(r.area_m2 / std::numbers::pi);
  return r;
}

bool Posterior::inside(const Region& r, const Vec2& p) const {
  const world::CellIndex c = grid.cell_of(p);
  return grid.contains(c) && cell_probability[grid.linear(c)] >= r.threshold;
}

double Posterior::probability_within(const Vec2& centre, double radius_m) const {
  double sum = 0.0;
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix)
      if ((grid.centre_of({ix, iy}) - centre).norm() <= radius_m) sum += cell_probability[grid.linear({ix, iy})];
  return sum;
}

}  // namespace rftaxis::locate
