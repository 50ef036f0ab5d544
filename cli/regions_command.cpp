// stickslip regions: event curves in two parameters and the labelled region map (Figs. 15, 16).
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "plot.hpp"
#include "scene.hpp"
#include "stickslip/error.hpp"
#include "stickslip/regions.hpp"

namespace stickslip::cli {

namespace {


nlohmann::json regions_json(const RegionMap& m, const std::string& xn, const std::string& yn) {
  nlohmann::json j;
  j["x"] = xn;
  j["y"] = yn;
  j["window"] = {{"x", {m.window.x0, m.window.x1}}, {"y", {m.window.y0, m.window.y1}}};
  j["curves"] = nlohmann::json::array();
  for (const EventCurve& c : m.curves) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : c.points) pts.push_back({p[0], p[1]});
    j["curves"].push_back({{"event", std::string(event_kind_name(c.kind))},
                           {"detail", c.detail},
                           {"between", {c.structure.str(), c.beyond ? c.beyond->str() : "NM"}},
                           {"points", pts},
                           {"ends", {c.ends[0], c.ends[1]}}});
  }
  j["regions"] = nlohmann::json::array();
  for (const RegionLabel& l : m.labels) j["regions"].push_back({{"structure", l.structure}, {"label_at", {l.x, l.y}}});
  j["codim2"] = nlohmann::json::array();
  for (const EventCurve& c : m.curves)
    for (const Codim2Point& p : c.codim2)
      j["codim2"].push_back({{"at", {p.x, p.y}},
                             {"events", {std::string(event_kind_name(p.first)), std::string(event_kind_name(p.second))}},
                             {"detail", p.detail}});
  j["island_lines"] = m.island_lines;
  j["unresolved"] = nlohmann::json::array();
  for (const UnresolvedCell& u : m.unresolved)
    j["unresolved"].push_back({{"x", {u.x0, u.x1}}, {"y", {u.y0, u.y1}}, {"reason", u.reason}});
  if (m.check) {
    nlohmann::json d = nlohmann::json::array();
    for (const auto& x : m.check->disagreements)
      d.push_back({{"at", {x.x, x.y}}, {"predicted", x.predicted}, {"simulated", x.simulated}, {"explanation", x.explanation}});
    j["check"] = {{"points", m.check->points}, {"agree", m.check->agree}, {"rate", m.check->rate()},
                  {"islands_seeded", m.check->islands}, {"disagreements", d}};
  }
  j["time_ms"] = m.time_ms;
  return j;
}

// A log axis with tics at 1, 2 and 5 times the powers of ten inside [lo, hi] (gnuplot's own
// would show one or two over a range of a decade or so).
std::string log_axis(const char* axis, bool log, double lo, double hi) {
  if (!log) return "";
  std::ostringstream os;
  os << "set logscale " << axis << "\nset " << axis << "tics (";
  const char* sep = "";
  for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi; decade *= 10.0)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade >= lo * (1 - 1e-12) && m * decade <= hi * (1 + 1e-12)) {
        os << sep << m * decade;
        sep = ", ";
      }
  os << ")\n";
  return os.str();
}

// Cells of a 200 x 140 grid (even in log coordinates where the axis is), each filled with its
// label's colour: rows x, y, x-, x+, y-, y+, rgb. Returns the plot clause.
std::string fill_cells(const RegionMap& m, PlotData& fill) {
  StructureColours colours;  // the same colour for a structure in every map (plot.hpp)
  const Window& w = m.window;
  const int nx = 200, ny = 140;
  auto at = [](double a, double b, double f, bool log) { return log ? a * std::pow(b / a, f) : a + f * (b - a); };
  std::map<std::string, unsigned> colour;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = at(w.x0, w.x1, (i + 0.5) / nx, w.log_x()), y = at(w.y0, w.y1, (j + 0.5) / ny, w.log_y());
      const auto set = m.structures_at(x, y);
      if (set.empty()) continue;  // undecided: left white
      std::string key;
      for (const std::string& l : set) key += (key.empty() ? "" : " or ") + l;
      auto it = colour.find(key);
      if (it == colour.end()) {
        const unsigned c = key == "NM" ? 0xe4e4e4u : colours.fill(key);
        it = colour.emplace(key, c).first;
      }
      fill.rows.push_back({x, y, at(w.x0, w.x1, double(i) / nx, w.log_x()), at(w.x0, w.x1, (i + 1.0) / nx, w.log_x()),
                           at(w.y0, w.y1, double(j) / ny, w.log_y()), at(w.y0, w.y1, (j + 1.0) / ny, w.log_y()), double(it->second)});
    }
  if (fill.rows.empty()) return "";
  return "'fill.dat' u 1:2:3:4:5:6:7 w boxxyerror fs solid 1.0 noborder lc rgb variable t '', ";
}

