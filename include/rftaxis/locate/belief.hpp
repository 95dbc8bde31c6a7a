#pragma once
// The robot's belief over where a node is: a posterior on a grid of positions x a set of heights,
// from every bin of readings it has heard, the floor plan it has, and a radio law whose parameters
// it does not know (docs/models.md, "The node's belief", has the derivation).
//
// For a node hypothesis (cell c, height h) the law is linear in theta = (P0, n, L_w, q):
//   y = x^T theta + e,  x = (1, -10 log10(d/d0), -W, 10 log10(d_h/d)),  e | sigma^2 ~ N(0, sigma^2),
// d the 3-D and d_h the horizontal distance (each clamped below at d_min), W the walls the straight ray
// crosses (locate/wall_counts.hpp). With the Normal-Inverse-Gamma prior of locate/radio_prior.hpp,
// theta and sigma^2 integrate out in closed form: the evidence p(y | c, h) needs only the sufficient
// statistics S = sum x x^T, t = sum x y, sum y^2 and the count, which a bin adds to in O(1) per
// hypothesis. The predictive of a new reading is Student-t.
//
// Layout (grid_map's, structure of arrays): one array per statistic over the cells, one layer of it
// per height. The law is rewritten in the basis x' = (1, u, w, a), u = -10 log10(d/d0), w = -W,
// a = 10 log10(d_h/d0) (so 10 log10(d_h/d) = a + u, theta' = (P0, n + q, L_w, q)): w and a do not
// depend on the height, so 7 statistics are kept per cell and only 5 per cell and height.
// Bins are queued by add() and folded into the statistics cell-major in tiles (flush()), so the
// statistics stream through the cache once per batch rather than once per bin.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/locate/radio_prior.hpp"
#include "rftaxis/locate/wall_counts.hpp"
#include "rftaxis/world/grid.hpp"

namespace rftaxis::locate {

struct LocateOptions {
  double grid_m = 0.1;  ///< cell edge of the position grid [m]
  /// The node's height hypotheses above the robot's antenna [m] (equally likely a priori).
  std::vector<double> heights_m = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  /// One bin per this much path travelled [m]: the readings of a bin are averaged into one observation
  /// (shadowing is correlated over metres: consecutive readings are not independent evidence).
  double bin_m = 1.0;
  /// The residuals' correlation distance d_c the robot assumes [m]: an effective value chosen on the tuning
  /// worlds of docs/locate.md (0.5 m), below the shadowing's physical 2-5 m (Gudmundson 1991; the Kolakowski
  /// flat's 3.4 m) because the exponential model stands in for all of the law's misfit. Bins close together are
  /// not independent evidence, and a place passed twice is not learnt twice: with exponentially
  /// correlated residuals the N bins are worth N_eff = N^2 / sum_ij exp(-|x_i - x_j| / d_c) independent
  /// ones (the design effect of a mean; along a straight path N_eff -> N tanh(bin_m / (2 d_c)), the AR(1)
  /// effective sample size), so each bin's likelihood is raised to w = N_eff / N: a tempered
  /// (generalised) posterior (Bissiri, Holmes & Walker 2016). 0: every bin counts fully.
  double correlation_m = 0.5;
  /// A fixed w in (0, 1] instead (0: from correlation_m).
  double weight = 0.0;
  double reference_distance_m = 1.0;  ///< d0 [m]
  double min_distance_m = 0.1;        ///< d_min: 3-D and horizontal distances are clamped below at it [m]
  /// Take a bin's receiver at the centre of its grid cell (at most res / sqrt 2 away: 7 cm at 0.1 m, below a
  /// robot's odometry error) when it lies in the grid and in the antenna plane: the distance terms become
  /// translation-invariant kernels, computed once, and a bin costs no log per hypothesis. The wall counts
  /// still come from where the receiver was (cell centres lie on the lines of a map of half the grid's
  /// cell, where every ray would graze a wall). false: exact.
  bool snap_receivers = true;
  /// P(node within this radius of the estimate) is reported [m].
  double radius_m = 1.0;
  /// The grid's statistics may not need more than this [bytes] (the error says how much they need).
  double max_memory_bytes = 2.0e9;
  RadioPrior prior;
  /// Throws ConfigError("locate.KEY": reason) for a value out of range.
  void validate() const;
};

/// One observation: the mean of the readings of one path bin.
struct Bin {
  Vec3 position = Vec3::Zero();  ///< the receiver's mean position over the bin [m] (its own estimate)
  double rssi_dbm = 0.0;         ///< mean RSSI of the bin's readings [dBm]
  std::size_t readings = 1;      ///< readings averaged
  double path_m = 0.0;           ///< path travelled at the bin's end [m]
};

/// Readings of one node in path order: position, RSSI and path travelled so far.
struct PathReading {
  Vec3 position = Vec3::Zero();
  double rssi_dbm = 0.0;
  double path_m = 0.0;
};
/// Groups readings (in path order) into bins of bin_m of path; a bin holds every reading whose
/// path_m falls in [k bin_m, (k + 1) bin_m). Readings taken standing still share a bin.
std::vector<Bin> bin_readings(const std::vector<PathReading>& readings, double bin_m);

/// Bytes of statistics a belief over `grid` with `heights` hypotheses needs.
double belief_memory_bytes(const world::GridGeometry& grid, std::size_t heights);

/// The posterior: probability per (cell, height), marginals, and what the robot reports of it.
struct Posterior {
  world::GridGeometry grid;
  std::vector<double> heights_m;
  double reference_z_m = 0.0;  ///< the robot's antenna height the hypotheses are above [m]
  /// log p(y | c, h) (the evidence, every constant included), layer per height: [h * cells + c].
  std::vector<double> log_evidence;
  std::vector<double> probability;         ///< p(c, h | y), same layout; sums to 1
  std::vector<double> cell_probability;    ///< p(c | y), over the grid; sums to 1
  std::vector<double> height_probability;  ///< p(h | y)
  std::size_t bins = 0, readings = 0;
  double evidence_weight = 1.0;  ///< w: what one bin counted for

