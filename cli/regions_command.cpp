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
#include "plot_regions.hpp"
#include "scene.hpp"
#include "stickslip/error.hpp"
#include "stickslip/region_io.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/run.hpp"

namespace stickslip::cli {

namespace {


class Regions : public Command {
 public:
  explicit Regions(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    sub_->add_option("--x", x_, "the horizontal parameter (default omega)");
    sub_->add_option("--y", y_, "the vertical parameter, e.g. A0 or b (or [regions] y in the scene)");
    add_numbers(*sub_, "--xrange", xrange_, 2, "A,B: the window in x (or [regions] xrange)");
    add_numbers(*sub_, "--yrange", yrange_, 2, "C,D: the window in y (or [regions] yrange)");
    const RegionsOptions d;
    add_integer(*sub_, "--lines", lines_, "atlases along y = const used to seed and label (default " + std::to_string(d.lines) + ")", 0, 200);
    add_integer(*sub_, "--columns", columns_, "atlases along x = const that seed curves crossing no line (default " + std::to_string(d.columns) + ")", 0, 200);
    add_integer(*sub_, "--check", check_, "simulate at M random points and compare with the map", 0, 1000000);
    add_integer(*sub_, "--seed", seed_, "of the random check points (default " + std::to_string(d.seed) + ")");
    add_integer(*sub_, "--threads", threads_, "worker threads for the atlases (default: all hardware threads; the map is the same for any number)", 0, 1024);
    sub_->add_option("--plot", plot_, "draw the region map (PNG, or PDF/SVG by the name); its ranges are the window's");
    plot_flags_.add_to(*sub_, "", "", false);
    sub_->add_option("--csv", csv_, "write the curves: curve, event, x, y");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    const PlotOptions plot = plot_flags_.resolve("regions");
    const Scene scene = resolve();
    RegionsRun run = regions_run(scene);
    RegionsOptions& o = run.options;
    // Refused before anything is computed: without forcing there are no forced orbits to map.
    if (run.params.A0 == 0.0 && o.window.x != Param::A0 && o.window.y != Param::A0)
      throw InputError("regions: the scene is unforced (A0 = 0): a region map needs forcing (or A0 as --x or --y); map an unforced scene with atlas --param V");
    const std::string xn(param_name(o.window.x)), yn(param_name(o.window.y));
    const std::array<double, 2> xr{o.window.x0, o.window.x1}, yr{o.window.y0, o.window.y1};
    if (sub_->count("--threads")) {
      RegionsOptions t;
      t.window = o.window;
      t.threads = threads_;
      check_option("regions", "--threads", std::to_string(threads_), t);
      o.threads = threads_;
    }
    ProgressReport progress("regions");
    o.progress = progress.callback();
    o.atlas.progress = interrupt_observer();  // each line's and column's atlas stops on Ctrl-C too
    const RegionMap m = map_regions(run.params, o);
    progress.finish();
    if (interrupted()) return report_interrupted("regions", "after " + std::to_string(m.curves.size()) + " event curves");
    if (!csv_.empty()) {
      OutputFile f(csv_);
      std::ostream& out = f.stream();
      out.precision(12);
      out << "curve,event,between," << xn << ',' << yn << '\n';
      for (std::size_t i = 0; i < m.curves.size(); ++i)
        for (const auto& p : m.curves[i].points)
          out << i << ',' << event_kind_name(m.curves[i].kind) << ",\"" << m.curves[i].structure.str() << " | "
              << m.curves[i].beyond_text() << "\"," << p[0] << ',' << p[1] << '\n';
      // The curves of local bifurcations after them, numbered on; "between" holds their structure alone.
      for (std::size_t i = 0; i < m.bifurcations.size(); ++i)
        for (const auto& p : m.bifurcations[i].points)
          out << m.curves.size() + i << ',' << event_kind_name(m.bifurcations[i].kind) << ",\"" << m.bifurcations[i].structure.str()
              << "\"," << p[0] << ',' << p[1] << '\n';
      f.commit();
      write_csv_provenance(csv_, provenance(run.params, options_json(o)));
    }
    if (!plot_.empty()) {
      const std::string why = plot_region_map(plot_, m, xn, yn, plot);
      if (interrupted()) return report_interrupted("regions", "while drawing");
      if (!why.empty()) {
        std::cerr << "stickslip regions: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    // Nothing found: neither a curve nor a label (a window where every atlas came back empty).
    const bool empty = m.curves.empty() && m.labels.empty() && m.bifurcations.empty();
    if (scene_.json()) {
      std::cout << with_provenance(region_map_json(m), scene.params, options_json(o)).dump(2) << '\n';
      return empty ? nothing_mapped() : 0;
    }
    std::size_t codim2 = 0;
    for (const EventCurve& c : m.curves) codim2 += c.codim2.size();
    std::cout << "regions in (" << xn << ", " << yn << ") over [" << num(xr[0]) << ", " << num(xr[1]) << "] x [" << num(yr[0])
              << ", " << num(yr[1]) << "]: " << m.curves.size() << " event curves, " << codim2 << " codimension-two points, "
              << m.lines.size() << " atlas lines, " << m.column_values.size() << " columns, " << fixed(m.time_ms, 0) << " ms\n";
    for (const EventCurve& c : m.curves)
      std::cout << "  " << event_kind_name(c.kind) << " between " << c.structure.str() << " and "
                << c.beyond_text() << ": " << c.points.size() << " points from (" << num(c.points.front()[0], 6)
                << ", " << num(c.points.front()[1], 6) << ") to (" << num(c.points.back()[0], 6) << ", "
                << num(c.points.back()[1], 6) << ")\n";
    if (!m.bifurcations.empty())
      std::cout << m.bifurcations.size() << " curves of local bifurcations (LP fold, PD period doubling, NS Neimark-Sacker):\n";
    for (const EventCurve& c : m.bifurcations) {
      std::cout << "  " << event_kind_name(c.kind) << " of " << c.structure.str() << ": " << c.points.size() << " points from ("
                << num(c.points.front()[0], 6) << ", " << num(c.points.front()[1], 6) << ") to (" << num(c.points.back()[0], 6) << ", "
                << num(c.points.back()[1], 6) << ")\n";
      for (const Codim2Point& p : c.codim2)
        std::cout << "    codimension two at (" << num(p.x, 6) << ", " << num(p.y, 6) << "): " << event_kind_name(p.second) << ", "
                  << p.detail << '\n';
    }
    if (m.codim2_lines > 0)
      std::cout << m.codim2_lines << " codimension-two points whose curves did not close around them, each crossed by two short atlas lines\n";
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

  // The scene with the command's options over the run file's [regions] table.
  Scene resolve() const {
    Scene file = scene_.read();
    RegionsSettings& g = file.regions ? *file.regions : file.regions.emplace();
    if (sub_->count("--x")) g.x = parameter_option("regions", "--x", x_);
    if (sub_->count("--y")) g.y = parameter_option("regions", "--y", y_);
    // Each option given checked alone by the options (in a window that is valid), so that the
    // message names the option.
    auto check = [&](const char* flag, const std::string& value, auto set) {
      RegionsOptions o;
      o.window = Window{Param::omega, Param::A0, 0.0, 1.0, 0.0, 1.0};
      set(o);
      check_option("regions", flag, value, o);
    };
    auto pair = [](const std::vector<double>& v) { return num(v[0]) + "," + num(v[1]); };
    if (xrange_.size() == 2) {
      check("--xrange", pair(xrange_), [&](RegionsOptions& o) { o.window.x0 = xrange_[0], o.window.x1 = xrange_[1]; });
      g.xrange = std::array<double, 2>{xrange_[0], xrange_[1]};
    }
    if (yrange_.size() == 2) {
      check("--yrange", pair(yrange_), [&](RegionsOptions& o) { o.window.y0 = yrange_[0], o.window.y1 = yrange_[1]; });
      g.yrange = std::array<double, 2>{yrange_[0], yrange_[1]};
    }
    if (sub_->count("--lines")) {
      check("--lines", std::to_string(lines_), [&](RegionsOptions& o) { o.lines = lines_; });
      g.lines = lines_;
    }
    if (sub_->count("--columns")) {
      check("--columns", std::to_string(columns_), [&](RegionsOptions& o) { o.columns = columns_; });
      g.columns = columns_;
    }
    if (sub_->count("--check")) {
      check("--check", std::to_string(check_), [&](RegionsOptions& o) { o.check_points = check_; });
      g.check = check_;
    }
    if (sub_->count("--seed")) g.seed = seed_;
    using Required = std::pair<bool, const char*>;
    for (const auto& [given, name] : {Required{g.y.has_value(), "y"}, Required{g.xrange.has_value(), "xrange"}, Required{g.yrange.has_value(), "yrange"}})
      if (!given) throw InputError(std::string("regions: --") + name + " is required (or [regions] " + name + " in the scene)");
    const Param px = g.x.value_or(Param::omega), py = *g.y;
    const std::string xn(param_name(px)), yn(param_name(py));
    if (px != py && overlaps(px, py))
      throw InputError("regions: --x " + xn + " and --y " + yn + " set the same parameter (b sets b1 = b and b2 = -b); choose two independent ones");
    if (g.lines.value_or(RegionsOptions{}.lines) == 0 && g.columns.value_or(RegionsOptions{}.columns) == 0)
      throw InputError("regions: --lines 0 and --columns 0 leave nothing to map: the curves are seeded from atlases along lines and columns; give at least one");
    const auto& xr = *g.xrange;
    const auto& yr = *g.yrange;
    return scene_.resolve("regions", {{px, "--x " + xn + " --xrange " + num(xr[0]) + "," + num(xr[1])},
                                      {py, "--y " + yn + " --yrange " + num(yr[0]) + "," + num(yr[1])}}, &file);
  }

  int nothing_mapped() const {
    std::cerr << "stickslip regions: nothing mapped: no atlas line or column found a branch or a stretch without contact in the window\n";
    return 1;
  }

 private:
  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  std::string x_, y_, plot_, csv_;
  std::vector<double> xrange_, yrange_;
  int lines_ = 0, columns_ = 0, check_ = 0, threads_ = 0;
  unsigned seed_ = 0;
};

}  // namespace

std::unique_ptr<Command> make_regions(CLI::App& sub) { return std::make_unique<Regions>(sub); }

}  // namespace stickslip::cli
