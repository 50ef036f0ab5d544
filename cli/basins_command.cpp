// stickslip basins: the basins of attraction of a one-mass scene over two initial-state coordinates
// (solvers/stickslip/basins.hpp): text, --json, --csv (the label grid) and --plot.
#include <CLI/CLI.hpp>
#include <iostream>
#include <numeric>
#include <optional>
#include <set>
#include <regex>

#include "commands.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "stickslip/basins.hpp"
#include "stickslip/error.hpp"
#include "stickslip/structure.hpp"
#include "sweep_output.hpp"

namespace stickslip::cli {

namespace {

// "200x200" as (cells in x, cells in y).
std::pair<int, int> parse_grid(const std::string& text) {
  std::smatch m;
  if (std::regex_match(text, m, std::regex("([0-9]{1,5})x([0-9]{1,5})"))) {
    const int nx = std::stoi(m[1]), ny = std::stoi(m[2]);
    if (nx >= 1 && ny >= 1 && nx <= 2000 && ny <= 2000) return {nx, ny};
  }
  throw InputError("basins: --grid \"" + text + "\": NxM with whole numbers of cells from 1 to 2000 is required, e.g. 200x200");
}

// "unsettled", or the attractor's name, with "unconfirmed" for one solve did not confirm.
std::string label_name(const BasinMap& m, int l) {
  if (l == kUnsettledLabel) return "unsettled";
  const Attractor& a = m.attractors[std::size_t(l)];
  return a.confirmed ? a.name : "unconfirmed " + a.name;
}

nlohmann::json attractor_json(const Attractor& a) {
  nlohmann::json j = {{"name", a.name}, {"steady", steady_kind_name(a.steady.kind)},
                      {"structure", a.structure.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.structure)},
                      {"periods", a.steady.periods}, {"count", a.count}, {"fraction", a.fraction},
                      {"confirmed", a.confirmed}, {"confirmation", a.confirmation}};
  nlohmann::json pts = nlohmann::json::array();
  if (a.confirmed)
    for (const OrbitPoint& q : a.orbit.points) pts.push_back({{"map", q.map}, {"x", q.x}, {"phase", q.phase}});
  j["solved_points"] = pts;
  j["stable"] = a.confirmed ? nlohmann::json(a.orbit.stability.stable) : nlohmann::json(nullptr);
  return j;
}

// The contract's {"<structure>": f, …, "unsettled": f}: an attractor by its structure (with its N
// where N > 1, by its name where it has none), prefixed "unconfirmed " where solve did not confirm it.
nlohmann::json fractions_json(const BasinMap& m) {
  nlohmann::json f = nlohmann::json::object();
  for (const Attractor& a : m.attractors) {
    const std::string key = a.structure.empty() || a.steady.periods != 1 ? a.name : a.structure;
    const std::string name = a.confirmed ? key : "unconfirmed " + key;
    f[name] = f.value(name, 0.0) + a.fraction;
  }
  f["unsettled"] = m.unsettled_fraction;
  return f;
}

nlohmann::json basins_json(const BasinMap& m) {
  nlohmann::json j;
  const auto axis = [](const BasinAxis& a) {
    return nlohmann::json{{"coordinate", initial_coordinate_name(a.coordinate)}, {"from", a.from}, {"to", a.to}, {"cells", a.cells}};
  };
  j["x"] = axis(m.x);
  j["y"] = axis(m.y);
  j["attractors"] = nlohmann::json::array();
  for (const Attractor& a : m.attractors) j["attractors"].push_back(attractor_json(a));
  j["unsettled"] = {{"count", m.unsettled}, {"fraction", m.unsettled_fraction}};
  j["fractions"] = fractions_json(m);
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.y.cells; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < m.x.cells; ++i) row.push_back(m.label(i, r));
    rows.push_back(row);
  }
  j["labels"] = rows;  // labels[j][i]: attractor index, -1 unsettled
  j["time_ms"] = m.time_ms;
  return j;
}

// One row per start: its two coordinates, its label index and name; the provenance beside it.
void write_basins_csv(const std::string& path, const BasinMap& m, const nlohmann::json& prov) {
  OutputFile f(path);
  std::ostream& out = f.stream();
  out.precision(12);
  out << initial_coordinate_name(m.x.coordinate) << ',' << initial_coordinate_name(m.y.coordinate) << ",label,attractor\n";
  for (int r = 0; r < m.y.cells; ++r)
    for (int i = 0; i < m.x.cells; ++i)
      out << m.x.value(i) << ',' << m.y.value(r) << ',' << m.label(i, r) << ",\"" << label_name(m, m.label(i, r)) << "\"\n";
  f.commit();
  write_csv_provenance(path, prov);
}