  Vec3 mean_m() const;  ///< posterior mean (x, y, z = reference_z + height)
  Vec3 map_m() const;   ///< the most probable (cell, height)
  double height_mean_m() const;
  double height_sd_m() const;
  /// Highest-posterior-density region of the cells holding `level` of the mass: its area [m^2] and
  /// the smallest probability a cell in it has.
  struct Region {
    double level = 0.9;
    double area_m2 = 0.0;
    double radius_m = 0.0;  ///< sqrt(area / pi): the radius of a disc of that area
    double threshold = 0.0;
    std::size_t cells = 0;
  };
  Region region(double level) const;
  /// Whether p (horizontal) lies in the HPD region of `level` (its cell's probability >= the threshold).
  bool inside(const Region& r, const Vec2& p) const;
  /// P(the node lies within radius_m of `centre`, horizontally).
  double probability_within(const Vec2& centre, double radius_m) const;
};

/// Posterior mean of theta = (P0, n, L_w, q) and of sigma^2 for one hypothesis.
struct RadioEstimate {
  Eigen::Vector4d theta = Eigen::Vector4d::Zero();
  Eigen::Vector4d theta_sd = Eigen::Vector4d::Zero();  ///< marginal posterior sd (Student-t)
  double sigma_db = 0.0;                               ///< sqrt(E[sigma^2])
};

class Belief {
 public:
  /// `grid` is where the node may be (every cell counts: nodes hang on walls); `walls` the floor
  /// plan's walls (empty: none); `reference_z_m` the receiver antenna height the heights are above.
  Belief(world::GridGeometry grid, std::vector<WallSegment> walls, double reference_z_m, LocateOptions options);

  /// Queues one bin (folded in by flush()); its receiver snapped to its cell centre (options.snap_receivers).
  void add(const Bin& bin);
  /// Folds the queued bins into the statistics.
  void flush();
  /// The posterior (flushes first) with the likelihood raised to `weight` in (0, 1].
  Posterior posterior(double weight);
  /// The posterior at evidence_weight().
  Posterior posterior();
  /// The same with the hypotheses of cells whose live_cells entry is 0 left out (probability 0):
  /// a search that has ruled cells out by many nats skips their evidence between full posteriors.
  /// Throws rftaxis::Error unless live_cells covers the grid with at least one live cell.
  Posterior posterior(std::span<const std::uint8_t> live_cells);
  /// w: options.weight when set, else N_eff / N of the bins so far (LocateOptions::correlation_m).
  double evidence_weight() const;
  /// The radio law's posterior at one hypothesis (flushes first).
  RadioEstimate radio_estimate(const world::CellIndex& cell, std::size_t height);

  const world::GridGeometry& grid() const { return grid_; }
  const LocateOptions& options() const { return options_; }
  std::size_t bins() const { return bins_; }
  std::size_t readings() const { return readings_; }

 private:
  void fold(std::size_t first_cell, std::size_t last_cell);
  void build_kernels();
  // log p(y | c, h) under the likelihood tempered by `weight`, less the terms every hypothesis shares
  // (posterior_at adds them); the law's posterior mean (basis x'), precision and a_n, b_n on request.
  double log_evidence(std::size_t cell, std::size_t height, double weight, Eigen::Vector4d* mean,
                      Eigen::Matrix4d* precision, double* a_n, double* b_n) const;
  Posterior posterior_at(double weight, const std::uint8_t* live = nullptr) const;
  world::GridGeometry grid_;
  WallCounter walls_;
  double reference_z_m_ = 0.0;
  LocateOptions options_;
  // The prior in the basis x' (see the header comment): precision Lambda0 = s0^2 (T Sigma0 T^T)^-1, mean T m0.
  Eigen::Matrix4d prior_precision_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d prior_mean_ = Eigen::Vector4d::Zero();
  double prior_a_ = 0.0, prior_b_ = 0.0, prior_log_det_ = 0.0, prior_quad_ = 0.0;
  Eigen::Vector4d prior_rhs_ = Eigen::Vector4d::Zero();
  std::vector<double> cell_x_, cell_y_;  // cell centres
  // Statistics. Per cell: sum w, a, w^2, w a, a^2, w y, a y. Per cell and height (layer h): sum u, u^2, u w, u a, u y.
  std::vector<double> sw_, sa_, sww_, swa_, saa_, swy_, say_;
  std::vector<double> su_, suu_, suw_, sua_, suy_;
  double n_ = 0.0, sy_ = 0.0, syy_ = 0.0;
  double correlation_sum_ = 0.0;  // sum_ij exp(-|x_i - x_j| / d_c) over the bins folded in
  double last_weight_ = 1.0;      // the weight of the last posterior
  std::vector<Bin> history_;      // every bin folded in, in path order
  // Queued bins and their wall counts (half walls, one grid per bin).
  std::vector<Bin> queue_;
  std::vector<world::CellIndex> queue_cells_;  // the snapped receiver's cell, or (-1, -1): exact
  std::vector<std::uint16_t> queue_walls_;
  // Kernels of snapped receivers over cell offsets (2 nx - 1) x (2 ny - 1), row-major from offset
  // (-(nx - 1), -(ny - 1)): a, and u per height.
  std::vector<double> kernel_a_;
  std::vector<std::vector<double>> kernel_u_;
  std::size_t bins_ = 0, readings_ = 0;
};

}  // namespace rftaxis::locate
