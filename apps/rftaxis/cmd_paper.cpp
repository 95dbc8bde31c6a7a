// rftaxis paper: regenerates the paper's figures (PNG + SVG) from the simulator and a claims
// table (theory next to simulation, with tolerances and PASS/FAIL) into --out, with README.md and
// index.html showing both. See docs/paper.md for every scenario, seed and formula. Exits 1 when
// a claim fails (each failure named on stderr), 0 when all pass.
#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "data_root.hpp"
#include "paper_report.hpp"
#include "rftaxis/core/error.hpp"

namespace rftaxis::cli {
namespace {

struct PaperOptions {
  std::string out = "paper";
  std::string root;  ///< empty: find_data_root()
  bool quick = false;
  int threads = 1;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_paper(const PaperOptions& options) {
  PaperOptions o = options;
  // Every file the paper reads, relative to the root (paper_figures.cpp, paper_claims.cpp).
  const std::filesystem::path room = "tests/data/scenarios/multipath_room.yaml";
  if (o.root.empty()) o.root = find_data_root(room, "--root").string();
  for (const std::filesystem::path& need : {room, std::filesystem::path("bench/scenarios/paper_fdsa_steps.yaml")})
    if (!std::filesystem::exists(std::filesystem::path(o.root) / need))
      throw ConfigError(o.root, 0, "--root", "no " + need.string() + " under it");
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  auto progress = [](const std::string& what) { std::cerr << "paper: " << what << "\n"; };
  ReportInfo info;
  info.quick = o.quick;
  info.threads = o.threads;

  auto t0 = std::chrono::steady_clock::now();
  FigureOptions f{dir, o.root, o.quick, progress};
  std::vector<Figure> figures;
  for (auto* make : {&fading_figure, &fdsa_steps_figure, &trajectories_figure, &bridge_figure}) {
    figures.push_back(make(f));
    progress("wrote " + (dir / (figures.back().name + ".png")).string() + " and .svg");
  }
  for (const Figure& fig : continuous_tradeoff_figures(f)) figures.push_back(fig);
  figures.push_back(continuous_vs_fdsa_figure(f));
  progress("wrote the continuous-taxis figures (fig5a, fig5b, fig6)");
  info.figures_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  ClaimsOptions c{o.root, o.quick, o.threads, [&](const std::string& what) { progress("claim: " + what); }};
  const std::vector<Claim> claims = compute_claims(c);
  info.claims_s = seconds_since(t0);

  write_claims_file(dir / "claims.md", claims, info);
  write_readme(dir / "README.md", figures, claims, info);
  write_index_html(dir / "index.html", figures, claims, info);
  int passed = 0, number = 0;
  for (const auto& claim : claims) {
    ++number;
    if (claim.pass) {
      ++passed;
    } else {
      std::cerr << "paper: claim " << number << " FAILS: " << claim.claim << "\n  theory: " << claim.theory
                << "\n  simulation: " << claim.simulation << "\n  tolerance: " << claim.tolerance << "\n";
    }
  }
  std::cout << "paper done: " << figures.size() << " figures, " << passed << " of " << claims.size()
            << " claims pass -> " << (dir / "README.md").string() << "\n";
  return passed == static_cast<int>(claims.size()) ? 0 : 1;  // a failed claim is a runtime failure
}

}  // namespace

void add_paper_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<PaperOptions>();
  auto* sub = app.add_subcommand("paper", "Regenerate the paper's figures and the claims table from the simulator");
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->add_option("--root", opts->root,
                  "Directory holding bench/scenarios/ and tests/data/scenarios/ (default: the installed "
                  "share/rftaxis, else the source tree, else the working directory)");
  sub->add_flag("--quick", opts->quick, "Fewer repetitions and coarser maps (well under a minute; for CI)");
  sub->add_option("--threads", opts->threads, "Worker threads for the Monte Carlo claims")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->callback([opts, &exit_code] { exit_code = run_paper(*opts); });
}

}  // namespace rftaxis::cli