std::string draw(const std::string& path, const RegionMap& m, const std::string& xn, const std::string& yn) {
  std::vector<PlotData> data;
  std::ostringstream plots;
  int i = 0;
  for (const EventCurve& c : m.curves) {
    PlotData d{"c" + std::to_string(i) + ".dat", {}};
    for (const auto& p : c.points) d.rows.push_back({p[0], p[1]});
    data.push_back(d);
    const bool graze = c.kind == EventKind::grazing;
    plots << (i ? ", " : "") << "'" << d.name << "' w l lw 1.6 " << (graze ? "dt 4 lc rgb '#c0392b'" : "lc rgb '#1f4e9c'") << " t ''";
    ++i;
  }
  // The regions filled: the map's label on a grid of cells, a colour per structure.
  PlotData fill{"fill.dat", {}};
  const std::string fill_plot = fill_cells(m, fill);
  data.push_back(fill);
  PlotData cd{"codim2.dat", {}};
  for (const EventCurve& c : m.curves)
    for (const Codim2Point& p : c.codim2) cd.rows.push_back({p.x, p.y});
  if (cd.rows.empty()) cd.rows.push_back({NAN, NAN});
  data.push_back(cd);
  std::ostringstream gp;
  const Window& w = m.window;
  gp << gnuplot_terminal(path, 1400, 1000)
     << gnuplot_output()
     << "set title " << gnuplot_quote("regions of periodic motions in (" + xn + ", " + yn + "): event curves by continuation") << "\n"
     << log_axis("x", w.log_x() && w.x1 / w.x0 > 10, w.x0, w.x1) << log_axis("y", w.log_y() && w.y1 / w.y0 > 10, w.y0, w.y1)
     << "set xrange [" << w.x0 << ":" << w.x1
     << "]\nset yrange [" << w.y0 << ":" << w.y1 << "]\nset xlabel '" << xn << "'\nset ylabel '" << yn << "'\nset grid\n"
     << "set key above\n";
  // One label per structure and line, thinned so that labels do not pile up.
  std::vector<RegionLabel> shown;
  for (const RegionLabel& l : m.labels) {
    bool close = false;
    for (const RegionLabel& s : shown) {
      const double dx = w.log_x() ? std::log(l.x / s.x) / std::log(w.x1 / w.x0) : (l.x - s.x) / (w.x1 - w.x0);
      const double dy = w.log_y() ? std::log(l.y / s.y) / std::log(w.y1 / w.y0) : (l.y - s.y) / (w.y1 - w.y0);
      close = close || (s.structure == l.structure && std::hypot(dx, dy) < 0.12) || std::hypot(dx, dy) < 0.03;
    }
    if (close) continue;
    shown.push_back(l);
    gp << "set label " << gnuplot_quote(l.structure == "NM" ? "NM" : "P_{" + l.structure + "}") << " at " << l.x << "," << l.y
       << " center font ',9' front\n";
  }
  gp << "plot " << fill_plot << plots.str() << (i ? ", " : "") << "'codim2.dat' w p pt 7 ps 1 lc rgb 'black' t 'codimension-two points', "
     << "1/0 w l lw 1.6 lc rgb '#1f4e9c' t 'sliding bifurcations (stick onset, vanishing; flight vanishing)', "
     << "1/0 w l lw 1.6 dt 4 lc rgb '#c0392b' t 'grazing bifurcations'\n";
  return run_gnuplot(gp.str(), data, path);
}

