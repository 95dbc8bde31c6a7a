#include "rftaxis/plot/figure.hpp"

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <sys/wait.h>

#include "rftaxis/core/error.hpp"

namespace rftaxis::plot {
namespace {

std::filesystem::path with_suffix(const std::filesystem::path& image, const std::string& suffix) {
  std::filesystem::path p = image;
  p.replace_extension(suffix);
  return p;
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

void write_series_block(std::ofstream& out, const Series& s) {
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    out << s.x[i] << ' ' << s.y[i];
    if (i < s.z.size()) out << ' ' << s.z[i];
    out << '\n';
  }
  out << "\n\n";  // gnuplot data block separator (index)
}

std::ofstream open_or_throw(const std::filesystem::path& p) {
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p);
  if (!out) throw Error("cannot write " + p.string());
  out << std::setprecision(10);
  return out;
}

}  // namespace

std::string terminal_for(const std::filesystem::path& image, int width_px, int height_px) {
  const std::string ext = image.extension().string();
  std::ostringstream t;
  if (ext == ".svg") {
    t << "set terminal svg size " << width_px << "," << height_px << " dynamic enhanced font 'Sans,12'";
  } else if (ext == ".pdf") {
    t << "set terminal pdfcairo size " << width_px / 100.0 << "in," << height_px / 100.0 << "in enhanced font 'Sans,10'";
  } else if (ext == ".png") {
    t << "set terminal pngcairo size " << width_px << "," << height_px << " enhanced font 'Sans,12'";
  } else {
    throw Error("unsupported image type '" + ext + "' for " + image.string() + " (use .png, .svg or .pdf)");
  }
  return t.str();
}

void run_gnuplot(const std::filesystem::path& script) {
  const std::string cmd = "gnuplot " + quoted(script.string()) + " 2>" + quoted(script.string() + ".log");
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::ifstream log(script.string() + ".log");
    std::stringstream ss;
    ss << log.rdbuf();
    const std::string hint = (WIFEXITED(rc) && WEXITSTATUS(rc) == 127)
                                 ? " (gnuplot not found: run scripts/install-deps.sh to install gnuplot-nox)"
                                 : "";
    throw Error("gnuplot failed on " + script.string() + hint + ": " + ss.str());
  }
  std::filesystem::remove(script.string() + ".log");
}

void render(const XYPlot& plot, const std::filesystem::path& image) {
  const auto dat = with_suffix(image, ".dat"), gp = with_suffix(image, ".gp");
  {
    auto out = open_or_throw(dat);
    for (const Series& s : plot.series) write_series_block(out, s);
  }
  auto g = open_or_throw(gp);
  g << terminal_for(image, plot.width_px, plot.height_px) << "\n"
    << "set output " << quoted(image.string()) << "\n"
    << "set title " << quoted(plot.title) << " noenhanced\n"
    << "set xlabel " << quoted(plot.xlabel) << "\nset ylabel " << quoted(plot.ylabel) << "\n"
    << "set grid\nset key outside right top box opaque\n";
  for (const std::string& line : plot.settings) g << line << "\n";
  g << "plot ";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const Series& s = plot.series[i];
    g << (i ? ", \\\n     " : "") << quoted(dat.string()) << " index " << i << (s.z.empty() ? " using 1:2" : " using 1:2:3")
      << " with " << s.style << ' '
      << s.spec << ' ' << (s.title.empty() ? "notitle" : "title " + quoted(s.title) + " noenhanced");
  }
  g << "\n";
  g.close();
  run_gnuplot(gp);
}

void render(const Heatmap& map, const std::filesystem::path& image) {
  if (map.nx <= 0 || map.ny <= 0 || map.values.size() != static_cast<std::size_t>(map.nx) * map.ny)
    throw Error("heatmap: values do not match the grid size");
  const auto dat = with_suffix(image, ".dat"), gp = with_suffix(image, ".gp");
  {
    auto out = open_or_throw(dat);
    for (int iy = 0; iy < map.ny; ++iy) {
      for (int ix = 0; ix < map.nx; ++ix)
        out << map.x0 + ix * map.dx << ' ' << map.y0 + iy * map.dy << ' '
            << map.values[static_cast<std::size_t>(iy) * map.nx + ix] << '\n';
      out << '\n';
    }
    out << "\n";  // index 0 = grid
    for (const Series& s : map.paths) write_series_block(out, s);  // index 1.. = paths
  }
  auto g = open_or_throw(gp);
  const double xmin = map.x0 - map.dx / 2, xmax = map.x0 + (map.nx - 0.5) * map.dx;
  const double ymin = map.y0 - map.dy / 2, ymax = map.y0 + (map.ny - 0.5) * map.dy;
  g << terminal_for(image, map.width_px, map.height_px) << "\n"
    << "set output " << quoted(image.string()) << "\n"
    << "set title " << quoted(map.title) << " noenhanced\n"
    << "set xlabel " << quoted(map.xlabel) << "\nset ylabel " << quoted(map.ylabel) << "\n"
    << "set cblabel " << quoted(map.cblabel) << " noenhanced\n"
    << "set xrange [" << xmin << ":" << xmax << "]\nset yrange [" << ymin << ":" << ymax << "]\n"
    << "set size ratio -1\nset palette rgbformulae 33,13,10\nset key outside bottom center horizontal box opaque\n";
  int object = 1;
  auto draw = [&](const std::vector<Segment>& segments, const char* style) {
    for (const Segment& w : segments)
      g << "set arrow " << object++ << " from " << w.from.x() << "," << w.from.y() << " to " << w.to.x() << ","
        << w.to.y() << " nohead " << style << " front\n";
  };
  draw(map.obstacles, "lw 1.5 lc rgb '#333333'");
  draw(map.partitions, "lw 2 dt 2 lc rgb '#777777'");
  draw(map.walls, "lw 4 lc rgb 'black'");
  g << "plot " << quoted(dat.string()) << " index 0 using 1:2:3 with image notitle";
  for (std::size_t i = 0; i < map.paths.size(); ++i) {
    const Series& s = map.paths[i];
    g << ", \\\n     " << quoted(dat.string()) << " index " << i + 1 << " using 1:2 with " << s.style << ' ' << s.spec
      << ' ' << (s.title.empty() ? "notitle" : "title " + quoted(s.title) + " noenhanced");
  }
  for (const Marker& m : map.markers)
    g << ", \\\n     '+' using (" << m.position.x() << "):(" << m.position.y() << ") every ::0::0 with points "
      << m.spec << ' ' << (m.label.empty() ? "notitle" : "title " + quoted(m.label) + " noenhanced");
  if (!map.walls.empty()) g << ", \\\n     NaN with lines lw 4 lc rgb 'black' title 'walls'";
  if (!map.partitions.empty()) g << ", \\\n     NaN with lines lw 2 dt 2 lc rgb '#777777' title 'radio-only walls'";
  if (!map.obstacles.empty()) g << ", \\\n     NaN with lines lw 1.5 lc rgb '#333333' title 'obstacles (map)'";
  g << "\n";
  g.close();
  run_gnuplot(gp);
}

}  // namespace rftaxis::plot