// An attractor's legend text: "P_{(20)^{3}}", "P_{20} (N = 2)", "NM", "stuck", "unconfirmed" before
// one solve did not confirm.
std::string attractor_text(const Attractor& a) {
  const std::string name = a.structure.empty() ? a.name : orbit_text(Structure::from_maps(a.steady.maps, a.steady.periods));
  return a.confirmed ? name : "unconfirmed " + name;
}

// The map as an RGB image: a colour per attractor (StructureColours), unsettled grey; the legend
// in the structure order (the others after), with only what the map shows.
std::string plot_basins(const std::string& path, const BasinMap& m, const std::string& title, const PlotOptions& po) {
  constexpr const char* kGrey = "#b0b0b0";
  std::vector<std::size_t> order(m.attractors.size());
  std::iota(order.begin(), order.end(), 0);
  const auto structure = [&](std::size_t k) {
    const Attractor& a = m.attractors[k];
    return a.structure.empty() ? std::optional<Structure>() : Structure::from_maps(a.steady.maps, a.steady.periods);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    const std::optional<Structure> a = structure(i), b = structure(j);
    if (a.has_value() != b.has_value()) return a.has_value();
    return a && structure_before(*a, *b);
  });
  StructureColours colours;
  std::vector<std::string> rgb(m.attractors.size() + 1, kGrey);  // by label + 1
  std::vector<std::pair<std::string, std::string>> entries;  // colour, text
  std::set<std::string> seen;
  for (std::size_t k : order) {
    const Attractor& a = m.attractors[k];
    // Two attractors of one structure (shifted in phase) get two colours.
    std::string key = a.structure.empty() ? a.name : a.structure;
    while (!seen.insert(key).second) key += "'";
    rgb[k + 1] = colours.line(key);
    if (a.count > 0) entries.emplace_back(rgb[k + 1], attractor_text(a) + " (" + fixed(100 * a.fraction, 1) + "%)");
  }
  if (m.unsettled > 0) entries.emplace_back(kGrey, "unsettled (" + fixed(100 * m.unsettled_fraction, 1) + "%)");
  std::size_t chars = 0;
  for (const auto& e : entries) chars = std::max(chars, visible_length(e.second));
  PlotData d{"basins.dat", {}};
  for (int r = 0; r < m.y.cells; ++r)
    for (int i = 0; i < m.x.cells; ++i) {
      const unsigned c = std::stoul(rgb[std::size_t(m.label(i, r) + 1)].substr(1), nullptr, 16);
      d.rows.push_back({m.x.value(i), m.y.value(r), double(c >> 16), double((c >> 8) & 255), double(c & 255)});
    }
  const std::string xn = initial_coordinate_name(m.x.coordinate), yn = initial_coordinate_name(m.y.coordinate);
  const Canvas canvas = figure_canvas(path, 1100, 850, po, 0.72, 1.15);
  const PanelLayout layout = panel_layout(canvas, 1, 1, title, chars, entries.size(), false);
  std::ostringstream gp;
  gp.precision(12);
  gp << canvas.terminal << gnuplot_output() << layout.multiplot << layout.key
     << "set xrange [" << m.x.from << ":" << m.x.to << "]\nset yrange [" << m.y.from << ":" << m.y.to << "]\n"
     << "set xlabel " << gnuplot_quote(param_text(xn)) << "\nset ylabel " << gnuplot_quote(param_text(yn)) << '\n'
     << "plot 'basins.dat' u 1:2:3:4:5 w rgbimage notitle";
  for (const auto& [colour, text] : entries) gp << ", NaN w p pt 5 ps 2 lc rgb '" << colour << "' t " << gnuplot_quote(text);
  gp << "\nunset multiplot\n";
  return run_gnuplot(gp.str(), {d}, path, po.keep_dir);
}

void print_basins(const BasinMap& m, const Parameters& p) {
  const auto range = [](const BasinAxis& a) {
    return initial_coordinate_name(a.coordinate) + " in [" + num(a.from) + ", " + num(a.to) + "]";
  };
  std::cout << "parameters: " << p.str() << '\n'
            << "basins over " << range(m.x) << " x " << range(m.y) << ": " << m.x.cells << "x" << m.y.cells << " starts in "
            << fixed(m.time_ms, 0) << " ms\n"
            << "attractors (structure, starts, fraction, solved switching point):\n";
  for (std::size_t k = 0; k < m.attractors.size(); ++k) {
    const Attractor& a = m.attractors[k];
    std::cout << "  " << k << "  " << label_name(m, int(k)) << "  " << a.count << "  " << fixed(100 * a.fraction, 2) << "%  ";
    if (a.confirmed && !a.orbit.points.empty()) {
      // The point that starts the canonical word, so that the same orbit prints the same point.
      const OrbitPoint& q = a.orbit.points[a.orbit.structure.canonical_offset()];
      std::cout << map_name(q.map) << " at x = " << num(q.x, 10) << ", phase = " << num(reduced_phase(q.phase), 10) << "; "
                << a.confirmation << '\n';
    }
    else
      std::cout << a.confirmation << '\n';
  }
  std::cout << "  -  unsettled  " << m.unsettled << "  " << fixed(100 * m.unsettled_fraction, 2) << "%\n";
}

