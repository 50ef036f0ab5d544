#include "sweep_output.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "branch_output.hpp"
#include "stickslip/error.hpp"
#include "stickslip/orbit_measures.hpp"
#include "stickslip/structure.hpp"

namespace stickslip::cli {

std::string steady_label(const SteadyState& s, bool long_form) {
  switch (s.kind) {
    case SteadyKind::periodic: return Structure::from_maps(s.maps, s.periods).describe();
    case SteadyKind::no_contact: return long_form ? "no motion reaches y = V (NM)" : "NM";
    case SteadyKind::stuck: return long_form ? "the mass sticks to the belt" : "stuck";
    case SteadyKind::unsettled: return long_form ? "not settled" : "unsettled";
  }
  return "?";
}

std::string steady_kind_name(SteadyKind k) {
  switch (k) {
    case SteadyKind::periodic: return "periodic";
    case SteadyKind::no_contact: return "no-contact";
    case SteadyKind::stuck: return "stuck";
    case SteadyKind::unsettled: return "unsettled";
  }
  return "?";
}

std::vector<SweepRun> sweep_runs(const std::vector<SweepSample>& samples) {
  std::vector<std::pair<double, std::string>> labelled;
  for (const SweepSample& s : samples) labelled.emplace_back(s.value, steady_label(s.steady));
  return label_runs(labelled);
}

std::vector<SweepRun> label_runs(const std::vector<std::pair<double, std::string>>& labelled) {
  std::vector<SweepRun> runs;
  for (const auto& [value, l] : labelled) {
    if (!runs.empty() && runs.back().label == l) {
      runs.back().high = value;
      ++runs.back().count;
    } else {
      runs.push_back(SweepRun{value, value, 1, l});
    }
  }
  return runs;
}

void print_sweep_runs(std::ostream& out, const std::string& param, double from, double to, std::size_t simulations, double ms,
                      const std::vector<SweepRun>& runs) {
  out << "sweep of " << param << " over [" << num(from) << ", " << num(to) << "]: " << simulations << " simulations in " << fixed(ms, 0)
      << " ms\n"
      << "runs of one steady state (value range, samples, structure):\n";
  for (const SweepRun& r : runs) out << "  [" << num(r.low, 8) << ", " << num(r.high, 8) << "]  " << r.count << "  " << r.label << '\n';
}

std::string lyapunov_summary(const std::vector<SweepSample>& samples) {
  int positive = 0, known = 0, unresolved = 0;
  const SweepSample* top = nullptr;
  for (const SweepSample& s : samples) {
    if (!s.lyapunov) { unresolved += !s.lyapunov_unresolved.empty(); continue; }
    ++known;
    positive += *s.lyapunov > 0.0;
    if (!top || *s.lyapunov > *top->lyapunov) top = &s;
  }
  std::ostringstream os;
  os << "largest Lyapunov exponent > 0 at " << positive << " of " << known << " values";
  if (top) os << " (the largest " << num(*top->lyapunov, 4) << " per unit time at " << num(top->value, 8) << ")";
  if (unresolved) os << "; " << unresolved << " not resolved (the run stopped early)";
  return os.str();
}

nlohmann::json sweep_json(const std::vector<SweepSample>& samples, const std::string& param) {
  nlohmann::json j;
  j["param"] = param;
  j["samples"] = nlohmann::json::array();
  for (const SweepSample& s : samples) {
    nlohmann::json pts = nlohmann::json::array();
    for (const SwitchingPoint& q : s.steady.points) pts.push_back(to_json(q, true));
    const bool periodic = s.steady.kind == SteadyKind::periodic;
    nlohmann::json e = {{"value", s.value},
                        {"structure", periodic ? nlohmann::json(Structure::from_maps(s.steady.maps, s.steady.periods).str())
                                               : nlohmann::json(nullptr)},
                        {"periods", periodic ? nlohmann::json(s.steady.periods) : nlohmann::json(nullptr)},
                        {"steady", steady_kind_name(s.steady.kind)},
                        {"simulated_periods", s.simulated_periods},
                        {"points", pts}};
    if (!periodic) e["reason"] = s.steady.reason;
    if (s.steady.degenerate) e["degeneracy"] = s.steady.degeneracy;
    if (!s.cloud.empty()) {
      nlohmann::json c = nlohmann::json::array();
      for (const SectionPoint& q : s.cloud) c.push_back({q.x, q.y});
      e["cloud"] = c;  // the last stroboscopic section points, (x, x')
    }
    if (s.lyapunov) e["lyapunov"] = *s.lyapunov;
    else if (!s.lyapunov_unresolved.empty()) e["lyapunov"] = nullptr, e["lyapunov_unresolved"] = s.lyapunov_unresolved;
    j["samples"].push_back(e);
  }
  return j;
}

void write_sweep_csv(const std::string& path, const std::vector<SweepSample>& samples, const std::string& param,
                     const nlohmann::json& provenance) {
  OutputFile f(path);
  std::ostream& out = f.stream();
  out.precision(12);
  out << param << ",structure,N,map,x,phase\n";
  for (const SweepSample& s : samples) {
    const std::string l = s.steady.kind == SteadyKind::periodic ? Structure::from_maps(s.steady.maps, s.steady.periods).str()
                                                                : steady_label(s.steady);
    // N is left empty unless the steady state is periodic.
    const std::string N = s.steady.kind == SteadyKind::periodic ? std::to_string(s.steady.periods) : "";
    if (s.steady.points.empty()) out << s.value << ",\"" << l << "\"," << N << ",,,\n";
    for (const SwitchingPoint& q : s.steady.points)
      out << s.value << ",\"" << l << "\"," << N << ',' << q.map << ',' << q.x << ',' << reduced_phase(q.phase) << '\n';
  }
  f.commit();
  write_csv_provenance(path, provenance);
}

namespace {

// A word's dots and its legend swatch, larger than its dots.
std::string dots_style(const std::string& colour, const std::string& legend) {
  const std::string c = " lc rgb '" + colour + "'";
  return " w p pt 7 ps 0.35" + c + " t '', keyentry w p pt 7 ps 1.5" + c + " t " + gnuplot_quote(legend);
}

// The unsettled samples' cloud (cloud.dat, column `col`) with a swatch as large as the words'.
std::string cloud_clause(int col, const std::string& legend) {
  const std::string dots = "'cloud.dat' u 1:" + std::to_string(col) + " w p pt 7 ps 0.15 lc rgb '#909090' t ''";
  return legend.empty() ? dots : dots + ", keyentry w p pt 7 ps 1.5 lc rgb '#909090' t " + gnuplot_quote(legend);
}

// The lower panel of fig12 with clouds: every sample's cloud under the branches' stroboscopic x,
// and a legend entry per branch structure. Returns its plot clauses; its data go to `data`.
std::string cloud_panel(const std::vector<SweepSample>& samples, const std::vector<Branch>& branches, StructureColours& colours,
                        std::vector<PlotData>& data, bool& unstable) {
  PlotData cloud{"cloud.dat", {}};
  for (const SweepSample& s : samples)
    for (const SectionPoint& q : s.cloud) cloud.rows.push_back({s.value, q.x});
  std::string clauses;
  if (!cloud.rows.empty()) {
    clauses = "'cloud.dat' u 1:2 w p pt 7 ps 0.15 lc rgb '#909090' t 'sweep: x at the last periods'' ends'";
    data.push_back(std::move(cloud));
  }
  const BranchCurves curves = branch_curves(branches, "strobe", [](const Branch& b, const BranchPoint& p) {
    Parameters q = b.params;
    q.set(b.param, p.value);
    std::vector<double> x;
    for (const Eigen::Vector2d& z : orbit_stroboscopic(EquationSystem(b.structure, q), p.unknowns)) x.push_back(z[0]);
    return x;
  }, colours);
  data.insert(data.end(), curves.data.begin(), curves.data.end());
  unstable = curves.unstable;
  if (!curves.clauses.empty()) clauses += (clauses.empty() ? "" : ", ") + curves.clauses;
  std::set<std::string> named;
  for (const Branch& b : branches)
    if (named.insert(structure_text(b.structure)).second)
      clauses += (clauses.empty() ? "" : ", ") + std::string("keyentry w l lw 1.5 lc rgb '") + colours.line(b.structure.str()) + "' t " +
                 gnuplot_quote(structure_text(b.structure));
  return clauses;
}

}  // namespace

std::string plot_sweep(const std::string& path, const std::vector<SweepSample>& samples, const std::string& param,
                       const std::string& title, const std::vector<EventMark>& marks, const PlotOptions& po,
                       const std::vector<Branch>* over) {
  // One data block per structure, so that each has its colour and legend entry.
  // In the legend's structure order, each with a swatch larger than its dots.
  const auto before = [](const Structure& a, const Structure& b) { return structure_before(a, b); };
  std::map<Structure, PlotData, decltype(before)> by(before);
  for (const SweepSample& s : samples) {
    if (s.steady.kind != SteadyKind::periodic) continue;
    PlotData& d = by[Structure::from_maps(s.steady.maps, s.steady.periods).canonical()];
    for (const SwitchingPoint& q : s.steady.points) d.rows.push_back({s.value, reduced_phase(q.phase), q.x});
  }
  std::vector<PlotData> data;
  std::ostringstream ph, xs;
  StructureColours colours;
  int i = 0;
  for (auto& [l, d] : by) {
    d.name = "s" + std::to_string(i) + ".dat";
    const std::string sep = i ? ", " : "", style = dots_style(colours.line(l.str()), structure_text(l));
    ph << sep << "'" << d.name << "' u 1:2" << style;
    xs << sep << "'" << d.name << "' u 1:3" << style;
    data.push_back(d);
    ++i;
  }
  // The clouds of the unsettled samples, drawn first so that the branches lie over them.
  PlotData cloud{"cloud.dat", {}};
  PlotData lyap{"lyapunov.dat", {}};
  for (const SweepSample& s : samples) {
    if (s.steady.kind == SteadyKind::unsettled && !over)
      for (const SectionPoint& q : s.cloud) cloud.rows.push_back({s.value, q.x});
    if (s.lyapunov) lyap.rows.push_back({s.value, *s.lyapunov});
  }
  std::string cloud_plot;
  if (!cloud.rows.empty()) {
    // Its legend swatch as large as the structures' (the cloud's own points are specks).
    cloud_plot = cloud_clause(2, "unsettled: x at the forcing periods' ends") + ", ";
    data.push_back(cloud);
  }
  bool unstable = false;
  const std::string strobe = over ? cloud_panel(samples, *over, colours, data, unstable) : "";
  if (!lyap.rows.empty()) data.push_back(lyap);
  if (by.empty() && cloud.rows.empty() && strobe.empty()) return "no periodic steady state to plot";
  const Axis x = plot_axis(samples.front().value, samples.back().value, po.xrange);
  const int panels = lyap.rows.empty() ? 2 : 3;
  std::size_t chars = std::string("GB (grazing)").size();
  for (const auto& [l, d] : by) chars = std::max(chars, visible_length(structure_text(l)));
  if (!cloud.rows.empty()) chars = std::max(chars, std::string("unsettled: x at the forcing periods' ends").size());
  std::size_t rows = by.size() + 3;
  if (over) {  // the cloud's entry, the branches' structures and the line code
    chars = std::max(chars, std::string("sweep: x at the last periods' ends").size());
    std::set<std::string> names;
    for (const Branch& b : *over) names.insert(structure_text(b.structure)), chars = std::max(chars, visible_length(structure_text(b.structure)));
    rows = std::max(rows, names.size() + 5);
  }
  const Canvas canvas = figure_canvas(path, 1500, panels == 2 ? 1100 : 1500, po, panels == 2 ? 0.8 : 1.1, panels == 2 ? 1.4 : 1.9);
  const PanelLayout layout = panel_layout(canvas, panels, 1, title, chars, rows, !marks.empty());
  const EventMarksScript events = event_marks_script(marks, x, layout.panel_width_px);
  const std::string keys = line_code_keys(!marks.empty(), false);
  std::string phases = ph.str(), displacements = cloud_plot + xs.str();
  if (phases.empty()) phases = "NaN notitle";
  if (by.empty() && !displacements.empty()) displacements.resize(displacements.size() - 2);  // only the cloud: its trailing ", "
  if (over) displacements = strobe.empty() ? "NaN notitle" : strobe;
  std::ostringstream gp;
  // The legend right of each panel, or below the last one on a narrow canvas.
  const auto key = [&](int panel) { return !layout.key_below || panel == panels ? layout.key : std::string("unset key\n"); };
  gp << canvas.terminal << gnuplot_output() << layout.multiplot << "set grid\n" << key(1) << axis_script("x", x) << events.lines
     << events.labels << "set xlabel " << gnuplot_quote(param_text(param)) << "\nset ylabel 'switching phase Ωt mod 2π'\nset yrange [0:6.2832]\n"
     << "plot " << phases << keys << "\n" << events.unset_labels << key(2)
     << (over ? "set ylabel 'x at the forcing periods'' ends (stroboscopic)'\n" : "set ylabel 'switching displacement x'\n")
     << "set offsets 0, 0, graph 0.04, graph 0.04\n" << range_script("y", po.yrange, "set autoscale y\n")
     << "plot " << displacements << (over ? line_code_keys(!marks.empty(), true, unstable) : keys) << '\n';
  if (panels == 3)
    gp << key(3) << "set ylabel 'largest Lyapunov exponent λ_1'\nset autoscale y\nset yrange [*:*]\n"
       << "plot 'lyapunov.dat' u 1:2 w lp pt 7 ps 0.5 lc rgb '#000000' t 'λ_1 per unit time', 0 w l dt 2 lc rgb '#c00000' t 'zero'\n";
  gp << "unset multiplot\n";
  return run_gnuplot(gp.str(), data, path, po.keep_dir);
}

std::string plot_sweep_panels(const std::string& path, const std::vector<SweepDots>& words, const std::vector<std::vector<double>>& cloud_rows,
                              const std::vector<std::string>& ylabels, const std::string& param, const std::string& title,
                              std::pair<double, double> range, const PlotOptions& po) {
  if (words.empty() && cloud_rows.empty()) return "no periodic steady state to plot";
  std::vector<PlotData> data;
  StructureColours colours;
  std::vector<std::string> keys;
  for (const SweepDots& w : words) keys.push_back(w.key);
  colours.prepare(keys);  // every word known before its colour, so that they keep apart
  const int panels = 1 + static_cast<int>(ylabels.size());
  std::vector<std::ostringstream> clauses(panels);
  std::size_t chars = std::string("unsettled: the last sections").size();
  for (std::size_t i = 0; i < words.size(); ++i) {
    data.push_back(PlotData{"s" + std::to_string(i) + ".dat", words[i].rows});
    const std::string style = dots_style(colours.line(words[i].key), words[i].legend), sep = i ? ", " : "";
    for (int k = 0; k < panels; ++k) clauses[k] << sep << "'" << data.back().name << "' u 1:" << k + 2 << style;
    chars = std::max(chars, visible_length(words[i].legend));
  }
  if (!cloud_rows.empty()) {
    data.push_back(PlotData{"cloud.dat", cloud_rows});
    for (int k = 1; k < panels; ++k)
      clauses[k] << (words.empty() ? "" : ", ") << cloud_clause(k + 1, k == 1 ? "unsettled: the last sections" : "");
  }
  const Axis x = plot_axis(range.first, range.second, po.xrange);
  const Canvas canvas = figure_canvas(path, 1500, 400 + 260 * panels, po, 0.4 * panels, 0.7 * panels);
  const PanelLayout layout = panel_layout(canvas, panels, 1, title, chars, words.size() + 2, false);
  // One legend (the words are the same in every panel): beside the first panel, or below the last.
  const auto key = [&](int panel) { return panel == (layout.key_below ? panels : 1) ? layout.key : std::string("unset key\n"); };
  std::ostringstream gp;
  gp << canvas.terminal << gnuplot_output() << layout.multiplot << "set grid\n" << key(1) << axis_script("x", x) << "set xlabel "
     << gnuplot_quote(param_text(param)) << "\nset ylabel 'switching phase Ωt mod 2π'\nset yrange [0:6.2832]\nplot "
     << (words.empty() ? std::string("NaN notitle") : clauses[0].str()) << "\nset offsets 0, 0, graph 0.04, graph 0.04\n";
  for (int k = 1; k < panels; ++k)
    gp << key(k + 1) << "set ylabel " << gnuplot_quote(ylabels[k - 1]) << '\n' << range_script("y", po.yrange, "set autoscale y\n")
       << "plot " << clauses[k].str() << '\n';
  gp << "unset multiplot\n";
  return run_gnuplot(gp.str(), data, path, po.keep_dir);
}

}  // namespace stickslip::cli
