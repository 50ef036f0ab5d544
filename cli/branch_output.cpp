#include "branch_output.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <climits>
#include <cstdint>
#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "output.hpp"
#include "orbit_output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/branch_io.hpp"
#include "stickslip/error.hpp"

namespace stickslip::cli {

namespace {
// On a numeric flow the bracket is not the end's accuracy: the flow's error is measured too.
std::optional<double> moved_at(const Branch& b, const BranchEnd& e, double tight) {
  return tight > 0.0 ? end_flow_error(b, e, tight) : std::nullopt;
}
std::string end_accuracy(const Branch& b, const BranchEnd& e) {
  const double tight = relocation_rtol(b.params);
  return located_to(e.event.value, e.event.bracket, b.params, moved_at(b, e, tight), tight);
}
}  // namespace

nlohmann::json branch_json_with_accuracy(const Branch& b) {
  nlohmann::json j = branch_json(b);
  const double tight = relocation_rtol(b.params);
  for (std::size_t i = 0; i < b.ends.size(); ++i) add_accuracy(j["ends"][i], b.ends[i].event.value, b.ends[i].event.bracket, b.params, moved_at(b, b.ends[i], tight), tight);
  return j;
}

void print_branch(std::ostream& os, const Branch& b) {
  const std::string p(param_name(b.param));
  os.precision(15);
  os << "branch of " << b.structure.str() << " (N = " << b.structure.periods() << ") in " << p << '\n'
     << "parameters at the start: " << parameters_text(b.params) << '\n'
     << "range covered: " << p << " in [" << num(b.low(), 15) << ", " << num(b.high(), 15) << "]\n";
  if (!b.points.empty())
    if (const std::string r = repeated_orbit(b.structure, b.params, b.points[b.start].unknowns); !r.empty())
      os << "the start is " << r << ": one orbit, continued as " << b.structure.describe() << '\n';
  for (const BranchEnd& e : b.ends) {
    os << "  " << (e.direction == Direction::up ? "up end:   " : "down end: ") << end_name(e) << " at "
       << p << " = " << num(e.event.value, 15) << " (" << end_accuracy(b, e) << ")";
    if (!e.event.detail.empty()) os << "; " << e.event.detail;
    os << "; beyond: " << (e.event.next ? e.event.next->str() : e.event.beyond_no_contact ? std::string("NM") : std::string("not named")) << '\n';
  }
  for (const Event& e : b.events)
    if (!is_terminal(e.kind))
      os << "  passed " << event_kind_name(e.kind) << " at " << p << " = " << num(e.value, 15) << " (" << e.detail << ")"
         << (e.next ? "; the doubled orbit " + e.next->describe() + " branches off" : "") << '\n';
  // A claim about a branch needs a branch: more than its start.
  if (b.unstable.empty() && b.points.size() > 1) os << "stable along the whole branch\n";
  for (const auto& [lo, hi] : b.unstable) os << "unstable for " << p << " in [" << num(lo, 12) << ", " << num(hi, 12) << "]\n";
  os << b.points.size() << " branch points; " << b.summary.brief_report() << '\n';
}

void write_branch_csv(const std::string& path, const Branch& b, const nlohmann::json& provenance) {
  OutputFile f(path);
  write_branch_csv(f.stream(), b);
  f.commit();
  write_csv_provenance(path, provenance);
}

namespace {

// One curve along a branch, split by stability (the paper's line code: stable solid, unstable
// dashed): the segment between two points is stable when both ends are. Blank rows break the
// line, also where a phase wraps at 2π.
struct Split {
  PlotData stable, unstable;
};

Split split_by_stability(const std::string& stem, const Branch& b, const std::function<double(const BranchPoint&)>& y, bool wraps) {
  Split s{{stem + "s.dat", {}}, {stem + "u.dat", {}}};
  std::size_t last[2] = {SIZE_MAX, SIZE_MAX};  // the point each file ends with
  for (std::size_t i = 0; i + 1 < b.points.size(); ++i) {
    const BranchPoint &p = b.points[i], &q = b.points[i + 1];
    const double yp = y(p), yq = y(q);
    if (wraps && std::abs(yq - yp) > M_PI) continue;
    const int k = p.stability.stable && q.stability.stable ? 0 : 1;
    PlotData& d = k == 0 ? s.stable : s.unstable;
    if (last[k] != i) {
      if (!d.rows.empty()) d.rows.push_back({});
      d.rows.push_back({p.value, yp});
    }
    d.rows.push_back({q.value, yq});
    last[k] = i + 1;
  }
  return s;
}

// The plot clauses of a panel, built a curve at a time: one legend entry per structure.
struct Panel {
  std::ostringstream clauses;
  std::set<std::string> titled;
  bool unstable = false;  // whether a dashed stretch is drawn (the legend's "unstable" entry)
  const std::set<std::string>* legend = nullptr;  // the structures this panel's legend lists (all when null)
  void add(std::vector<PlotData>& data, Split s, const std::string& colour, const Structure& structure, double lw) {
    for (PlotData* d : {&s.stable, &s.unstable}) {
      if (d->rows.empty()) continue;
      const std::string text = structure_text(structure);
      const bool title = (!legend || legend->count(text)) && titled.insert(text).second;
      unstable = unstable || d == &s.unstable;
      clauses << (clauses.tellp() ? ", " : "") << "'" << d->name << "' u 1:2 w l lw " << lw << " dt "
              << line_style(d == &s.stable ? LineCode::stable : LineCode::unstable).dash << " lc rgb '" << colour << "' t "
              << (title ? gnuplot_quote(text) : "''");
      data.push_back(std::move(*d));
    }
  }
};

// The points where branches end at events (the paper's hollow circles): value, then per
// switching point phase and x; and value, |λ1|, |λ2|, Re λ1, Re λ2.
// With a measure, a fourth column: the measure of the orbit there.
void branch_ends(const std::vector<Branch>& branches, PlotData& ends, PlotData& ends_eig, const MeasureChoice* measure) {
  for (const Branch& b : branches)
    for (const BranchEnd& e : b.ends) {
      if (e.event.kind == EventKind::range_end || b.points.empty()) continue;
      const BranchPoint& q = e.direction == Direction::up ? b.points.back() : b.points.front();
      for (std::size_t k = 0; k < b.structure.size(); ++k) {
        ends.rows.push_back({q.value, reduced_phase(q.unknowns[2 * k + 1]), q.unknowns[2 * k]});
        if (measure) ends.rows.back().push_back(point_measures(b, q).*(measure->field));
      }
      const auto& l = q.stability.eigenvalues;
      ends_eig.rows.push_back({q.value, std::abs(l[0]), std::abs(l[1]), l[0].real(), l[1].real()});
    }
  if (ends.rows.empty()) ends.rows.push_back({NAN, NAN, NAN});
  if (measure && ends.rows.front().size() == 3) ends.rows.front().push_back(NAN);
  if (ends_eig.rows.empty()) ends_eig.rows.push_back({NAN, NAN, NAN, NAN, NAN});
}

// The branches' local bifurcations (AUTO's labels LP, PD, NS, SN, branch_io.hpp) as markers on
// every panel, one style per kind, with their labels in the phase panel (whose range is fixed)
// wherever a label overlaps no other.
struct BifurcationMarks {
  std::vector<PlotData> data;  // per kind: value, then per switching point phase and x; |λ1|, Re λ1
  std::vector<std::pair<std::string, std::string>> styles;  // per kind drawn: its style and legend name
  std::string labels, unset_labels;  // set before the phase panel, unset after it
  // The plot clauses of the markers: column 2 phase, 3 x, 4 |λ1|, 5 Re λ1; with legend entries or not.
  std::string clauses(int column, bool titled) const {
    std::string out;
    for (std::size_t i = 0; i < data.size(); ++i)
      out += ", '" + data[i].name + "' u 1:" + std::to_string(column) + " w p " + styles[i].first + " lc rgb 'black' t '" +
             (titled ? styles[i].second : "") + "'";
    return out;
  }
};

// With a measure, a sixth column: the measure of the orbit there.
BifurcationMarks bifurcation_marks(const std::vector<Branch>& branches, const Axis& x, double panel_w_px, double panel_h_px,
                                   const MeasureChoice* measure) {
  struct Kind {
    EventKind kind;
    const char *file, *style, *name;
  };
  static constexpr Kind kinds[] = {{EventKind::fold, "lp.dat", "pt 9 ps 1.6", "LP (fold)"},
                                   {EventKind::period_doubling, "pd.dat", "pt 5 ps 1.0", "PD (period doubling)"},
                                   {EventKind::neimark_sacker, "ns.dat", "pt 13 ps 1.6", "NS (Neimark-Sacker)"},
                                   {EventKind::saddle_node, "sn.dat", "pt 11 ps 1.6", "SN (saddle-node)"}};
  BifurcationMarks m;
  std::vector<LabelBox> boxes;
  std::vector<std::pair<std::string, std::array<double, 2>>> texts;
  std::map<std::string, int> numbers;  // one numbering over the branches, as the atlas labels them
  for (const Kind& k : kinds) {
    PlotData d{k.file, {}};
    for (const Branch& b : branches)
      for (const BranchLabel& l : branch_labels(b, &numbers)) {
        if (l.kind != k.kind) continue;
        const BranchPoint& p = b.points[l.point];
        for (std::size_t j = 0; j < b.structure.size(); ++j) {
          d.rows.push_back({p.value, reduced_phase(p.unknowns[2 * j + 1]), p.unknowns[2 * j], std::abs(p.stability.eigenvalues[0]),
                            p.stability.eigenvalues[0].real()});
          if (measure) d.rows.back().push_back(point_measures(b, p).*(measure->field));
        }
        const double ph = reduced_phase(p.unknowns[1]);
        texts.push_back({l.label, {p.value, ph}});
        boxes.push_back({x.fraction(p.value), ph / (2.0 * M_PI) + 14.0 / panel_h_px, (7.0 * l.label.size() + 4.0) / panel_w_px, 14.0 / panel_h_px});
      }
    numbers.clear();
    if (d.rows.empty()) continue;
    m.styles.emplace_back(k.style, k.name);
    m.data.push_back(std::move(d));
  }
  const std::vector<bool> keep = place_labels(boxes);
  std::ostringstream os, un;
  os.precision(12);
  for (std::size_t i = 0; i < texts.size(); ++i)
    if (keep[i]) {
      os << "set label " << 1000 + i << " " << gnuplot_quote(texts[i].first) << " at " << texts[i].second[0] << "," << texts[i].second[1]
         << " center offset 0,1 font small front\n";
      un << "unset label " << 1000 + i << "\n";
    }
  m.labels = os.str();
  m.unset_labels = un.str();
  return m;
}

}  // namespace

std::vector<EventMark> event_marks(const std::vector<Branch>& branches) {
  std::vector<EventMark> marks;
  for (const Branch& b : branches)
    for (const BranchEnd& e : b.ends) {
      if (e.event.kind == EventKind::range_end) continue;
      const bool gb = sliding_or_grazing(b.structure, e.event) == "GB";
      auto same = std::find_if(marks.begin(), marks.end(), [&](const EventMark& m) {
        return std::abs(m.value - e.event.value) <= 1e-9 * (1 + std::abs(m.value));
      });
      if (same == marks.end()) marks.push_back({e.event.value, gb});
      else same->grazing = same->grazing || gb;
    }
  return marks;
}

// A legend too long for one panel's height is split between a column's two panels: the upper
// lists the first structures, the lower the rest and the line code. Empty sets: no split.
struct LegendSplit {
  std::set<std::string> upper, lower;
  bool split() const { return !upper.empty(); }
};

LegendSplit split_legend(const std::vector<Branch>& branches, const std::vector<std::size_t>& order, double panel_h_px) {
  std::vector<std::string> names;
  for (std::size_t i : order)
    if (const std::string t = structure_text(branches[i].structure); std::find(names.begin(), names.end(), t) == names.end()) names.push_back(t);
  constexpr std::size_t kLineCode = 8;  // stable, unstable, SB, GB, branch end and the bifurcations at most
  const std::size_t rows = static_cast<std::size_t>(panel_h_px / 15.0);  // at the split legend's spacing
  LegendSplit l;
  if (names.size() + kLineCode <= rows) return l;
  const std::size_t upper = std::min(names.size(), std::max(rows, (names.size() + kLineCode + 1) / 2));
  l.upper.insert(names.begin(), names.begin() + upper);
  l.lower.insert(names.begin() + upper, names.end());
  return l;
}

const std::vector<MeasureChoice>& measure_choices() {
  static const std::vector<MeasureChoice> choices = {
      {"period", "period T = 2πN/Ω", &OrbitMeasures::period},
      {"max_x", "max |x|", &OrbitMeasures::max_x},
      {"max_v", "max |x′|", &OrbitMeasures::max_v},
      {"amplitude", "peak-to-peak amplitude max x − min x", &OrbitMeasures::amplitude},
      {"max_force", "largest friction force max |b_α|", &OrbitMeasures::max_force},
      {"dissipated", "energy dissipated per period ∫ b_α(w) w dt", &OrbitMeasures::dissipated},
      {"stick_fraction", "stick fraction of the period", &OrbitMeasures::stick_fraction},
  };
  return choices;
}

std::string measure_names() {
  std::string out;
  for (const MeasureChoice& m : measure_choices())
    out += (out.empty() ? "" : ", ") + std::string(m.key);
  return out;
}

const MeasureChoice& measure_choice(const std::string& command, const std::string& name) {
  for (const MeasureChoice& m : measure_choices())
    if (name == m.key) return m;
  throw InputError(command + ": --measure " + name + ": not an orbit measure; one of " + measure_names());
}

BranchCurves branch_curves(const std::vector<Branch>& branches, const std::string& stem,
                           const std::function<std::vector<double>(const Branch&, const BranchPoint&)>& ys, StructureColours& colours) {
  BranchCurves out;
  std::vector<std::size_t> order(branches.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return structure_before(branches[i].structure, branches[j].structure); });
  for (std::size_t bi : order) {
    const Branch& b = branches[bi];
    std::vector<std::vector<double>> y;  // per point, its y_j
    for (const BranchPoint& p : b.points) y.push_back(ys(b, p));
    const std::size_t n = y.empty() ? 0 : y.front().size();
    Panel panel;
    const std::set<std::string> none;
    panel.legend = &none;  // untitled
    for (std::size_t j = 0; j < n; ++j)
      panel.add(out.data, split_by_stability(stem + std::to_string(bi) + "_" + std::to_string(j), b,
                                             [&](const BranchPoint& p) { return y[static_cast<std::size_t>(&p - b.points.data())][j]; }, false),
                colours.line(b.structure.str()), b.structure, 1.5);
    if (!panel.clauses.str().empty()) out.clauses += (out.clauses.empty() ? "" : ", ") + panel.clauses.str();
    out.unstable = out.unstable || panel.unstable;
  }
  return out;
}

