#include "rftaxis/experiment/field_survey.hpp"

#include <charconv>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/radio/measurement.hpp"

namespace rftaxis::experiment {

std::vector<Vec3> line_points(const Vec3& a, const Vec3& b, double spacing_m) {
  if (!(spacing_m > 0.0)) throw Error("line spacing must be > 0 m");
  const double length = (b - a).norm();
  const auto n = static_cast<std::size_t>(std::floor(length / spacing_m)) + 1;
  if (n > 50'000'000) throw Error("line has too many points; increase the spacing");
  std::vector<Vec3> pts;
  pts.reserve(n);
  const Vec3 dir = length > 0 ? Vec3((b - a) / length) : Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) pts.push_back(a + dir * (static_cast<double>(i) * spacing_m));
  return pts;
}

std::vector<Vec3> grid_points(const WorldSpec& world, double resolution_m, double z_m, int* nx, int* ny) {
  if (!(resolution_m > 0.0)) throw Error("grid resolution must be > 0 m");
  const Vec3 extent = world.bounds_max - world.bounds_min;
  *nx = std::max(1, static_cast<int>(std::floor(extent.x() / resolution_m)));
  *ny = std::max(1, static_cast<int>(std::floor(extent.y() / resolution_m)));
  if (static_cast<double>(*nx) * *ny > 2e7) throw Error("grid has too many points; increase the resolution");
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>(*nx) * *ny);
  for (int iy = 0; iy < *ny; ++iy)
    for (int ix = 0; ix < *nx; ++ix)
      pts.emplace_back(world.bounds_min.x() + (ix + 0.5) * resolution_m,
                       world.bounds_min.y() + (iy + 0.5) * resolution_m, world.dimensions == 3 ? z_m : 0.0);
  return pts;
}

std::vector<Vec3> read_points_csv(const std::filesystem::path& file, int dims) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "--points", "cannot open points file");
  std::string line;
  int line_no = 0;
  std::vector<Vec3> pts;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      if (line.find_first_of("xyzXYZ") != std::string::npos) continue;  // header row
    }
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> values;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        values.push_back(std::stod(cell, &used));
        if (cell.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw ConfigError(file.string(), line_no, "--points", "not a number: '" + cell + "'");
      }
    }
    if (static_cast<int>(values.size()) < 2 || static_cast<int>(values.size()) > 3 ||
        (dims == 3 && values.size() != 3))
      throw ConfigError(file.string(), line_no, "--points",
                        "expected " + std::string(dims == 3 ? "x,y,z" : "x,y[,z]") + " columns");
    pts.emplace_back(values[0], values[1], dims == 3 ? values[2] : 0.0);
  }
  if (pts.empty()) throw ConfigError(file.string(), line_no, "--points", "no points in file");
  return pts;
}

std::vector<FieldRow> survey(const radio::Channel& channel, const radio::MeasurementSpec& measurement,
                             const std::vector<Vec3>& points, const std::vector<std::uint32_t>& nodes,
                             bool measure, std::uint64_t sensor_seed) {
  const radio::Receiver receiver(measurement);
  Rng rng(sensor_seed);
  std::vector<FieldRow> rows;
  rows.reserve(points.size() * nodes.size());
  for (const Vec3& p : points) {
    for (std::uint32_t n : nodes) {
      FieldRow r;
      r.position = p;
      r.node = n;
      r.mean_dbm = channel.mean_dbm(n, p);
      r.received_dbm = r.mean_dbm + channel.fading_db(n, p);
      if (measure) r.measured_dbm = receiver.read_dbm(r.received_dbm, rng);
      rows.push_back(r);
    }
  }
  return rows;
}

void write_csv(std::ostream& out, const radio::Channel& channel, const std::vector<FieldRow>& rows, int dims,
               bool measured) {
  out << "x_m,y_m" << (dims == 3 ? ",z_m" : "") << ",node,mean_dbm,received_dbm" << (measured ? ",measured_dbm" : "")
      << "\n";
  const auto num = [](double v) { return round_trip(v); };
  for (const FieldRow& r : rows) {
    out << num(r.position.x()) << ',' << num(r.position.y());
    if (dims == 3) out << ',' << num(r.position.z());
    out << ',' << channel.node(r.node).name << ',' << num(r.mean_dbm) << ',' << num(r.received_dbm);
    if (measured) out << ',' << (r.measured_dbm ? num(*r.measured_dbm) : "");
    out << '\n';
  }
}

std::string round_trip(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::vector<double> moving_average(const std::vector<double>& s, const std::vector<double>& y, double window_m) {
  std::vector<double> out(y.size(), std::nan(""));
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    while (hi < s.size() && s[hi] <= s[i] + window_m / 2) {
      if (std::isfinite(y[hi])) sum += y[hi], ++count;
      ++hi;
    }
    while (s[lo] < s[i] - window_m / 2) {
      if (std::isfinite(y[lo])) sum -= y[lo], --count;
      ++lo;
    }
    if (count > 0) out[i] = sum / count;
  }
  return out;
}

}  // namespace rftaxis::experiment
