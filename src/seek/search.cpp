#include "rftaxis/seek/search.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "rftaxis/core/error.hpp"
#include "rftaxis/locate/wall_counts.hpp"

namespace rftaxis::seek {

locate::LocateOptions SearchOptions::default_belief() {
  locate::LocateOptions o;
  o.grid_m = 0.2;
  o.bin_m = 0.5;
  return o;
}

void SearchOptions::validate() const {
  auto fail = [](const std::string& key, const std::string& why) { throw ConfigError("", 0, "taxis.search." + key, why); };
  if (!(level > 0.0 && level < 1.0)) fail("level", "must be in (0, 1)");
  if (!(radius_m > 0.0)) fail("radius_m", "must be > 0 m");
  if (!(replan_m > 0.0)) fail("replan_m", "must be > 0 m");
  if (!(lookahead_m >= replan_m)) fail("lookahead_m", "must be >= replan_m");
  if (hypotheses < 2 || hypotheses > 4096) fail("hypotheses", "must be in [2, 4096]");
  if (!(ring_m > 0.0)) fail("ring_m", "must be > 0 m");
  if (ring_points < 0 || ring_points > 64) fail("ring_points", "must be in [0, 64]");
  if (!(nats_per_metre >= 0.0 && nats_per_metre <= 1000.0)) fail("nats_per_metre", "must be in [0, 1000] nats/m");
  if (!(max_path_m > 0.0)) fail("max_path_m", "must be > 0 m");
  if (!(time_budget_s >= 0.0)) fail("time_budget_s", "must be >= 0 s");
  belief.validate();
}

namespace {

// Groups a node's readings into path bins as they arrive (locate::bin_readings, incrementally).
class PathBinner {
 public:
  explicit PathBinner(double bin_m) : bin_m_(bin_m) {}
  /// The bin a new reading closes, if it starts a new one.
  std::optional<locate::Bin> add(const Vec3& position, double rssi_dbm, double path_m) {
    const auto index = static_cast<long>(std::floor(path_m / bin_m_));
    std::optional<locate::Bin> closed;
    if (count_ > 0 && index != index_) closed = take();
    if (count_ == 0) index_ = index;
    sum_position_ += position;
    sum_rssi_ += rssi_dbm;
    last_path_m_ = path_m;
    ++count_;
    return closed;
  }

 private:
  locate::Bin take() {
    locate::Bin b;
    b.position = sum_position_ / static_cast<double>(count_);
    b.rssi_dbm = sum_rssi_ / static_cast<double>(count_);
    b.readings = count_;
    b.path_m = last_path_m_;
    sum_position_.setZero();
    sum_rssi_ = 0.0;
    count_ = 0;
    return b;
  }
  double bin_m_;
  long index_ = 0;
  std::size_t count_ = 0;
  Vec3 sum_position_ = Vec3::Zero();
  double sum_rssi_ = 0.0, last_path_m_ = 0.0;
};

// P(node within r of a cell centre) for every cell: the cell probabilities summed over the disc,
// one prefix-summed row span per row of the disc (the cells whose centres lie within r, as
// Posterior::probability_within counts them).
class DiscMass {
 public:
  DiscMass(const world::GridGeometry& grid, double radius_m) : grid_(grid) {
    const int reach = static_cast<int>(std::floor(radius_m / grid.resolution_m));
    for (int dy = -reach; dy <= reach; ++dy) {
      const double rest = radius_m * radius_m - std::pow(dy * grid.resolution_m, 2);
      if (rest < 0) continue;
      spans_.push_back({dy, static_cast<int>(std::floor(std::sqrt(rest) / grid.resolution_m + 1e-9))});
    }
  }
  void compute(const std::vector<double>& p, std::vector<double>& out) {
    const int w = grid_.width, h = grid_.height;
    prefix_.assign(static_cast<std::size_t>((w + 1) * h), 0.0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        prefix_[static_cast<std::size_t>(y * (w + 1) + x + 1)] =
            prefix_[static_cast<std::size_t>(y * (w + 1) + x)] + p[static_cast<std::size_t>(y * w + x)];
    out.assign(grid_.size(), 0.0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double s = 0.0;
        for (const auto& [dy, half] : spans_) {
          const int yy = y + dy;
          if (yy < 0 || yy >= h) continue;
          const int x0 = std::max(0, x - half), x1 = std::min(w - 1, x + half);
          s += prefix_[static_cast<std::size_t>(yy * (w + 1) + x1 + 1)] - prefix_[static_cast<std::size_t>(yy * (w + 1) + x0)];
        }
        out[static_cast<std::size_t>(y * w + x)] = s;
      }
  }

 private:
  struct Span {
    int dy, half;
  };
  world::GridGeometry grid_;
  std::vector<Span> spans_;
  std::vector<double> prefix_;
};

// One node hypothesis drawn from the belief, with its law's posterior mean: what it predicts.
struct Hypothesis {
  Vec2 position = Vec2::Zero();
  double height_m = 0.0;
  Eigen::Vector4d theta = Eigen::Vector4d::Zero();  // P0, n, L_w, q
  double sigma2 = 1.0;
  std::vector<std::uint16_t> half_walls;  // to every cell of the belief's grid
};

class Searcher {
 public:
  Searcher(const SeekObjective& objective, const SearchOptions& o, const SearchMap& map, robot::Drive& drive,
           robot::RssiSource& source, Rng& rng, const SearchObserver& observer)
      : objective_(objective),
        o_(o),
        map_(map),
        planner_(*map.planner),
        drive_(drive),
        source_(source),
        rng_(rng),
        observer_(observer),
        belief_(map.grid, map.walls, map.reference_z_m, o.belief),
        walls_(map.grid, map.walls),
        binner_(o.belief.bin_m),
        disc_(map.grid, o.radius_m) {}