class Basins : public Command {
 public:
  explicit Basins(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    sub_->add_option("--x", x_, "the horizontal initial coordinate: x0, y0 or phase0 (default x0)");
    sub_->add_option("--y", y_, "the vertical initial coordinate: x0, y0 or phase0 (default phase0)");
    add_numbers(*sub_, "--xrange", xrange_, 2, "A,B: the range of --x")->required();
    add_numbers(*sub_, "--yrange", yrange_, 2, "C,D: the range of --y")->required();
    sub_->add_option("--grid", grid_, "NxM: cells in x and in y, one start at each centre (default 200x200)");
    add_number(*sub_, "--x0", x0_, "initial displacement where not mapped (default 0)");
    add_number(*sub_, "--y0", y0_, "initial velocity where not mapped (default V)");
    add_number(*sub_, "--phase0", phase0_, "initial phase where not mapped (default 0)");
    add_integer(*sub_, "--threads", threads_, "worker threads (default: all hardware threads; the map is the same for any number)", 0, 1024);
    add_number(*sub_, "--periods", periods_, "forcing periods simulated at most per start (default " + num(BasinsOptions{}.periods) + "; stops once settled)");
    sub_->add_option("--csv", csv_, "write the label grid: the two coordinates, label, attractor");
    sub_->add_option("--plot", plot_, "draw the basin map (PNG, or PDF/SVG by the name)");
    plot_flags_.add_to(*sub_, "", "", false);
  }

  static void check_range(const char* flag, const std::vector<double>& r) {
    if (!(r[0] < r[1]))
      throw InputError("basins: " + std::string(flag) + " " + num(r[0]) + "," + num(r[1]) + ": the first end must be below the second");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    const PlotOptions plot = plot_flags_.resolve("basins");
    const Scene scene = scene_.resolve("basins");
    BasinsOptions o;
    const auto [nx, ny] = parse_grid(grid_);
    o.x = {parse_initial_coordinate(x_), xrange_[0], xrange_[1], nx};
    o.y = {parse_initial_coordinate(y_), yrange_[0], yrange_[1], ny};
    o.base = scene.initial();
    if (sub_->count("--x0")) o.base.x = x0_;
    if (sub_->count("--y0")) o.base.y = y0_;
    if (sub_->count("--phase0")) o.base.phase = phase0_;
    o.threads = threads_;
    o.periods = periods_;
    check_option("basins", "--threads", std::to_string(threads_), BasinsOptions{.threads = threads_});
    check_option("basins", "--periods", periods_, BasinsOptions{.periods = periods_});
    check_range("--xrange", xrange_);
    check_range("--yrange", yrange_);
    std::string why;
    if (!o.is_valid(&why)) throw InputError(why);
    ProgressReport progress("basins");
    o.progress = progress.callback();
    const BasinMap m = basins(scene.params, o);
    progress.finish();
    if (m.stopped) return report_interrupted("basins", "before every start was simulated");
    const nlohmann::json opts = {{"x", x_}, {"y", y_}, {"grid", grid_}, {"xrange", xrange_}, {"yrange", yrange_},
                                 {"x0", o.base.x}, {"y0", o.base.y}, {"phase0", o.base.phase}, {"periods", o.periods}};
    if (!csv_.empty()) write_basins_csv(csv_, m, provenance(scene.params, opts));
    if (!plot_.empty()) {
      const std::string title = "basins of attraction (" + grid_ + " starts)\n" + scene_title(scene.params);
      const std::string w = plot_basins(plot_, m, title, plot);
      if (interrupted()) return report_interrupted("basins", "while drawing");
      if (!w.empty()) {
        std::cerr << "stickslip basins: --plot " << plot_ << ": " << w << '\n';
        return 1;
      }
    }
    if (scene_.json()) std::cout << with_provenance(basins_json(m), scene.params, opts).dump(2) << '\n';
    else print_basins(m, scene.params);
    if (!m.attractors.empty()) return 0;
    std::cerr << "stickslip basins: none of the " << m.labels.size() << " starts settled within " << num(o.periods)
              << " periods (--periods sets the length)\n";
    return 1;
  }

 private:
  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  std::string x_ = "x0", y_ = "phase0", grid_ = "200x200", csv_, plot_;
  std::vector<double> xrange_, yrange_;
  double x0_ = 0.0, y0_ = 0.0, phase0_ = 0.0, periods_ = BasinsOptions{}.periods;
  int threads_ = 0;
};

}  // namespace

std::unique_ptr<Command> make_basins(CLI::App& sub) { return std::make_unique<Basins>(sub); }

}  // namespace stickslip::cli
