#include "rftaxis/radio/shadowing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/radio/fast_math.hpp"

namespace rftaxis::radio {
namespace {

// sum_m cos(k_m . x + phi_m): the cosines element-wise in chunks (vectorised), the whole groups of
// four summed in four lanes (term m into lane m mod 4, combined as (l0 + l1) + (l2 + l3)), then the
// m mod 4 remaining terms in order: the same bits at any SIMD width. Planar: z is 0 and its term
// is left out, which gives the same bits (k z is a signed zero, and (a + 0) + phi = a + phi).
template <bool Planar>
[[gnu::always_inline]] inline double sum_cosines(const double* kx, const double* ky, const double* kz,
                                                 const double* phase, std::size_t m, double x, double y, double z) {
  const auto theta = [&](std::size_t w) {
    if constexpr (Planar) return kx[w] * x + ky[w] * y + phase[w];
    return kx[w] * x + ky[w] * y + kz[w] * z + phase[w];
  };
  constexpr std::size_t kChunk = 64;
  const std::size_t whole = m / 4 * 4;
  Lanes4 acc = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t b0 = 0; b0 < whole; b0 += kChunk) {
    const std::size_t n = std::min(kChunk, whole - b0);
    double term[kChunk];
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0.0, c = 0.0;
      fast_sincos(theta(b0 + i), s, c);
      term[i] = c;
    }
    for (std::size_t i = 0; i < n; i += 4) {
      Lanes4 t;
      load4(t, term + i);
      acc += t;
    }
  }
  double sum = combine4(acc);
  for (std::size_t i = whole; i < m; ++i) {
    double s = 0.0, c = 0.0;
    fast_sincos(theta(i), s, c);
    sum += c;
  }
  return sum;
}

// row[i] += cos a_i cos b - sin a_i sin b: one component's term along a grid line (element-wise, the
// same bits at any width).
RFTAXIS_SIMD_CLONES
void add_grid_term(const double* cos_a, const double* sin_a, double cos_b, double sin_b, double* row, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) row[i] += cos_a[i] * cos_b - sin_a[i] * sin_b;
}

// The probes' sums: sum_m cos(t_m +- d_{m,i}) = sum_m cos t_m cos d -+ sin t_m sin d for each axis i,
// the sines and cosines of t_m element-wise in chunks (vectorised), the sums in four lanes.
RFTAXIS_SIMD_CLONES
void probe_sums(const double* kx, const double* ky, const double* kz, const double* phase, std::size_t m, double x,
                double y, double z, const double* cos_step, const double* sin_step, std::size_t axes, double* plus,
                double* minus) {
  constexpr std::size_t kChunk = 64;
  const std::size_t whole = m / 4 * 4;
  Lanes4 p[3], q[3];
  for (std::size_t a = 0; a < 3; ++a) p[a] = Lanes4{0, 0, 0, 0}, q[a] = Lanes4{0, 0, 0, 0};
  for (std::size_t b0 = 0; b0 < whole; b0 += kChunk) {
    const std::size_t n = std::min(kChunk, whole - b0);
    double cosine[kChunk], sine[kChunk];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t w = b0 + i;
      fast_sincos(kx[w] * x + ky[w] * y + kz[w] * z + phase[w], sine[i], cosine[i]);
    }
    for (std::size_t i = 0; i < n; i += 4) {
      Lanes4 c, s;
      load4(c, cosine + i), load4(s, sine + i);
      for (std::size_t a = 0; a < axes; ++a) {
        Lanes4 cd, sd;
        load4(cd, cos_step + a * m + b0 + i), load4(sd, sin_step + a * m + b0 + i);
        p[a] += c * cd - s * sd;
        q[a] += c * cd + s * sd;
      }
    }
  }
  for (std::size_t a = 0; a < axes; ++a) plus[a] = combine4(p[a]), minus[a] = combine4(q[a]);
  for (std::size_t w = whole; w < m; ++w) {
    double s = 0.0, c = 0.0;
    fast_sincos(kx[w] * x + ky[w] * y + kz[w] * z + phase[w], s, c);
    for (std::size_t a = 0; a < axes; ++a) {
      plus[a] += c * cos_step[a * m + w] - s * sin_step[a * m + w];
      minus[a] += c * cos_step[a * m + w] + s * sin_step[a * m + w];
    }
  }
}

