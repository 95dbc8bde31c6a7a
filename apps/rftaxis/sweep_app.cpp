#include "sweep_app.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/confidence.hpp"
#include "rftaxis/plot/figure.hpp"
#include "simulate_output.hpp"

#ifndef RFTAXIS_VERSION
#define RFTAXIS_VERSION "unknown"
#endif
#ifndef RFTAXIS_GIT_DESCRIBE
#define RFTAXIS_GIT_DESCRIBE "unknown"
#endif

namespace rftaxis::cli {
namespace {

namespace fs = std::filesystem;
using experiment::SweepSpec;
using nlohmann::json;

// A final file, written beside it and renamed into place once complete and synced: a reader (or a
// kill) never sees half of it.
class AtomicFile {
 public:
  explicit AtomicFile(fs::path file) : file_(std::move(file)), tmp_(file_.string() + ".tmp") {
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw Error("cannot write " + tmp_.string());
  }
  std::ostream& stream() { return out_; }
  void commit() {
    out_.close();
    if (!out_) throw Error("cannot write " + tmp_.string());
    const int fd = ::open(tmp_.c_str(), O_RDONLY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
    fs::rename(tmp_, file_);
  }

 private:
  fs::path file_, tmp_;
  std::ofstream out_;
};

void write_file(const fs::path& file, const std::string& bytes) {
  AtomicFile f(file);
  f.stream() << bytes;
  f.commit();
}

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// An axis value (YAML text) as JSON: numbers, booleans, strings and lists as themselves.
json yaml_to_json(const YAML::Node& n) {
  if (n.IsSequence()) {
    json a = json::array();
    for (const auto& item : n) a.push_back(yaml_to_json(item));
    return a;
  }
  if (n.IsMap()) {
    json o = json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = yaml_to_json(kv.second);
    return o;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string& s = n.Scalar();
  if (n.Tag() != "!") {  // unquoted: maybe a number or a boolean
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
    if (s == "true") return true;
    if (s == "false") return false;
  }
  return s;
}

json axis_value_json(const std::string& yaml) { return yaml_to_json(YAML::Load(yaml)); }

// Per point: the streaming summary plus what the intervals need (runs values each).
struct PointStats {
  experiment::MonteCarloSummary summary;
  std::vector<double> reach_ratio, final_error_m, estimate_error_m;
  void add(const experiment::EpisodeResult& r) {
    summary.add(r);
    reach_ratio.push_back(r.reach_ratio());
    final_error_m.push_back(r.final_error_m);
    estimate_error_m.push_back(r.estimate_error_m);
  }
};

json interval_json(const experiment::ConfidenceInterval& c) {
  return json::array({finite_or_null(c.lo), finite_or_null(c.hi)});
}

struct PointRow {
  std::string label;  // algorithm
  std::vector<std::string> values;
  double success = 0, success_lo = 0, success_hi = 0;
  double reach = 0, reach_lo = 0, reach_hi = 0;
};

class Finaliser {
 public:
  Finaliser(const SweepSpec& spec, const SweepOptions& o) : spec_(spec), o_(o), out_(o.out_dir) {}

  void run(const experiment::SweepJournal& journal) {
    AtomicFile episodes_file(out_ / "episodes.csv");  // streamed: memory flat in the episodes
    std::ostream& episodes = episodes_file.stream();
    episodes << "point";
    for (const auto& c : spec_.columns()) episodes << "," << csv_field(c);
    episodes << ",";
    write_episode_header(episodes);
    std::unique_ptr<PointStats> stats;
    std::size_t point = 0;
    std::string prefix;
    journal.for_each([&](std::uint64_t unit, const experiment::EpisodeResult& r) {
      const std::size_t p = static_cast<std::size_t>(unit / spec_.runs);
      if (!stats || p != point) {
        if (stats) finish_point(point, *stats);
        stats = std::make_unique<PointStats>();
        point = p;
        prefix = std::to_string(p);
        for (const auto& o : spec_.point_overrides(p)) prefix += "," + csv_field(o.value);
        prefix += ",";
      }
      stats->add(r);
      episodes << prefix;
      write_episode_row(episodes, r);
    });
    if (stats) finish_point(point, *stats);
    episodes_file.commit();
    write_file(out_ / "summary.csv", summary_csv_.str());
    const json provenance = provenance_json(journal);
    // provenance.json names the command (threads, program); summary.json only what was computed,
    // so it is the same for any --threads and ranks.
    write_file(
        out_ / "summary.json",
        json{{"identity_sha256", provenance["identity_sha256"]}, {"seed", spec_.seed}, {"points", points_json_}}.dump(
            2) +
            "\n");
    write_file(out_ / "provenance.json", provenance.dump(2) + "\n");
    if (!o_.no_figures) figures();
  }

 private:
  void finish_point(std::size_t p, const PointStats& st) {
    const experiment::Scenario s = spec_.point_scenario(p);
    const auto& m = st.summary;
    const std::uint64_t boot_seed = derive_seed(derive_seed(spec_.seed, "sweep bootstrap"), p);
    const auto success = experiment::wilson_interval(m.successes, m.runs);
    const auto half = experiment::wilson_interval(m.estimates_within_half, m.runs);
    const auto reach = experiment::bootstrap_quantile_interval(st.reach_ratio, 0.5, derive_seed(boot_seed, 0));
    const auto final_error = experiment::bootstrap_quantile_interval(st.final_error_m, 0.5, derive_seed(boot_seed, 1));
    const auto estimate_error =
        experiment::bootstrap_quantile_interval(st.estimate_error_m, 0.5, derive_seed(boot_seed, 2));
    json values = json::object();
    std::vector<std::string> texts;
    for (const auto& o : spec_.point_overrides(p)) {
      values[o.path] = axis_value_json(o.value);
      texts.push_back(o.value);
    }
    points_json_.push_back(json{{"point", p},
                                {"values", values},
                                {"summary", summary_json(s, spec_.seed, m)},
                                {"intervals",
                                 {{"confidence", 0.95},
                                  {"success_rate", interval_json(success)},
                                  {"estimate_within_half_radius", interval_json(half)},
                                  {"reach_ratio_median", interval_json(reach)},
                                  {"final_error_m_median", interval_json(final_error)},
                                  {"estimate_error_m_median", interval_json(estimate_error)}}}});
    if (summary_csv_.tellp() == 0) {
      summary_csv_ << "point";
      for (const auto& c : spec_.columns()) summary_csv_ << "," << csv_field(c);
      summary_csv_ << ",algorithm,runs,success_rate,success_lo,success_hi,estimate_within_half_radius,half_lo,half_hi,"
                      "reach_ratio_median,reach_lo,reach_hi,final_error_m_median,final_error_lo,final_error_hi,"
                      "estimate_error_m_median,estimate_error_lo,estimate_error_hi,path_length_m_median,time_s_median,"
                      "packets_median,arrivals,false_arrivals\n";
    }
    char buf[512];
    summary_csv_ << p;
    for (const auto& t : texts) summary_csv_ << "," << csv_field(t);
    const double reach_median = m.reach_ratio.median();
    std::snprintf(buf, sizeof buf,
                  ",%s,%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%"
                  "llu,%llu\n",
                  algorithm_label(s).c_str(), static_cast<unsigned long long>(m.runs), m.success_rate(), success.lo,
                  success.hi, m.fraction(m.estimates_within_half), half.lo, half.hi, reach_median, reach.lo, reach.hi,
                  m.final_error_m.median(), final_error.lo, final_error.hi, m.estimate_error_m.median(),
                  estimate_error.lo, estimate_error.hi, m.path_length_m.median(), m.time_s.median(), m.packets.median(),
                  static_cast<unsigned long long>(m.arrivals), static_cast<unsigned long long>(m.false_arrivals));
    summary_csv_ << buf;
    rows_.push_back(
        {algorithm_label(s), texts, m.success_rate(), success.lo, success.hi, reach_median, reach.lo, reach.hi});
  }

  json provenance_json(const experiment::SweepJournal& journal) const {
    json axes = json::array();
    for (const auto& a : spec_.axes)
      axes.push_back(json{{"keys", a.keys}, {"steps", a.values.size()}, {"numeric", a.numeric}});
    return json{
        {"rftaxis_version", RFTAXIS_VERSION},
        {"git_describe", RFTAXIS_GIT_DESCRIBE},
        {"command", o_.command_line()},
        {"spec", spec_.file},
        {"spec_sha256", experiment::sha256_hex(spec_.text)},
        {"base_scenario", spec_.base_file.empty() ? "<built-in default>" : spec_.base_file},
        {"base_scenario_sha256",
         experiment::sha256_hex(spec_.base_file.empty() ? experiment::default_scenario_yaml() : spec_.base_text)},
        {"identity_sha256", sweep_identity_hash(spec_)},
        {"seed", spec_.seed},
        {"runs_per_point", spec_.runs},
        {"points", spec_.point_count()},
        {"episodes", journal.units()},
        {"axes", axes}};
  }

  // Success rate and median reach ratio against each numeric axis (its first key): one curve per
  // algorithm and combination of the other keys' values (a zipped partner's too), with its 95 %
  // interval as a band.
  void figures() const {
    for (std::size_t a = 0; a < spec_.axes.size(); ++a) {
      if (!spec_.axes[a].numeric) continue;
      const std::string& key = spec_.axes[a].keys.front();
      std::size_t column = 0;
      for (std::size_t i = 0; i < a; ++i) column += spec_.axes[i].keys.size();
      for (int which = 0; which < 2; ++which) {
        std::map<std::string, std::vector<const PointRow*>> curves;
        for (const auto& r : rows_) {
          std::string name = r.label;
          std::size_t c = 0;
          for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
            for (std::size_t k = 0; k < spec_.axes[i].keys.size(); ++k, ++c)
              if ((i != a || k > 0) && spec_.axes[i].keys[k] != "taxis.algorithm" &&
                  spec_.axes[i].keys[k] != "taxis.estimator")
                name += ", " + spec_.axes[i].keys[k] + "=" + r.values[c];
          }
          curves[name].push_back(&r);
        }
        plot::XYPlot fig;
        fig.xlabel = key;
        fig.ylabel =
            which == 0 ? "success rate (95 % Wilson interval)" : "median reach ratio (95 % bootstrap interval)";
        fig.title = (which == 0 ? "success rate against " : "median reach ratio against ") + key;
        fig.settings.push_back("set xlabel noenhanced");
        fig.settings.push_back("set key outside right");
        fig.settings.push_back("set style fill transparent solid 0.2 noborder");
        if (which == 0) fig.settings.push_back("set yrange [0:1.05]");
        int colour = 0;
        static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                         "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
        for (auto& [name, points] : curves) {
          std::stable_sort(points.begin(), points.end(), [&](const PointRow* l, const PointRow* r) {
            return std::stod(l->values[column]) < std::stod(r->values[column]);
          });
          plot::Series band{"", {}, {}, "filledcurves", ""}, line{name, {}, {}, "linespoints", ""};
          const std::string lc = std::string("lc rgb '") + kColours[colour++ % 8] + "'";
          band.spec = lc;
          line.spec = "lw 2 pt 7 " + lc;
          for (const PointRow* r : points) {
            const double x = std::stod(r->values[column]);
            const double y = which == 0 ? r->success : r->reach, lo = which == 0 ? r->success_lo : r->reach_lo,
                         hi = which == 0 ? r->success_hi : r->reach_hi;
            if (!std::isfinite(y)) continue;
            line.x.push_back(x), line.y.push_back(y);
            if (std::isfinite(lo) && std::isfinite(hi)) band.x.push_back(x), band.y.push_back(lo), band.z.push_back(hi);
          }
          if (line.x.empty()) continue;
          if (band.x.size() >= 2) fig.series.push_back(band);
          fig.series.push_back(line);
        }
        if (fig.series.empty()) continue;
        std::string file = key;
        for (char& ch : file)
          if (ch == '.' || ch == '/') ch = '_';
        plot::render(fig, out_ / ((which == 0 ? "success_vs_" : "reach_vs_") + file + ".png"));
      }
    }
  }

  const SweepSpec& spec_;
  const SweepOptions& o_;
  fs::path out_;
  json points_json_ = json::array();
  std::ostringstream summary_csv_;
  std::vector<PointRow> rows_;
};

}  // namespace

void SweepOptions::add_to(CLI::App& app) {
  app.add_option("spec", spec_file, "Sweep spec (YAML, docs/sweep.md)")->required();
  app.add_option("--out", out_dir, "Output folder: journal, episodes.csv, summary.json/csv, provenance.json, figures")
      ->required();
  app.add_option("--threads", threads, "Worker threads (per rank under MPI; results identical for any value)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_flag("--quiet", quiet, "No progress on stderr");
  app.add_flag("--no-figures", no_figures, "Skip the figures");
}

std::string SweepOptions::command_line() const {
  std::string c = program + " " + spec_file + " --out " + out_dir + " --threads " + std::to_string(threads);
  if (no_figures) c += " --no-figures";
  return c;
}

// The build: a resumed sweep must run the same code as the episodes it already holds (issue 26).
constexpr const char* kBuild = "rftaxis " RFTAXIS_VERSION " " RFTAXIS_GIT_DESCRIBE;

std::string sweep_identity_hash(const SweepSpec& spec) {
  return experiment::sha256_hex(spec.identity() + "build " + kBuild + "\n");
}

std::vector<experiment::SweepIdentityItem> sweep_identity_items(const SweepSpec& spec) {
  std::vector<experiment::SweepIdentityItem> items{{"the build", kBuild}};
  for (auto& item : spec.identity_items()) items.push_back(std::move(item));
  return items;
}

std::unique_ptr<experiment::SweepJournal> open_sweep_journal(const SweepSpec& spec, const SweepOptions& o) {
  return std::make_unique<experiment::SweepJournal>(o.out_dir, sweep_identity_hash(spec), spec.episode_count(),
                                                    sweep_identity_items(spec));
}

void finalise_sweep(const SweepSpec& spec, const experiment::SweepJournal& journal, const SweepOptions& o) {
  Finaliser(spec, o).run(journal);
}

void print_sweep_notes(const SweepSpec& spec) {
  for (const auto& note : spec.notes) std::cerr << "note: " << note << "\n";
}

void report_opened_journal(const experiment::SweepJournal& journal, const SweepOptions& o) {
  if (o.quiet) return;
  if (journal.discarded_bytes() > 0)
    std::cerr << "sweep: " << journal.file().string() << ": cut off a torn last line (" << journal.discarded_bytes()
              << " bytes); that episode is redone\n";
  if (journal.done_count() > 0)
    std::cerr << "sweep: resuming, " << journal.done_count() << " of " << journal.units() << " episodes already done\n";
}

void SweepProgress::step() {
  std::lock_guard lock(mutex_);
  ++done_;
  if (!quiet_ && (done_ % std::max<std::uint64_t>(1, total_ / 50) == 0 || done_ == total_))
    std::cerr << "\rsweep: " << done_ << "/" << total_ << " episodes" << (done_ == total_ ? "\n" : "") << std::flush;
}

int run_sweep(const SweepOptions& o) {
  const SweepSpec spec = experiment::load_sweep_spec(o.spec_file);
  print_sweep_notes(spec);
  const std::unique_ptr<experiment::SweepJournal> opened = open_sweep_journal(spec, o);
  experiment::SweepJournal& journal = *opened;
  report_opened_journal(journal, o);
  SweepProgress progress(journal.done_count(), journal.units(), o.quiet);
  experiment::LocalWorkSource source(journal, [&](std::uint64_t) { progress.step(); });
  experiment::SweepEngine(spec).run(source, o.threads);
  finalise_sweep(spec, journal, o);
  return 0;
}

}  // namespace rftaxis::cli
