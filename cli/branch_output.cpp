#include "branch_output.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <set>
#include <sstream>

#include "output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
#include "stickslip/error.hpp"

namespace stickslip::cli {

void print_branch(std::ostream& os, const Branch& b) {
  const std::string p(param_name(b.param));
  os.precision(15);
  os << "branch of " << b.structure.str() << " (N = " << b.structure.periods() << ") in " << p << '\n'
     << "parameters at the start: " << b.params.str() << '\n'
     << "range covered: " << p << " in [" << num(b.low(), 15) << ", " << num(b.high(), 15) << "]\n";
  for (const BranchEnd& e : b.ends) {
    os << "  " << (e.direction == Direction::up ? "up end:   " : "down end: ") << event_kind_name(e.event.kind) << " at "
       << p << " = " << num(e.event.value, 15) << " (located to " << num(e.event.bracket, 2) << ")";
    if (!e.event.detail.empty()) os << "; " << e.event.detail;
    os << "; beyond: " << (e.event.next ? e.event.next->str() : e.event.beyond_no_contact ? std::string("NM") : std::string("not named")) << '\n';
  }
  for (const Event& e : b.events)
    if (!is_terminal(e.kind))
      os << "  passed " << event_kind_name(e.kind) << " at " << p << " = " << num(e.value, 15) << " (" << e.detail << ")"
         << (e.next ? "; the doubled orbit " + e.next->describe() + " branches off" : "") << '\n';
  if (b.unstable.empty()) os << "stable along the whole branch\n";
  for (const auto& [lo, hi] : b.unstable) os << "unstable for " << p << " in [" << num(lo, 12) << ", " << num(hi, 12) << "]\n";
  os << b.points.size() << " branch points; " << b.summary.brief_report() << '\n';
}

void write_branch_csv(const std::string& path, const Branch& b, const nlohmann::json& provenance) {
  OutputFile f(path);
  write_branch_csv(f.stream(), b, provenance);
  f.commit();
}

std::string plot_branches(const std::string& path, const std::vector<Branch>& branches, const std::string& param,
                          const std::string& title, Panels panels) {
  std::vector<PlotData> data;
  std::ostringstream phase_plot, x_plot, abs_plot, re_plot;
  double lo = INFINITY, hi = -INFINITY;
  std::set<double> event_lines;
  StructureColours colours;
  std::vector<std::string> names;  // one colour and one legend entry per structure
  int curve = 0;
  for (std::size_t bi = 0; bi < branches.size(); ++bi) {
    const Branch& b = branches[bi];
    const std::string sname = b.structure.describe();
    auto found = std::find(names.begin(), names.end(), sname);
    const bool first_of_kind = found == names.end();
    if (first_of_kind) names.push_back(sname);
    const std::string file = "branch" + std::to_string(bi) + ".dat";
    PlotData d{file, {}};
    for (const BranchPoint& p : b.points) {
      std::vector<double> row{p.value, std::abs(p.stability.eigenvalues[0]), std::abs(p.stability.eigenvalues[1]),
                              p.stability.eigenvalues[0].real(), p.stability.eigenvalues[1].real()};
      for (std::size_t k = 0; k < b.structure.size(); ++k) {
        row.push_back(p.unknowns[2 * k]);
        row.push_back(reduced_phase(p.unknowns[2 * k + 1]));
      }
      d.rows.push_back(row);
      lo = std::min(lo, p.value);
      hi = std::max(hi, p.value);
    }
    data.push_back(d);
    // Phases wrap at 2π: one file per switching point, broken where it wraps.
    for (std::size_t k = 0; k < b.structure.size(); ++k) {
      PlotData ph{"phase" + std::to_string(bi) + "_" + std::to_string(k) + ".dat", {}};
      double last = NAN;
      for (const BranchPoint& p : b.points) {
        const double v = reduced_phase(p.unknowns[2 * k + 1]);
        if (std::isfinite(last) && std::abs(v - last) > M_PI) ph.rows.push_back({});
        ph.rows.push_back({p.value, v});
        last = v;
      }
      data.push_back(ph);
    }
    for (const BranchEnd& e : b.ends)
      if (e.event.kind != EventKind::range_end) event_lines.insert(e.event.value);
    const std::string color = colours.line(b.structure.str());
    const std::string label = first_of_kind ? gnuplot_quote(b.structure.str()) : "''";
    for (std::size_t k = 0; k < b.structure.size(); ++k, ++curve) {
      const std::string sep = curve ? ", " : "";
      const std::string t = k == 0 ? "t " + label : "t ''";
      phase_plot << sep << "'phase" << bi << "_" << k << ".dat' u 1:2 w lp pt 7 ps 0.4 lc rgb '" << color << "' " << t;
      x_plot << sep << "'" << file << "' u 1:" << 6 + 2 * k << " w lp pt 7 ps 0.4 lc rgb '" << color << "' " << t;
    }
    const std::string sep = bi ? ", " : "";
    abs_plot << sep << "'" << file << "' u 1:2 w l lw 2 lc rgb '" << color << "' t " << label << ", '" << file
             << "' u 1:3 w l lw 1 dt 2 lc rgb '" << color << "' t ''";
    re_plot << sep << "'" << file << "' u 1:4 w l lw 2 lc rgb '" << color << "' t " << label << ", '" << file
            << "' u 1:5 w l lw 1 dt 2 lc rgb '" << color << "' t ''";
  }
  std::ostringstream gp;
  const bool logx = lo > 0.0 && hi / lo > 8.0;
  const bool two = panels != Panels::all;
  gp << gnuplot_terminal(path, 1500, two ? 1100 : 1000)
     << gnuplot_output()
     << "set multiplot layout " << (two ? "2,1" : "2,2") << " title " << gnuplot_quote(title) << "\n"
     << "set tmargin 4\n"
     << "set grid\nset key outside right top\n"
     << (logx ? "set logscale x\n" : "") << "set xrange [" << lo << ":" << hi << "]\n"
     << "set xlabel '" << param << "'\n";
  for (double v : event_lines)
    gp << "set arrow from " << v << ", graph 0 to " << v << ", graph 1 nohead dt 2 lc rgb 'gray30'\n"
       << "set label " << gnuplot_quote(num(v, 5)) << " at " << v << ", graph 1.01 rotate by 90 font ',8' tc rgb 'gray30'\n";
  if (panels != Panels::eigenvalues)
    gp << "set ylabel 'switching phase {/Symbol W}t mod 2{/Symbol p}'\nset yrange [0:6.2832]\n"
       << "plot " << phase_plot.str() << "\n"
       << "set ylabel 'switching displacement x'\nset autoscale y\nplot " << x_plot.str() << "\n";
  if (panels != Panels::switching)
    gp << "set ylabel '|{/Symbol l}| of DP'\nset autoscale y\nplot " << abs_plot.str() << ", 1 w l dt 3 lc rgb 'black' t ''\n"
       << "set ylabel 'Re {/Symbol l}'\nplot " << re_plot.str()
       << ", 1 w l dt 3 lc rgb 'black' t '', -1 w l dt 3 lc rgb 'black' t ''\n";
  gp << "unset multiplot\n";
  return run_gnuplot(gp.str(), data, path);
}

}  // namespace stickslip::cli