RFTAXIS_SIMD_CLONES
double sum_cosines_3d(const double* kx, const double* ky, const double* kz, const double* phase, std::size_t m,
                      double x, double y, double z) {
  return sum_cosines<false>(kx, ky, kz, phase, m, x, y, z);
}
RFTAXIS_SIMD_CLONES
double sum_cosines_planar(const double* kx, const double* ky, const double* phase, std::size_t m, double x,
                          double y) {
  return sum_cosines<true>(kx, ky, nullptr, phase, m, x, y, 0.0);
}

}  // namespace

void ShadowingSpec::validate() const {
  if (!(std::isfinite(sigma_db) && sigma_db >= 0.0))
    throw Error("sigma_db: must be >= 0, got " + std::to_string(sigma_db));
  if (!(std::isfinite(correlation_m) && correlation_m > 0.0))
    throw Error("correlation_m: must be > 0, got " + std::to_string(correlation_m));
  if (!std::isfinite(min_scale_m) || (min_scale_m > 0.0 && min_scale_m > 10.0 * correlation_m))
    throw Error("min_scale_m: must be <= 10 x correlation_m (or < 0 for the default), got " +
                std::to_string(min_scale_m));
  if (components < 1 || components > 100000)
    throw Error("components: must be in [1, 100000], got " + std::to_string(components));
}

CorrelatedShadowing CorrelatedShadowing::realize(const ShadowingSpec& spec, int dims, Rng& rng) {
  spec.validate();
  CorrelatedShadowing s;
  const auto m = static_cast<std::size_t>(spec.components);
  const double min_scale = spec.effective_min_scale_m();
  const double k_max = min_scale > 0.0 ? 2.0 * kPi / min_scale : 0.0;
  s.kx_.resize(m);
  s.ky_.resize(m);
  s.kz_.resize(m);
  s.phase_.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    // Multivariate Cauchy with scale 1/d_c: Gaussian direction over |N(0,1)|.
    // Rejection keeps |k| <= k_max (the band limit); the accepted k follow the truncated law.
    double zx = 0, zy = 0, zz = 0, scale = 0;
    for (;;) {
      zx = rng.normal();
      zy = rng.normal();
      zz = dims == 3 ? rng.normal() : 0.0;
      const double w = std::abs(rng.normal());
      scale = 1.0 / (spec.correlation_m * std::max(w, 1e-300));
      if (k_max <= 0.0 || std::sqrt(zx * zx + zy * zy + zz * zz) * scale <= k_max) break;
    }
    s.kx_[i] = zx * scale;
    s.ky_[i] = zy * scale;
    s.kz_[i] = zz * scale;
    s.phase_[i] = rng.uniform(0.0, 2.0 * kPi);
    s.k_max_ = std::max(s.k_max_, std::sqrt(s.kx_[i] * s.kx_[i] + s.ky_[i] * s.ky_[i] + s.kz_[i] * s.kz_[i]));
  }
  s.sigma_db_ = spec.sigma_db;
  s.amplitude_db_ = spec.sigma_db * std::sqrt(2.0 / static_cast<double>(m));
  return s;
}

double CorrelatedShadowing::value_db(const Vec3& x) const {
  if (phase_.empty()) return 0.0;
  // |k_m . x + phi_m| <= |k_m| |x| + 2 pi; beyond the fast kernel's range use libm.
  if (!(k_max_ * x.norm() + 2.0 * kPi <= kFastSincosMaxPhase)) return value_db_reference(x);
  if (x.z() == 0.0)  // a ground robot's plane
    return amplitude_db_ * sum_cosines_planar(kx_.data(), ky_.data(), phase_.data(), phase_.size(), x.x(), x.y());
  return amplitude_db_ * sum_cosines_3d(kx_.data(), ky_.data(), kz_.data(), phase_.data(), phase_.size(), x.x(),
                                        x.y(), x.z());
}

