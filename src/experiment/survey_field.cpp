#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "rftaxis/calibrate/law_fit.hpp"
#include "rftaxis/calibrate/semivariogram.hpp"
#include "rftaxis/calibrate/survey.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/survey_field.hpp"
#include "rftaxis/io/survey_csv.hpp"
#include "survey_field_reader.hpp"

namespace rftaxis::experiment::detail {

SurveyFieldSpec read_survey_spec(const MapReader& r) {
  SurveyFieldSpec spec;
  spec.file = r.text("file");
  spec.nodes_file = r.text("nodes");
  spec.neighbours = r.integer("neighbours", spec.neighbours);
  r.check("neighbours", spec.neighbours >= 1 && spec.neighbours <= 1024, "must be in [1, 1024]");
  spec.grid_m = r.number("grid_m", spec.grid_m);
  r.check("grid_m", spec.grid_m >= 0.01 && spec.grid_m <= 5.0, "must be in [0.01, 5] m");
  spec.reference_distance_m = r.number("reference_distance_m", spec.reference_distance_m);
  r.check("reference_distance_m", spec.reference_distance_m > 0.0, "must be > 0 m");
  spec.min_distance_m = r.number("min_distance_m", spec.min_distance_m);
  r.check("min_distance_m", spec.min_distance_m > 0.0, "must be > 0 m");
  spec.max_lag_m = r.number("max_lag_m", spec.max_lag_m);
  r.check("max_lag_m", spec.max_lag_m >= 0.0, "must be >= 0 m (0: half the survey's diagonal)");
  spec.bin_width_m = r.number("bin_width_m", spec.bin_width_m);
  r.check("bin_width_m", spec.bin_width_m > 0.0, "must be > 0 m");
  r.finish();
  return spec;
}

namespace {

std::filesystem::path beside(const Scenario& s, const std::string& name) {
  std::filesystem::path file(name);
  if (file.is_relative() && !s.source.empty() && s.source.front() != '<')
    file = std::filesystem::path(s.source).parent_path() / file;
  return file;
}

// Everything build_fields reads besides the files' bytes: equal keys, equal fields.
std::string cache_key(const Scenario& s, const std::filesystem::path& survey_file, const std::filesystem::path& nodes_file) {
  const SurveyFieldSpec& spec = *s.survey;
  std::ostringstream k;
  k << survey_file.string() << '\n' << nodes_file.string() << '\n' << spec.neighbours << ' ' << round_trip(spec.grid_m)
    << ' ' << round_trip(spec.reference_distance_m) << ' ' << round_trip(spec.min_distance_m) << ' '
    << round_trip(spec.max_lag_m) << ' ' << round_trip(spec.bin_width_m) << '\n';
  for (int i = 0; i < 2; ++i) k << round_trip(s.world.bounds_min[i]) << ' ' << round_trip(s.world.bounds_max[i]) << ' ';
  for (const auto& n : s.channel.nodes)
    k << '\n' << n.name << ' ' << round_trip(n.position.x()) << ' ' << round_trip(n.position.y()) << ' '
      << round_trip(n.position.z());
  return k.str();
}

SurveyFieldCache::Entry build_fields(const MapReader& r, const Scenario& s, const std::filesystem::path& survey_file,
                                     const std::filesystem::path& nodes_file) {
  const SurveyFieldSpec& spec = *s.survey;
  SurveyFieldCache::Entry out;
  const io::SurveyCsv csv = io::read_survey_csv(survey_file);
  const auto positions = io::read_node_positions_csv(nodes_file);
  for (const auto& row : csv.rows)
    if (row.position.x() < s.world.bounds_min.x() || row.position.x() > s.world.bounds_max.x() ||
        row.position.y() < s.world.bounds_min.y() || row.position.y() > s.world.bounds_max.y())
      throw ConfigError(csv.file, row.line, row.position.x() < s.world.bounds_min.x() || row.position.x() > s.world.bounds_max.x() ? "x_m" : "y_m",
                        "reading outside world.bounds of " + s.source);
  // The scenario's nodes that the survey has, with their 3-D positions from the node file.
  std::vector<io::NodePosition> used;
  std::vector<std::size_t> scenario_index;
  for (std::size_t i = 0; i < s.channel.nodes.size(); ++i) {
    const auto& n = s.channel.nodes[i];
    if (std::find(csv.nodes.begin(), csv.nodes.end(), n.name) == csv.nodes.end()) {
      out.notes.push_back("radio.survey: node '" + n.name + "' is not in " + survey_file.string() +
                        ": its field is the synthetic model (path loss, walls, shadowing, fading)");
      continue;
    }
    const auto p = std::find_if(positions.begin(), positions.end(), [&](const io::NodePosition& q) { return q.name == n.name; });
    if (p == positions.end())
      throw ConfigError(nodes_file.string(), 0, "node", "node '" + n.name + "' of the survey and the scenario has no position here");
    if ((p->position.head<2>() - n.position.head<2>()).norm() > 0.01)
      throw ConfigError(s.source, 0, "nodes[" + std::to_string(i) + "].position",
                        "node '" + n.name + "' is at (" + std::to_string(n.position.x()) + ", " + std::to_string(n.position.y()) +
                            "), the survey's node file puts it at (" + std::to_string(p->position.x()) + ", " +
                            std::to_string(p->position.y()) + ") (" + nodes_file.string() + ":" + std::to_string(p->line) + ")");
    used.push_back(*p);
    scenario_index.push_back(i);
  }
  if (used.empty()) r.fail("file", "the survey has none of the scenario's nodes");
  // Keep only the rows of the nodes used (the survey may hold others).
  io::SurveyCsv mine = csv;
  mine.rows.clear();
  for (const auto& row : csv.rows)
    if (std::any_of(used.begin(), used.end(), [&](const io::NodePosition& p) { return p.name == csv.nodes[row.node]; }))
      mine.rows.push_back(row);
  const calibrate::Survey survey = calibrate::make_survey(mine, used, nodes_file.string());
  calibrate::LawOptions law{spec.reference_distance_m, spec.min_distance_m};
  calibrate::SemivariogramOptions so{spec.bin_width_m, spec.max_lag_m};
  radio::FieldGrid grid;
  grid.min = s.world.bounds_min.head<2>();
  grid.max = s.world.bounds_max.head<2>();
  grid.cell_m = spec.grid_m;
  out.measured.assign(s.channel.nodes.size(), nullptr);
  for (std::size_t k = 0; k < survey.nodes.size(); ++k) {
    const auto& node = survey.nodes[k];
    const auto pr = calibrate::node_problem(node, law);
    const auto fit = calibrate::ols(pr.X, pr.y);
    const auto bins = calibrate::empirical_semivariogram(pr.position, fit.residuals, pr.group, so);
    const auto v = calibrate::fit_exponential(bins);
    double height = 0.0;
    std::vector<Vec3> where;
    for (const auto& rd : node.readings) where.push_back(rd.position), height += rd.position.z();
    height /= static_cast<double>(node.readings.size());
    radio::MeasuredLaw ml{fit.beta[0], fit.beta[1], law.reference_distance_m, law.min_distance_m, node.position, height};
    radio::LocalKriging kriging(where, std::vector<double>(fit.residuals.data(), fit.residuals.data() + fit.residuals.size()),
                                {v.model.sigma_db(), v.model.range_m, v.model.nugget_sd_db()}, {spec.neighbours, 0.0});
    auto field = std::make_shared<const radio::MeasuredField>(ml, std::move(kriging), grid);
    // Issue 26: what the fit and the kriging could not do, said at load, naming the node.
    if (!v.message.empty())
      out.notes.push_back("radio.survey: node '" + node.name + "': its residuals' semivariogram is degenerate (" +
                          v.message + "): kriged with the range held there, " + round_trip(v.model.range_m) +
                          " m; its field is the fitted law plus that kriging");
    if (field->failed_points() > 0)
      out.notes.push_back("radio.survey: node '" + node.name + "': kriging failed at " +
                          std::to_string(field->failed_points()) + " of " + std::to_string(field->grid_points()) +
                          " grid points (the system could not be solved): there its field is the fitted law alone");
    out.measured[scenario_index[k]] = field;
    out.nodes.push_back({node.name, node.readings.size(), fit.beta[0], fit.beta[1], v.model.sigma_db(), v.model.range_m,
                         v.model.nugget_sd_db(), field});
  }
  return out;
}

}  // namespace

void attach_survey_fields(const MapReader& r, Scenario& s, SurveyFieldCache* cache) {
  const SurveyFieldSpec& spec = *s.survey;
  const auto survey_file = beside(s, spec.file), nodes_file = beside(s, spec.nodes_file);
  if (!std::filesystem::exists(survey_file)) r.fail("file", "no such file: " + survey_file.string());
  if (!std::filesystem::exists(nodes_file)) r.fail("nodes", "no such file: " + nodes_file.string());
  s.inputs.push_back(survey_file);
  s.inputs.push_back(nodes_file);
  const auto build = [&] { return build_fields(r, s, survey_file, nodes_file); };
  const std::shared_ptr<const SurveyFieldCache::Entry> entry =
      cache ? cache->get(cache_key(s, survey_file, nodes_file), build)
            : std::make_shared<const SurveyFieldCache::Entry>(build());
  s.channel.measured = entry->measured;
  s.survey_nodes = entry->nodes;
  s.notes.insert(s.notes.end(), entry->notes.begin(), entry->notes.end());
}

}  // namespace rftaxis::experiment::detail

namespace rftaxis::experiment {

std::shared_ptr<const SurveyFieldCache::Entry> SurveyFieldCache::get(const std::string& key,
                                                                     const std::function<Entry()>& build) {
  std::lock_guard lock(mutex_);
  auto& slot = entries_[key];
  if (!slot) {
    try {
      slot = std::make_shared<const Entry>(build());
    } catch (...) {
      entries_.erase(key);
      throw;
    }
  }
  return slot;
}

std::size_t SurveyFieldCache::builds() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace rftaxis::experiment