  SearchResult run() {
    SearchResult out;
    listen();
    const int max_decisions = static_cast<int>(4.0 * o_.max_path_m / o_.replan_m) + 16;
    locate::Posterior post;
    while (true) {
      post = belief_posterior(out.decisions);
      const Vec2 here = position();
      SearchDecision d;
      d.path_m = path_m_;
      d.position_m = here;
      d.p_here = post.probability_within(here, o_.radius_m);
      const auto best = best_point(post, here);
      d.p_best = best ? best->second : 0.0;
      best_ = best ? best->first : here;
      // At c* (within half a cell: its disc is the one c* was scored with) and sure: arrived.
      const bool at_best = best && (best->first - here).norm() <= 0.5 * map_.grid.resolution_m;
      if (at_best && d.p_best >= o_.level) {
        d.kind = "arrive";
        d.goal_m = here;
        decided(d, post, out);
        out.arrived = true;
        break;
      }
      if (over_budget() || out.decisions >= max_decisions) {
        // Not sure, out of budget: it ends on its best guess, c*, and says it is not sure.
        d.kind = "budget";
        d.goal_m = best_;
        decided(d, post, out);
        if (best) drive_along(plan(here, best->first), std::numeric_limits<double>::infinity());
        break;
      }
      std::vector<Vec2> path;
      if (best && best->second >= o_.level) {
        d.kind = "exploit";
        d.goal_m = best->first;
        path = plan(here, best->first);
      } else {
        d.kind = "explore";
        const auto choice = explore(post, here);
        d.goal_m = choice.goal;
        d.score = choice.score;
        path = choice.path;
      }
      decided(d, post, out);
      if (!drive_along(path)) drive_.hold(0.5), listen();  // nowhere to go: listen a while
    }
    out.posterior = std::move(post);
    out.termination = out.arrived ? "arrived" : "budget";
    out.estimate = from_map(best_);
    out.p_within = out.posterior.probability_within(position(), o_.radius_m);
    out.region90_radius_m = out.posterior.region(0.9).radius_m;
    out.packets_used = packets_;
    out.time_s = drive_.now_s();
    out.path_m = path_m_;
    out.contacts = contacts_;
    return out;
  }

 private:
  struct Choice {
    Vec2 goal = Vec2::Zero();
    double score = -std::numeric_limits<double>::infinity();
    std::vector<Vec2> path;
  };

  // The posterior; between full ones (every kFullEvery decisions), cells that the last full one put
  // kPruneNats below the best hypothesis are left out: their total mass is below
  // cells * exp(-kPruneNats) (1e-9 for 15000 cells), and 8 decisions (8 m of bins) do not bring
  // a hypothesis back from that far.
  locate::Posterior belief_posterior(int decision) {
    constexpr int kFullEvery = 8;
    constexpr double kPruneNats = 30.0;
    if (decision % kFullEvery != 0 && !live_.empty()) return belief_.posterior(live_);
    locate::Posterior p = belief_.posterior();
    const std::size_t cells = p.grid.size();
    const double top = *std::max_element(p.log_evidence.begin(), p.log_evidence.end());
    live_.assign(cells, 0);
    for (std::size_t k = 0; k < p.log_evidence.size(); ++k)
      if (p.log_evidence[k] >= top - kPruneNats) live_[k % cells] = 1;
    return p;
  }

