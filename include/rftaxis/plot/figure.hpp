#pragma once
// Pictures, drawn by gnuplot (Debian gnuplot-nox; pngcairo/svg/pdfcairo terminals).
// Each render writes, beside the image, the data (.dat) and the gnuplot script (.gp) it used,
// so a figure can be restyled and re-rendered by hand: `gnuplot figure.gp`.
// The terminal follows the image's extension: .png, .svg or .pdf.
#include <filesystem>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::plot {

struct Series {
  std::string title;  ///< Legend entry; empty = not in the legend.
  std::vector<double> x, y;
  std::string style = "lines";  ///< gnuplot style: lines, points, linespoints, ...
  std::string spec;             ///< Extra gnuplot spec, e.g. "lw 2 lc rgb '#d62728'".
  /// Optional third column (same length as x): plotted `using 1:2:3`, e.g. with spec "lc palette"
  /// for points coloured by value, or style "filledcurves" for a band between y and z.
  std::vector<double> z = {};
};

struct XYPlot {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  int width_px = 1200, height_px = 600;
  /// Extra gnuplot commands before `plot`, e.g. "set logscale x", "set size ratio -1",
  /// "set cbrange [-10:10]", "set cblabel 'dB'".
  std::vector<std::string> settings = {};
};

struct Marker {
  Vec2 position = Vec2::Zero();
  std::string label;
  std::string spec = "pt 2 ps 3 lw 3 lc rgb 'red'";  ///< Red cross by default (a node).
};

struct Segment {
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();
};

/// A scalar field on a regular grid (row-major, y outer), with walls, markers and paths on top.
struct Heatmap {
  std::string title, xlabel = "x [m]", ylabel = "y [m]", cblabel;
  double x0 = 0, y0 = 0, dx = 1, dy = 1;  ///< Centre of cell (0,0) and spacing [m].
  int nx = 0, ny = 0;
  std::vector<double> values;  ///< nx * ny values.
  std::vector<Segment> walls;       ///< walls that block the robot (and attenuate): solid black
  std::vector<Segment> partitions;  ///< radio-only walls (the robot passes): dashed grey
  std::vector<Segment> obstacles;   ///< other obstacles (a map's blocked cells' outlines): dark grey
  std::vector<Marker> markers;
  std::vector<Series> paths;  ///< Drawn over the map (trajectories).
  int width_px = 1100, height_px = 800;
};

/// Renders; throws rftaxis::Error if gnuplot is missing or fails.
void render(const XYPlot& plot, const std::filesystem::path& image);
void render(const Heatmap& map, const std::filesystem::path& image);

/// Runs gnuplot on a script file; throws with gnuplot's exit status on failure.
void run_gnuplot(const std::filesystem::path& script);
/// The `set terminal` line for an image path (by extension).
std::string terminal_for(const std::filesystem::path& image, int width_px, int height_px);

}  // namespace rftaxis::plot
