// rftaxis bench: (1) algorithm quality — every taxis algorithm on the fixed suite of scenarios in
// bench/scenarios/, N episodes each on common random numbers, one table; (2) the generic SA check —
// FDSA vs SPSA vs RDSA on Spall's skewed quartic at equal numbers of loss measurements.
// See docs/bench.md for the columns and the measured numbers.
#include <chrono>
#include <iostream>

#include "bench_flat.hpp"
#include "bench_quartic.hpp"
#include "bench_suite.hpp"
#include "commands.hpp"
#include "data_root.hpp"

namespace rftaxis::cli {
namespace {

struct BenchOptions {
  std::uint64_t runs = 100;
  int threads = 1;
  std::optional<std::uint64_t> seed;
  std::string suite;  ///< empty: bench/scenarios under find_data_root()
  bool json = false, quick = false, skip_quality = false, skip_quartic = false;
  bool flat = false;      ///< also the measured flat (bench/flat), its own tables
  std::string flat_suite; ///< empty: bench/flat under find_data_root()
  bool rooms = false;      ///< also the rooms class (bench/scenarios/rooms), its own table
  std::string rooms_suite; ///< empty: bench/scenarios/rooms under find_data_root()
};

// The scenario study's options; progress lines name the table (`label`, may be empty).
QualityOptions quality_options(const BenchOptions& o, std::string label) {
  QualityOptions q;
  q.runs = o.runs;
  q.threads = o.threads;
  q.seed = o.seed;
  q.on_row = [label = std::move(label)](const std::string& scenario, const std::string& algorithm) {
    std::cerr << "bench: " << label << scenario << " / " << algorithm << "\n";
  };
  return q;
}

// One scenario table: into the JSON object under `key`, or printed under `title`.
void emit_quality(const BenchOptions& o, nlohmann::json& out, const char* key, const std::string& title,
                  const std::vector<QualityRow>& rows) {
  if (o.json) {
    out[key] = quality_json(rows);
  } else {
    std::cout << "## " << title << " (" << o.runs << " runs per row, same seeds for every algorithm)\n\n";
    print_quality_table(std::cout, rows);
    std::cout << "\n";
  }
}

int run_bench(const BenchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json out;
  if (!o.skip_quality) {
    const QualityOptions q = quality_options(o, "");
    const std::filesystem::path suite =
        o.suite.empty() ? find_data_root("bench/scenarios", "--suite") / "bench/scenarios" : std::filesystem::path(o.suite);
    std::cerr << "bench: suite " << suite.string() << "\n";
    emit_quality(o, out, "quality", "Algorithm quality", run_quality_suite(suite_files(suite), q));
  }
  if (o.flat) {
    const QualityOptions q = quality_options(o, "flat ");
    const std::filesystem::path suite =
        o.flat_suite.empty() ? find_data_root("bench/flat", "--flat-suite") / "bench/flat" : std::filesystem::path(o.flat_suite);
    const auto files = suite_files(suite);
    const auto rows = run_quality_suite(files, q);
    const auto maxima = run_flat_maximum_suite(files, q);
    if (o.json) {
      out["flat"] = quality_json(rows);
      out["flat_maximum"] = flat_maximum_json(maxima);
    } else {
      std::cout << "## The measured flat (radio.survey; " << o.runs << " runs per row): against the anchor\n\n";
      print_quality_table(std::cout, rows);
      std::cout << "\n## The measured flat: against the measured field's maximum\n\n";
      print_flat_maximum_table(std::cout, maxima);
      std::cout << "\n";
    }
  }
  if (o.rooms) {
    const QualityOptions q = quality_options(o, "rooms ");
    const std::filesystem::path suite = o.rooms_suite.empty()
                                            ? find_data_root("bench/scenarios/rooms", "--rooms-suite") / "bench/scenarios/rooms"
                                            : std::filesystem::path(o.rooms_suite);
    emit_quality(o, out, "rooms", "Rooms", run_quality_suite(suite_files(suite), q));
  }
  if (!o.skip_quartic) {
    QuarticOptions q;
    if (o.quick) {
      q.runs = 10;
      q.budgets = {1000, 2000};
      q.fdsa_curve = {1000, 2000, 5000, 10000, 20000};
    }
    std::cerr << "bench: skewed quartic, " << q.runs << " runs per cell\n";
    const auto r = run_quartic_comparison(q);
    if (o.json) {
      out["quartic"] = quartic_json(r);
    } else {
      std::cout << "## Generic SA check\n\n";
      print_quartic_table(std::cout, r);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.json) {
    out["threads"] = o.threads;
    out["wall_s"] = wall;
    std::cout << out.dump(2) << "\n";
  }
  std::cerr << "bench: done in " << wall << " s\n";
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<BenchOptions>();
  auto* sub = app.add_subcommand("bench", "Algorithm quality on the bench suite + FDSA/SPSA/RDSA on Spall's quartic");
  sub->add_option("--runs", opts->runs, "Episodes per scenario and algorithm")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000}))
      ->capture_default_str();
  sub->add_option("--threads", opts->threads, "Worker threads (results identical for any value)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Master seed for every scenario (default: each scenario's own seed)");
  sub->add_option("--suite", opts->suite,
                  "Directory of the bench scenarios (default: the installed share/rftaxis/bench/scenarios, "
                  "else the source tree's bench/scenarios, else ./bench/scenarios)");
  sub->add_flag("--json", opts->json, "Print one JSON object instead of the Markdown tables");
  sub->add_flag("--quick", opts->quick, "Smaller quartic study (10 runs, budgets 1000 and 2000): for CI");
  sub->add_flag("--no-quality", opts->skip_quality, "Skip the scenario suite");
  sub->add_flag("--no-quartic", opts->skip_quartic, "Skip the skewed-quartic study");
  sub->add_flag("--flat", opts->flat, "Also the measured Kolakowski flat (bench/flat, radio.survey): its own tables");
  sub->add_option("--flat-suite", opts->flat_suite, "Directory of the flat's scenarios (default: bench/flat)");
  sub->add_flag("--rooms", opts->rooms,
                "Also the rooms class (bench/scenarios/rooms: nodes on walls, in corners, behind doors): its own table");
  sub->add_option("--rooms-suite", opts->rooms_suite, "Directory of the rooms scenarios (default: bench/scenarios/rooms)");
  sub->callback([opts, &exit_code] { exit_code = run_bench(*opts); });
}

}  // namespace rftaxis::cli