  Vec2 position() const { return (map_.map_from_odometry + to_vec3(drive_.odometry())).head<2>(); }
  VecN from_map(const Vec2& p) const {
    const Vec3 m(p.x(), p.y(), map_.map_from_odometry.z());
    return from_vec3(m - map_.map_from_odometry, drive_.dimensions());
  }
  bool over_budget() const {
    return path_m_ >= o_.max_path_m || (o_.time_budget_s > 0 && drive_.now_s() >= o_.time_budget_s);
  }
  void decided(const SearchDecision& d, const locate::Posterior& post, SearchResult& out) {
    ++out.decisions;
    if (observer_.on_decision) observer_.on_decision(d, post);
  }

  // Every reading heard since the last poll: the objective's node's go into path bins.
  void listen() {
    readings_.clear();
    source_.poll(drive_.now_s(), readings_);
    for (const auto& r : readings_) {
      const VecN odo = drive_.odometry_at(r.time_s);
      if (observer_.on_reading) observer_.on_reading(r, odo);
      if (r.node != objective_.node) continue;
      ++packets_;
      const double along = (odo - move_start_).norm();
      const Vec3 at = map_.map_from_odometry + to_vec3(odo);
      if (auto bin = binner_.add(Vec3(at.x(), at.y(), map_.reference_z_m), r.rssi_dbm, move_start_path_m_ + along))
        belief_.add(*bin);
    }
  }

  // Drives the path (map frame) for replan_m; false when it could not move at all.
  // Drives along `path` for at most `limit_m` (a decision's replan_m by default), stopping at a contact.
  bool drive_along(const std::vector<Vec2>& path, double limit_m = -1.0) {
    double left = limit_m >= 0.0 ? limit_m : o_.replan_m;
    bool moved = false;
    for (std::size_t i = 1; i < path.size() && left > 1e-9; ++i) {
      Vec2 leg = path[i] - position();
      const double length = leg.norm();
      if (length < 1e-6) continue;
      if (length > left) leg *= left / length;
      move_start_ = drive_.odometry();
      move_start_path_m_ = path_m_;
      VecN d = VecN::Zero(drive_.dimensions());
      d.head<2>() = leg;
      const robot::MoveResult m = drive_.move_by(d);
      const double done = m.displacement_m.norm();
      listen();
      path_m_ += done;
      left -= done;
      moved = moved || done > 1e-3;
      if (observer_.on_position) observer_.on_position(drive_.odometry());
      if (m.blocked) {
        ++contacts_;
        break;  // re-plan from where it stands
      }
    }
    return moved;
  }

  std::vector<Vec2> plan(const Vec2& from, const Vec2& to) const {
    if (auto p = planner_.plan(from, to)) return *p;
    return {};
  }

  // c*: the reachable free cell centre with the most belief within radius_m, and that mass.
  std::optional<std::pair<Vec2, double>> best_point(const locate::Posterior& post, const Vec2& here) {
    disc_.compute(post.cell_probability, mass_);
    std::optional<std::pair<Vec2, double>> best;
    const auto& g = map_.grid;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const double m = mass_[g.linear({x, y})];
        if (best && m <= best->second) continue;
        const Vec2 c = g.centre_of({x, y});
        if (!planner_.is_free(c) || !planner_.reachable(c, here)) continue;
        best = {c, m};
      }
    return best;
  }

  // M hypotheses by systematic resampling of the posterior (one uniform draw), each with its law.
  void draw_hypotheses(const locate::Posterior& post) {
    const std::size_t m = static_cast<std::size_t>(o_.hypotheses), cells = post.grid.size();
    hypotheses_.resize(m);
    const double u0 = rng_.uniform() / static_cast<double>(m);
    double cumulative = 0.0;
    std::size_t k = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double u = u0 + static_cast<double>(j) / static_cast<double>(m);
      while (k + 1 < post.probability.size() && cumulative + post.probability[k] < u) cumulative += post.probability[k++];
      const std::size_t c = k % cells, h = k / cells;
      const world::CellIndex cell{static_cast<int>(c % static_cast<std::size_t>(post.grid.width)),
                                  static_cast<int>(c / static_cast<std::size_t>(post.grid.width))};
      Hypothesis& hyp = hypotheses_[j];
      hyp.position = post.grid.centre_of(cell);
      hyp.height_m = post.heights_m[h];
      const locate::RadioEstimate e = belief_.radio_estimate(cell, h);
      hyp.theta = e.theta;
      hyp.sigma2 = e.sigma_db * e.sigma_db;
      hyp.half_walls.resize(cells);
      if (!walls_.empty()) walls_.half_walls_from(hyp.position, hyp.half_walls);
      else std::fill(hyp.half_walls.begin(), hyp.half_walls.end(), std::uint16_t{0});
    }
  }