void CorrelatedShadowing::values_on_grid_db(std::span<const double> xs, std::span<const double> ys, double z,
                                            std::span<double> out) const {
  const std::size_t nx = xs.size(), ny = ys.size(), m = phase_.size();
  if (out.size() != nx * ny) throw std::invalid_argument("CorrelatedShadowing::values_on_grid_db: out is not xs x ys");
  std::fill(out.begin(), out.end(), 0.0);
  if (m == 0 || nx == 0 || ny == 0) return;
  double x_max = 0.0, yz_max = 0.0;
  for (const double x : xs) x_max = std::max(x_max, std::abs(x));
  for (const double y : ys) yz_max = std::max(yz_max, std::abs(y) + std::abs(z));
  if (!(k_max_ * (x_max + yz_max) + 2.0 * kPi <= kFastSincosMaxPhase)) {  // beyond the fast kernel: point by point
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) out[j * nx + i] = value_db_reference(Vec3(xs[i], ys[j], z));
    return;
  }
  // Per component: cos and sin of k_x x along the x lines, of k_y y + k_z z + phi along the y lines.
  std::vector<double> cos_a(m * nx), sin_a(m * nx), cos_b(m * ny), sin_b(m * ny);
  for (std::size_t c = 0; c < m; ++c) {
    for (std::size_t i = 0; i < nx; ++i) fast_sincos(kx_[c] * xs[i], sin_a[c * nx + i], cos_a[c * nx + i]);
    for (std::size_t j = 0; j < ny; ++j)
      fast_sincos(ky_[c] * ys[j] + kz_[c] * z + phase_[c], sin_b[c * ny + j], cos_b[c * ny + j]);
  }
  for (std::size_t j = 0; j < ny; ++j) {
    double* row = out.data() + j * nx;
    for (std::size_t c = 0; c < m; ++c) {
      const double cb = cos_b[c * ny + j], sb = sin_b[c * ny + j];
      add_grid_term(cos_a.data() + c * nx, sin_a.data() + c * nx, cb, sb, row, nx);
    }
    for (std::size_t i = 0; i < nx; ++i) row[i] *= amplitude_db_;
  }
}

CorrelatedShadowing::ProbeSteps CorrelatedShadowing::probe_steps(double h, int axes) const {
  ProbeSteps s;
  s.h = h;
  s.axes = axes;
  const std::size_t m = phase_.size();
  s.cos_step.resize(static_cast<std::size_t>(axes) * m);
  s.sin_step.resize(s.cos_step.size());
  for (int i = 0; i < axes; ++i)
    for (std::size_t c = 0; c < m; ++c) {
      const double k = i == 0 ? kx_[c] : i == 1 ? ky_[c] : kz_[c];
      s.cos_step[static_cast<std::size_t>(i) * m + c] = std::cos(k * h);
      s.sin_step[static_cast<std::size_t>(i) * m + c] = std::sin(k * h);
    }
  return s;
}

void CorrelatedShadowing::probes_db(const Vec3& x, const ProbeSteps& steps, std::span<double> out) const {
  const auto axes = static_cast<std::size_t>(steps.axes);
  if (axes > 3 || out.size() < 2 * axes)
    throw std::invalid_argument("CorrelatedShadowing::probes_db: 1 to 3 axes, out holding 2 per axis");
  const std::size_t m = phase_.size();
  if (m == 0) {
    std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(2 * axes), 0.0);
    return;
  }
  if (!(k_max_ * (x.norm() + std::abs(steps.h)) + 2.0 * kPi <= kFastSincosMaxPhase)) {  // beyond the fast kernel
    for (std::size_t i = 0; i < axes; ++i) {
      Vec3 e = Vec3::Zero();
      e[static_cast<Eigen::Index>(i)] = steps.h;
      out[2 * i] = value_db_reference(x + e), out[2 * i + 1] = value_db_reference(x - e);
    }
    return;
  }
  std::array<double, 3> plus{}, minus{};
  probe_sums(kx_.data(), ky_.data(), kz_.data(), phase_.data(), m, x.x(), x.y(), x.z(), steps.cos_step.data(),
             steps.sin_step.data(), axes, plus.data(), minus.data());
  for (std::size_t i = 0; i < axes; ++i) out[2 * i] = amplitude_db_ * plus[i], out[2 * i + 1] = amplitude_db_ * minus[i];
}

double CorrelatedShadowing::value_db_reference(const Vec3& x) const {
  double sum = 0.0;
  const std::size_t m = phase_.size();
  for (std::size_t i = 0; i < m; ++i)
    sum += std::cos(kx_[i] * x.x() + ky_[i] * x.y() + kz_[i] * x.z() + phase_[i]);
  return amplitude_db_ * sum;
}

}  // namespace rftaxis::radio