class Regions : public Command {
 public:
  explicit Regions(CLI::App& app) {
    sub_ = app.add_subcommand("regions", "event curves in two parameters and the labelled region map (Figs. 15, 16)");
    scene_.add_to(*sub_);
    sub_->add_option("--x", x_, "the horizontal parameter (default omega)");
    sub_->add_option("--y", y_, "the vertical parameter, e.g. A0 or b")->required();
    add_numbers(*sub_, "--xrange", xrange_, 2, "A,B: the window in x")->required();
    add_numbers(*sub_, "--yrange", yrange_, 2, "C,D: the window in y")->required();
    add_integer(*sub_, "--lines", lines_, "atlases along y = const used to seed and label (default 12)");
    add_integer(*sub_, "--columns", columns_, "atlases along x = const that seed curves crossing no line (default 12)");
    add_integer(*sub_, "--check", check_, "simulate at M random points and compare with the map");
    add_integer(*sub_, "--seed", seed_, "of the random check points (default 1)");
    sub_->add_option("--plot", plot_, "draw the region map (PNG)");
    sub_->add_option("--csv", csv_, "write the curves: curve, event, x, y");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    const Param px = parameter_option("regions", "--x", x_), py = parameter_option("regions", "--y", y_);
    if (px != py && overlaps(px, py))
      throw InputError("regions: --x " + x_ + " and --y " + y_ + " set the same parameter (b sets b1 = b and b2 = -b); choose two independent ones");
    const std::vector<double>& xr = xrange_;
    const std::vector<double>& yr = yrange_;
    if (lines_ == 0 && columns_ == 0)
      throw InputError("regions: --lines 0 and --columns 0 leave nothing to map: the curves are seeded from atlases along lines and columns; give at least one");
    const Scene scene = scene_.resolve("regions", {{px, "--x " + x_ + " --xrange " + num(xr[0]) + "," + num(xr[1])},
                                                   {py, "--y " + y_ + " --yrange " + num(yr[0]) + "," + num(yr[1])}});
    RegionsOptions o;
    o.window = Window{px, py, xr[0], xr[1], yr[0], yr[1]};
    o.lines = lines_;
    o.columns = columns_;
    o.check_points = check_;
    o.seed = seed_;
    ProgressReport progress("regions");
    o.progress = progress.callback();
    o.atlas.progress = interrupt_observer();  // each line's and column's atlas stops on Ctrl-C too
    const RegionMap m = map_regions(scene.params, o);
    progress.finish();
    if (interrupted()) return report_interrupted("regions", "after " + std::to_string(m.curves.size()) + " event curves");
    if (!csv_.empty()) {
      OutputFile f(csv_);
      std::ostream& out = f.stream();
      out.precision(12);
      out << "curve,event,between," << x_ << ',' << y_ << '\n';
      for (std::size_t i = 0; i < m.curves.size(); ++i)
        for (const auto& p : m.curves[i].points)
          out << i << ',' << event_kind_name(m.curves[i].kind) << ",\"" << m.curves[i].structure.str() << " | "
              << (m.curves[i].beyond ? m.curves[i].beyond->str() : "NM") << "\"," << p[0] << ',' << p[1] << '\n';
      f.commit();
    }
    if (!plot_.empty()) {
      const std::string why = draw(plot_, m, x_, y_);
      if (interrupted()) return report_interrupted("regions", "while drawing");
      if (!why.empty()) {
        std::cerr << "stickslip regions: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    // Nothing found: neither a curve nor a label (a window where every atlas came back empty).
    const bool empty = m.curves.empty() && m.labels.empty();
    if (scene_.json()) {
      std::cout << with_provenance(regions_json(m, x_, y_), scene.params, options_json(o)).dump(2) << '\n';
      return empty ? nothing_mapped() : 0;
    }
    std::size_t codim2 = 0;
    for (const EventCurve& c : m.curves) codim2 += c.codim2.size();
    std::cout << "regions in (" << x_ << ", " << y_ << ") over [" << num(xr[0]) << ", " << num(xr[1]) << "] x [" << num(yr[0])
              << ", " << num(yr[1]) << "]: " << m.curves.size() << " event curves, " << codim2 << " codimension-two points, "
              << m.lines.size() << " atlas lines, " << m.column_values.size() << " columns, " << fixed(m.time_ms, 0) << " ms\n";
    for (const EventCurve& c : m.curves)
      std::cout << "  " << event_kind_name(c.kind) << " between " << c.structure.str() << " and "
                << (c.beyond ? c.beyond->str() : "NM") << ": " << c.points.size() << " points from (" << num(c.points.front()[0], 6)
                << ", " << num(c.points.front()[1], 6) << ") to (" << num(c.points.back()[0], 6) << ", "
                << num(c.points.back()[1], 6) << ")\n";
    if (m.island_lines > 0)
      std::cout << m.island_lines << " atlas lines through NM cells where the simulator found a periodic motion (islands)\n";
    for (const UnresolvedCell& u : m.unresolved)
      std::cout << "  unresolved: [" << num(u.x0, 6) << ", " << num(u.x1, 6) << "] x [" << num(u.y0, 6) << ", " << num(u.y1, 6)
                << "]: " << u.reason << '\n';
    if (m.check) {
      std::cout << "check: " << m.check->agree << " of " << m.check->points << " random points agree ("
                << fixed(100.0 * m.check->rate(), 1) << "%)\n";
      for (const auto& d : m.check->disagreements)
        std::cout << "  at (" << num(d.x, 6) << ", " << num(d.y, 6) << "): map " << d.predicted << ", simulator " << d.simulated
                  << ": " << d.explanation << '\n';
    }
    return empty ? nothing_mapped() : 0;
  }

  int nothing_mapped() const {
    std::cerr << "stickslip regions: nothing mapped: no atlas line or column found a branch or a stretch without contact in the window\n";
    return 1;
  }

 private:
  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  std::string x_ = "omega", y_, plot_, csv_;
  std::vector<double> xrange_, yrange_;
  int lines_ = 12, columns_ = 12, check_ = 0;
  unsigned seed_ = 1;
};

}  // namespace

std::unique_ptr<Command> add_regions(CLI::App& app) { return std::make_unique<Regions>(app); }

}  // namespace stickslip::cli