  double predict(const Hypothesis& h, const Vec2& x) const {
    const double d_min = o_.belief.min_distance_m, d0 = o_.belief.reference_distance_m;
    const double dh = std::max((x - h.position).norm(), d_min);
    const double d = std::max(std::hypot(dh, h.height_m), d_min);
    const world::CellIndex c = map_.grid.cell_of(x);
    const double walls = map_.grid.contains(c) ? 0.5 * h.half_walls[map_.grid.linear(c)] : 0.0;
    return h.theta[0] - 10.0 * h.theta[1] * std::log10(d / d0) - h.theta[2] * walls +
           10.0 * h.theta[3] * std::log10(dh / d);
  }

  // Expected entropy reduction [nats] of the hypothesis set from bins at `points`.
  double expected_gain(const std::vector<Vec2>& points) {
    const std::size_t m = hypotheses_.size();
    mu_.resize(m * points.size());
    double sigma2 = 0.0;
    for (std::size_t j = 0; j < m; ++j) {
      sigma2 += hypotheses_[j].sigma2;
      for (std::size_t k = 0; k < points.size(); ++k) mu_[j * points.size() + k] = predict(hypotheses_[j], points[k]);
    }
    sigma2 /= static_cast<double>(m);
    const double scale = weight_ / (2.0 * sigma2);
    double entropy = 0.0;
    std::vector<double>& logq = logq_;
    logq.resize(m);
    for (std::size_t j = 0; j < m; ++j) {
      double top = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < m; ++i) {
        double dist = 0.0;
        for (std::size_t k = 0; k < points.size(); ++k) {
          const double e = mu_[i * points.size() + k] - mu_[j * points.size() + k];
          dist += e * e;
        }
        logq[i] = -scale * dist;
        top = std::max(top, logq[i]);
      }
      double z = 0.0;
      for (std::size_t i = 0; i < m; ++i) z += std::exp(logq[i] - top);
      const double log_z = top + std::log(z);
      double h = 0.0;
      for (std::size_t i = 0; i < m; ++i) {
        const double lq = logq[i] - log_z;
        h -= std::exp(lq) * lq;
      }
      entropy += h;
    }
    return std::log(static_cast<double>(m)) - entropy / static_cast<double>(m);
  }

