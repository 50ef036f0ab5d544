#include "sweep_output.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "stickslip/error.hpp"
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
  std::vector<SweepRun> runs;
  for (const SweepSample& s : samples) {
    const std::string l = steady_label(s.steady);
    if (!runs.empty() && runs.back().label == l) {
      runs.back().high = s.value;
      ++runs.back().count;
    } else {
      runs.push_back(SweepRun{s.value, s.value, 1, l});
    }
  }
  return runs;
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

std::string plot_sweep(const std::string& path, const std::vector<SweepSample>& samples, const std::string& param,
                       const std::string& title, const std::vector<EventMark>& marks, const PlotOptions& po) {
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
    const std::string colour = " lc rgb '" + colours.line(l.str()) + "'", sep = i ? ", " : "";
    const std::string style = " w p pt 7 ps 0.35" + colour + " t '', keyentry w p pt 7 ps 1.5" + colour + " t " +
                              gnuplot_quote(structure_text(l));
    ph << sep << "'" << d.name << "' u 1:2" << style;
    xs << sep << "'" << d.name << "' u 1:3" << style;
    data.push_back(d);
    ++i;
  }
  if (data.empty()) return "no periodic steady state to plot";
  const Axis x = plot_axis(samples.front().value, samples.back().value, po.xrange);
  std::size_t chars = std::string("GB (grazing)").size();
  for (const auto& [l, d] : by) chars = std::max(chars, visible_length(structure_text(l)));
  const Canvas canvas = figure_canvas(path, 1500, 1100, po, 0.8, 1.4);
  const PanelLayout layout = panel_layout(canvas, 2, 1, title, chars, by.size() + 2, !marks.empty());
  const EventMarksScript events = event_marks_script(marks, x, layout.panel_width_px);
  const std::string keys = line_code_keys(!marks.empty(), false);
  std::ostringstream gp;
  gp << canvas.terminal << gnuplot_output() << layout.multiplot << "set grid\n" << (layout.key_below ? "unset key\n" : layout.key)
     << axis_script("x", x) << events.lines << events.labels << "set xlabel " << gnuplot_quote(param_text(param))
     << "\nset ylabel 'switching phase Ωt mod 2π'\nset yrange [0:6.2832]\n"
     << "plot " << ph.str() << keys << "\n" << events.unset_labels << layout.key << "set ylabel 'switching displacement x'\n"
     << "set offsets 0, 0, graph 0.04, graph 0.04\n" << range_script("y", po.yrange, "set autoscale y\n")
     << "plot " << xs.str() << keys << "\nunset multiplot\n";
  return run_gnuplot(gp.str(), data, path, po.keep_dir);
}

}  // namespace stickslip::cli
