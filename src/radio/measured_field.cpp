#include "rftaxis/radio/measured_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::radio {

double MeasuredLaw::dbm(const Vec3& x) const {
  const Vec3 at(x.x(), x.y(), survey_height_m);
  return p0_dbm - 10.0 * exponent * std::log10(std::max((at - node).norm(), min_distance_m) / reference_distance_m);
}

void FieldGrid::validate() const {
  if (!(std::isfinite(cell_m) && cell_m > 0.0)) throw Error("survey grid_m: must be > 0, got " + std::to_string(cell_m));
  if (!(max.x() > min.x() && max.y() > min.y())) throw Error("survey grid: max must exceed min");
  if ((max - min).x() / cell_m * (max - min).y() / cell_m > 4e7) throw Error("survey grid: more than 4e7 cells (raise grid_m)");
}

MeasuredField::MeasuredField(const MeasuredLaw& law, LocalKriging kriging, const FieldGrid& grid)
    : law_(law), kriging_(std::move(kriging)), grid_(grid) {
  grid.validate();
  nx_ = static_cast<int>(std::ceil((grid.max.x() - grid.min.x()) / grid.cell_m)) + 1;
  ny_ = static_cast<int>(std::ceil((grid.max.y() - grid.min.y()) / grid.cell_m)) + 1;
  mean_.resize(static_cast<std::size_t>(nx_) * ny_);
  sd_.resize(mean_.size());
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const Vec3 p(grid.min.x() + ix * grid.cell_m, grid.min.y() + iy * grid.cell_m, law.survey_height_m);
      const auto k = kriging_.predict(p);
      const auto i = static_cast<std::size_t>(iy) * nx_ + ix;
      mean_[i] = static_cast<float>(k.mean_db);
      sd_[i] = static_cast<float>(k.sd_db);
      failed_points_ += k.failed ? 1 : 0;
    }
}

double MeasuredField::bilinear(const std::vector<float>& v, const Vec3& x) const {
  const double fx = (x.x() - grid_.min.x()) / grid_.cell_m, fy = (x.y() - grid_.min.y()) / grid_.cell_m;
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= nx_ - 1 && fy <= ny_ - 1)) return std::nan("");
  const int ix = std::min(static_cast<int>(fx), nx_ - 2), iy = std::min(static_cast<int>(fy), ny_ - 2);
  const double tx = fx - ix, ty = fy - iy;
  const auto i = static_cast<std::size_t>(iy) * nx_ + ix;
  const auto n = static_cast<std::size_t>(nx_);
  return (1 - ty) * ((1 - tx) * v[i] + tx * v[i + 1]) + ty * ((1 - tx) * v[i + n] + tx * v[i + n + 1]);
}

double MeasuredField::residual_db(const Vec3& x) const {
  const double r = bilinear(mean_, x);
  return std::isnan(r) ? 0.0 : r;
}

double MeasuredField::posterior_sd_db(const Vec3& x) const {
  const double s = bilinear(sd_, x);
  return std::isnan(s) ? kriging_.covariance().sigma_db : s;
}

KrigingPrediction MeasuredField::residual_exact(const Vec3& x) const {
  return kriging_.predict(Vec3(x.x(), x.y(), law_.survey_height_m));
}

}  // namespace rftaxis::radio
