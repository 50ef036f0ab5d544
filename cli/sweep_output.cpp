#include "sweep_output.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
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
  write_provenance_comment(out, provenance);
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
}

std::string plot_sweep(const std::string& path, const std::vector<SweepSample>& samples, const std::string& param,
                       const std::string& title) {
  // One data block per structure, so that each has its colour and legend entry.
  std::map<std::string, PlotData> by;
  for (const SweepSample& s : samples) {
    if (s.steady.kind != SteadyKind::periodic) continue;
    const std::string l = Structure::from_maps(s.steady.maps, s.steady.periods).str();
    PlotData& d = by[l];
    for (const SwitchingPoint& q : s.steady.points) d.rows.push_back({s.value, reduced_phase(q.phase), q.x});
  }
  std::vector<PlotData> data;
  std::ostringstream ph, xs;
  int i = 0;
  for (auto& [l, d] : by) {
    d.name = "s" + std::to_string(i) + ".dat";
    const std::string sep = i ? ", " : "";
    ph << sep << "'" << d.name << "' u 1:2 w p pt 7 ps 0.35 t " << gnuplot_quote(l);
    xs << sep << "'" << d.name << "' u 1:3 w p pt 7 ps 0.35 t " << gnuplot_quote(l);
    data.push_back(d);
    ++i;
  }
  if (data.empty()) return "no periodic steady state to plot";
  double lo = samples.front().value, hi = samples.back().value;
  std::ostringstream gp;
  gp << gnuplot_terminal(path, 1500, 1100)
     << gnuplot_output()
     << "set multiplot layout 2,1 title " << gnuplot_quote(title) << "\n"
     << "set grid\nset key outside right top\n"
     << (lo > 0 && hi / lo > 8 ? "set logscale x\n" : "") << "set xrange [" << lo << ":" << hi << "]\n"
     << "set xlabel '" << param << "'\nset ylabel 'switching phase {/Symbol W}t mod 2{/Symbol p}'\nset yrange [0:6.2832]\n"
     << "plot " << ph.str() << "\nset ylabel 'switching displacement x'\nset autoscale y\nplot " << xs.str()
     << "\nunset multiplot\n";
  return run_gnuplot(gp.str(), data, path);
}

}  // namespace stickslip::cli