// Where fig14's |λ| axis is clipped when the data go beyond it (and no range is given).
constexpr double kLambdaClip = 4.0;

std::string plot_branches(const std::string& path, const std::vector<Branch>& branches, const std::string& param,
                          const std::string& title, Panels panels, const PlotOptions& po, const MeasureChoice* measure) {
  std::vector<PlotData> data;
  Panel phase, xs, mag, re;
  double lo = INFINITY, hi = -INFINITY;
  StructureColours colours;
  // The legend lists the structures in their order (plot_text.hpp), whatever the branches' order.
  std::vector<std::size_t> order(branches.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return structure_before(branches[i].structure, branches[j].structure); });
  const bool two = panels != Panels::all;
  const Canvas canvas = figure_canvas(path, 1500, two ? 1100 : 1000, po, two ? 0.8 : 0.7, two ? 1.4 : 1.25);
  // The legend's widest entry: a structure, the line code ("SB (sliding)") or a bifurcation's.
  std::size_t chars = std::string("SB (sliding)").size(), bifurcations = 0;
  std::set<std::string> names;
  for (const Branch& b : branches) {
    names.insert(structure_text(b.structure));
    chars = std::max(chars, visible_length(structure_text(b.structure)));
    for (const BranchPoint& p : b.points) bifurcations += p.bifurcation;
  }
  if (bifurcations) chars = std::max(chars, std::string("PD (period doubling)").size());
  // Its entries: the structures, stable and unstable, SB and GB, the branch end, the bifurcations' kinds.
  const std::size_t entries = names.size() + 5 + std::min<std::size_t>(bifurcations, 4);
  const PanelLayout layout = panel_layout(canvas, 2, two ? 1 : 2, title, chars, entries, true);
  const double panel_h_px = layout.panel_height_px;
  const LegendSplit legend = layout.key_below ? LegendSplit{} : split_legend(branches, order, panel_h_px);
  if (legend.split()) {  // the upper panels (the legend's column: the right ones of a 2×2) and the lower
    phase.legend = xs.legend = mag.legend = re.legend = &legend.lower;
    (two ? (panels == Panels::eigenvalues ? mag : phase) : xs).legend = &legend.upper;
  }
  for (std::size_t bi : order) {
    const Branch& b = branches[bi];
    const Structure& name = b.structure;
    const std::string colour = colours.line(name.str()), stem = "b" + std::to_string(bi);
    for (const BranchPoint& p : b.points) {
      lo = std::min(lo, p.value);
      hi = std::max(hi, p.value);
    }
    for (std::size_t k = 0; k < b.structure.size(); ++k) {
      const std::string sk = stem + "_" + std::to_string(k);
      phase.add(data, split_by_stability(sk + "p", b, [k](const BranchPoint& p) { return reduced_phase(p.unknowns[2 * k + 1]); }, true), colour, name, 1.5);
      if (!measure) xs.add(data, split_by_stability(sk + "x", b, [k](const BranchPoint& p) { return p.unknowns[2 * k]; }, false), colour, name, 1.5);
    }
    if (measure)  // one curve a branch: the orbit's measure at each point
      xs.add(data, split_by_stability(stem + "_m", b, [&](const BranchPoint& p) { return point_measures(b, p).*(measure->field); }, false), colour, name, 1.5);
    for (int e = 0; e < 2; ++e) {  // the first eigenvalue thick, the second thin
      const double lw = e == 0 ? 2.0 : 1.0;
      const std::string se = stem + "_l" + std::to_string(e);
      mag.add(data, split_by_stability(se + "m", b, [e](const BranchPoint& p) { return std::abs(p.stability.eigenvalues[e]); }, false), colour, name, lw);
      re.add(data, split_by_stability(se + "r", b, [e](const BranchPoint& p) { return p.stability.eigenvalues[e].real(); }, false), colour, name, lw);
    }
  }
  PlotData ends{"ends.dat", {}}, ends_eig{"ends_eig.dat", {}};
  branch_ends(branches, ends, ends_eig, measure);
  const std::vector<EventMark> marks = event_marks(branches);
  data.push_back(ends);
  data.push_back(ends_eig);
  const Axis x = plot_axis(lo, hi, po.xrange);
  const double panel_px = layout.panel_width_px;
  std::ostringstream gp;
  gp << canvas.terminal << gnuplot_output() << layout.multiplot << "set grid\nset offsets 0, 0, graph 0.04, graph 0.04\nset xlabel " << gnuplot_quote(param_text(param)) << "\n"
     << axis_script("x", x);
  const EventMarksScript events = event_marks_script(marks, x, panel_px);
  gp << events.lines << events.labels;
  const BifurcationMarks bif = bifurcation_marks(branches, x, panel_px, panel_h_px, measure);
  data.insert(data.end(), bif.data.begin(), bif.data.end());
  const std::string circles = ", 'ends.dat' u 1:2 w p pt 6 ps 1.2 lw 1.2 lc rgb 'black' t ''";
  // Legend entries only for what is drawn: the unstable dash, the events' lines, the end circles.
  const bool unstable = phase.unstable || xs.unstable || mag.unstable || re.unstable;
  const bool circles_drawn = !std::isnan(ends.rows.front().front());
  const std::string eig_keys = line_code_keys(!marks.empty(), true, unstable);
  const std::string keys = eig_keys + (circles_drawn ? ", 1/0 w p pt 6 ps 1.2 lc rgb 'black' t 'branch end'" : "");
  // The legend on the right-hand panels only (the left ones' would cover their neighbours); below
  // the figure, on a narrow canvas, with the last panel's entries.
  int drawn = 0;
  const int last = panels == Panels::all ? 4 : 2;
  const std::string key_style = legend.split() ? "set key outside right top spacing 0.85 font ',10'\n" : layout.key;
  // Before each panel: the event labels unset once the top row is drawn, and its legend.
  auto key = [&]() {
    const int n = ++drawn;
    const std::string unset = n == (two ? 2 : 3) ? events.unset_labels : "";
    if (layout.key_below) return unset + (n == last ? key_style : std::string("unset key\n"));
    return unset + (!two && n % 2 == 1 ? std::string("unset key\n") : key_style);
  };
  // A panel's plot: its curves, what it draws besides (`extra`), the bifurcation markers, and the
  // line code in its legend unless the legend is split and this panel lists the first structures.
  auto plot = [&](const Panel& p, const std::string& extra, int column, const std::string& line_code) {
    const bool upper = p.legend == &legend.upper;
    const std::string rest = extra + bif.clauses(column, !upper) + (upper ? std::string() : line_code);
    return !p.clauses.str().empty() ? "plot " + p.clauses.str() + rest + "\n" : "plot 1/0 t ''" + rest + "\n";
  };
  const std::string yrange = range_script("y", po.yrange, "set autoscale y\n");
  if (panels != Panels::eigenvalues)
    gp << key() << "set ylabel 'switching phase Ωt mod 2π'\nset yrange [0:6.2832]\n" << bif.labels << plot(phase, circles, 2, keys)
       << bif.unset_labels << key() << "set ylabel " << gnuplot_quote(measure ? measure->label : "switching displacement x") << "\n" << yrange
       << plot(xs, std::string(", 'ends.dat' u 1:") + (measure ? "4" : "3") + " w p pt 6 ps 1.2 lw 1.2 lc rgb 'black' t ''", measure ? 6 : 3, keys);
  if (panels != Panels::switching) {
    // A multiplier of hundreds (a Stribeck branch far from stable) would flatten every other
    // curve: |λ| is clipped at kLambdaClip, and the label says so.
    double lambda_max = 0.0;
    for (const Branch& b : branches)
      for (const BranchPoint& p : b.points) lambda_max = std::max({lambda_max, std::abs(p.stability.eigenvalues[0]), std::abs(p.stability.eigenvalues[1])});
    const bool own = panels == Panels::eigenvalues && po.yrange, clipped = !own && lambda_max > kLambdaClip;
    gp << key() << "set ylabel '|λ| of DP (thick: λ_1, thin: λ_2)" << (clipped ? ", clipped at " + num(kLambdaClip) : std::string()) << "'\n"
       // |λ| ≥ 0: the axis starts at 0, the autoscale's offset only above.
       << (own ? yrange : clipped ? "set yrange [0:" + num(kLambdaClip) + "]\n" : std::string("set offsets 0, 0, graph 0.04, 0\nset yrange [0:*]\n"))
       << plot(mag, ", 1 w l dt 3 lc rgb 'black' t ''", 4, eig_keys) << key()
       << "set offsets 0, 0, graph 0.04, graph 0.04\nset ylabel 'Re λ'\nset autoscale y\n"
       << plot(re, ", 1 w l dt 3 lc rgb 'black' t '', -1 w l dt 3 lc rgb 'black' t ''", 5, eig_keys);
  }
  gp << "unset multiplot\n";
  return run_gnuplot(gp.str(), data, path, po.keep_dir);
}

}  // namespace stickslip::cli