  // The path from the robot to `goal` down the wavefront (8-connected, cell centres), sampled
  // every bin_m of its length up to lookahead_m; `length` is the sampled length.
  std::vector<Vec2> sample_path(const Vec2& goal, double& length) const {
    const world::GridGeometry& g = planner_.geometry();
    std::vector<Vec2> cells;
    world::CellIndex c = g.cell_of(goal);
    if (!g.contains(c)) return {};
    if (!std::isfinite(wave_[g.linear(c)])) {
      // Beyond the wavefront: its first lookahead_m leave through the frontier cell that minimises
      // the path to it plus the straight line on (walls beyond the lookahead are not looked at).
      double best = std::numeric_limits<double>::infinity();
      std::size_t exit = 0;
      for (const std::size_t f : frontier_) {
        const double v = wave_[f] + (g.centre_of({static_cast<int>(f % g.width), static_cast<int>(f / g.width)}) - goal).norm();
        if (v < best) best = v, exit = f;
      }
      if (!std::isfinite(best)) return {};
      c = {static_cast<int>(exit % g.width), static_cast<int>(exit / g.width)};
    }
    for (int guard = 0; guard < static_cast<int>(g.size()); ++guard) {
      cells.push_back(g.centre_of(c));
      double here = wave_[g.linear(c)];
      if (here <= 0.0) break;
      world::CellIndex next = c;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const world::CellIndex n{c.x + dx, c.y + dy};
          if (!g.contains(n)) continue;
          const double v = wave_[g.linear(n)];
          if (v < here) here = v, next = n;
        }
      if (next == c) break;
      c = next;
    }
    std::reverse(cells.begin(), cells.end());
    std::vector<Vec2> points;
    length = 0.0;
    double sampled = 0.0;  // length at the last sample point
    for (std::size_t i = 1; i < cells.size(); ++i) {
      length += (cells[i] - cells[i - 1]).norm();
      const bool last = i + 1 == cells.size() || length >= o_.lookahead_m;
      if (length - sampled >= o_.belief.bin_m || (last && length - sampled >= 0.5 * o_.belief.bin_m))
        points.push_back(cells[i]), sampled = length;
      if (last) break;
    }
    return points;
  }

  // The cells holding all but 1e-6 of the belief, for expectations over where the node is.
  void compress(const locate::Posterior& post) {
    mass_points_.clear();
    const double floor = 1e-6 / static_cast<double>(post.grid.size());
    for (int y = 0; y < post.grid.height; ++y)
      for (int x = 0; x < post.grid.width; ++x) {
        const double p = post.cell_probability[post.grid.linear({x, y})];
        if (p > floor) mass_points_.push_back({post.grid.centre_of({x, y}), p});
      }
  }
  // E|x - node| (horizontal) under the belief.
  double expected_distance(const Vec2& x) const {
    double sum = 0.0, mass = 0.0;
    for (const auto& [c, p] : mass_points_) sum += p * (c - x).norm(), mass += p;
    return mass > 0 ? sum / mass : 0.0;
  }

  Choice explore(const locate::Posterior& post, const Vec2& here) {
    draw_hypotheses(post);
    weight_ = post.bins > 0 ? post.evidence_weight : 1.0;
    wave_ = planner_.distances_from(here, o_.lookahead_m + 1.0);
    frontier_.clear();
    for (std::size_t i = 0; i < wave_.size(); ++i)
      if (std::isfinite(wave_[i]) && wave_[i] >= o_.lookahead_m) frontier_.push_back(i);
    std::vector<Vec2> goals;
    auto consider = [&](const Vec2& p) {
      const auto q = planner_.nearest_reachable(p, here);
      if (!q || (*q - here).norm() < 0.5 * o_.replan_m) return;
      for (const Vec2& g : goals)
        if ((g - *q).norm() < 0.5) return;
      goals.push_back(*q);
    };
    consider(best_);
    for (const Hypothesis& h : hypotheses_) consider(h.position);
    for (int k = 0; k < o_.ring_points; ++k) {
      const double a = 2.0 * std::numbers::pi * k / o_.ring_points;
      consider(here + o_.ring_m * Vec2(std::cos(a), std::sin(a)));
    }
    // The approach term needs E|x - node| under the belief; skipped when it has no weight.
    const bool approach = o_.nats_per_metre > 0.0;
    if (approach) compress(post);
    const double distance_now = approach ? expected_distance(here) : 0.0;
    Choice best;
    for (const Vec2& g : goals) {
      double length = 0.0;
      const std::vector<Vec2> points = sample_path(g, length);
      if (points.empty()) continue;
      const double progress = approach ? distance_now - expected_distance(points.back()) : 0.0;
      const double score = (expected_gain(points) + o_.nats_per_metre * progress) / (length + o_.belief.bin_m);
      if (score > best.score) best.score = score, best.goal = g;
    }
    if (!std::isfinite(best.score)) return best;  // no candidate: nowhere to go
    best.path = plan(here, best.goal);
    return best;
  }

  const SeekObjective& objective_;
  const SearchOptions& o_;
  const SearchMap& map_;
  const world::GridPlanner& planner_;
  robot::Drive& drive_;
  robot::RssiSource& source_;
  Rng& rng_;
  const SearchObserver& observer_;
  locate::Belief belief_;
  locate::WallCounter walls_;
  PathBinner binner_;
  DiscMass disc_;
  std::vector<double> mass_, wave_, mu_, logq_;
  std::vector<Hypothesis> hypotheses_;
  std::vector<std::size_t> frontier_;
  std::vector<std::uint8_t> live_;  // cells the last full posterior kept
  std::vector<std::pair<Vec2, double>> mass_points_;  // wavefront cells at lookahead_m or beyond
  std::vector<robot::RssiReading> readings_;
  Vec2 best_ = Vec2::Zero();
  VecN move_start_ = VecN::Zero(2);
  double move_start_path_m_ = 0.0, path_m_ = 0.0, weight_ = 1.0;
  long packets_ = 0;
  int contacts_ = 0;
};

}  // namespace

SearchResult run_search(const SeekObjective& objective, const SearchOptions& options, const SearchMap& map,
                        robot::Drive& drive, robot::RssiSource& source, Rng& rng, const SearchObserver& observer) {
  options.validate();
  if (map.planner == nullptr) throw Error("run_search: the map has no planner");
  if (drive.dimensions() != 2) throw Error("run_search: a ground robot (2 dimensions) only");
  Searcher searcher(objective, options, map, drive, source, rng, observer);
  return searcher.run();
}

}  // namespace rftaxis::seek
