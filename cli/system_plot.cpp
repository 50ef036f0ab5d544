#include "system_plot.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "numbers.hpp"
#include "output.hpp"
#include "plot_text.hpp"
#include "stickslip/branch_io.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/linear_flow.hpp"

namespace stickslip::cli {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// One colour per DOF (and per switching point, multiplier), the same in every figure.
std::string colour(int i) {
  static const char* const kColours[] = {"#1f4e9c", "#c0392b", "#2e8b57", "#8e44ad", "#d68910", "#17a589", "#7f8c8d", "#a04000"};
  return kColours[i % 8];
}

// The force of each contact in domain d at state u: ±b slipping, the force holding it stuck.
std::vector<double> contact_forces(const LinearSystem& sys, const LinearDomainFlow& f, const Eigen::VectorXd& u) {
  std::vector<double> F;
  for (std::size_t i = 0; i < sys.contacts.size(); ++i) {
    const int d = f.domain()[i];
    if (d == 1) F.push_back(sys.contacts[i].b);
    else if (d == 2) F.push_back(-sys.contacts[i].b);
    else {
      const double f1 = f.stick_force(static_cast<int>(i), 1).value(u);
      F.push_back(f1 >= 0.0 ? f1 : f.stick_force(static_cast<int>(i), 2).value(u));  // the row of the side it leans to
    }
  }
  return F;
}

class Flows {
 public:
  explicit Flows(const LinearSystem& sys) : sys_(sys) {}
  const LinearDomainFlow& operator()(const JointDomain& d) {
    auto it = cache_.find(d);
    if (it == cache_.end()) it = cache_.emplace(d, LinearDomainFlow(sys_, d)).first;
    return it->second;
  }

 private:
  const LinearSystem& sys_;
  std::map<JointDomain, LinearDomainFlow> cache_;
};

// t, x1..xn, v1..vn, F1..Fm.
std::vector<double> row(const LinearSystem& sys, Flows& flows, double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                        const JointDomain& d) {
  const LinearDomainFlow& f = flows(d);
  Eigen::VectorXd u;
  f.augment(x, v, sys.omega * t, u);
  std::vector<double> r{t};
  for (int i = 0; i < x.size(); ++i) r.push_back(x[i]);
  for (int i = 0; i < v.size(); ++i) r.push_back(v[i]);
  for (double F : contact_forces(sys, f, u)) r.push_back(F);
  return r;
}

std::string quoted(const std::string& s) { return gnuplot_quote(s); }

// The motion figure's script: three time panels over the full width, the phase planes below.
std::string motion_script(const LinearSystem& sys, const std::string& title, const std::string& target, const PlotOptions& po,
                          double t_from, double t_to) {
  const int n = sys.dofs(), m = static_cast<int>(sys.contacts.size());
  // The page's canvas (plot.hpp); in a column the legends go below the panels.
  const Canvas canvas = figure_canvas(target, 1100, 3 * 250 + 380, po, 1.05, 1.9);
  const double top = 1.0 - canvas.y(canvas.line * (1.5 + std::count(title.begin(), title.end(), '\n'))), plane = canvas.narrow ? 0.3 : 380.0 / 1130,
               panel = (top - plane) / 3.0;
  std::ostringstream gp;
  gp.precision(12);
  gp << canvas.terminal << gnuplot_output() << "set multiplot title " << quoted(title) << "\n"
     << (canvas.narrow ? "set grid\nset key outside below horizontal samplen 2\nset lmargin 9\nset rmargin 2\n"
                  : "set grid\nset key outside right top vertical samplen 2\nset lmargin 12\nset rmargin 28\n")
     << axis_script("x", plot_axis(t_from, t_to, std::nullopt, 0.0, INFINITY));
  auto at = [&](int k) { gp << "set origin 0," << top - (k + 1) * panel << "\nset size 1," << panel << "\n"; };
  // x(t)
  at(0);
  gp << "set xlabel ''\nset ylabel 'displacement x'\n";
  if (po.yrange) gp << "set yrange [" << (*po.yrange)[0] << ":" << (*po.yrange)[1] << "]\n";
  else gp << "set autoscale y\n";
  gp << "plot ";
  for (int i = 0; i < n; ++i)
    gp << (i ? ", " : "") << "'trajectory.dat' u 1:" << 2 + i << " w l lw 1.5 lc rgb '" << colour(i) << "' t "
       << quoted("x_" + std::to_string(i + 1) + " (DOF " + std::to_string(i + 1) + ")");
  for (int i = 0; i < n; ++i)
    gp << ", 'switching.dat' u 1:" << 2 + i << " w p pt 7 ps 0.7 lc rgb 'black' " << (i ? "notitle" : "t 'switching points'");
  gp << "\n";
  // v(t), belts dashed
  at(1);
  gp << "set autoscale y\nset ylabel 'velocity v'\nplot ";
  for (int i = 0; i < n; ++i)
    gp << (i ? ", " : "") << "'trajectory.dat' u 1:" << 2 + n + i << " w l lw 1.5 lc rgb '" << colour(i) << "' t "
       << quoted("v_" + std::to_string(i + 1) + " (DOF " + std::to_string(i + 1) + ")");
  for (int c = 0; c < m; ++c)
    gp << ", " << sys.contacts[c].V << " w l dt 2 lw 1.2 lc rgb '" << colour(sys.contacts[c].dof) << "' t "
       << quoted("V_" + std::to_string(c + 1) + " (belt of contact " + std::to_string(c + 1) + ")");
  gp << "\n";
  // contact forces, static limits dotted
  at(2);
  gp << "set xlabel 'time t'\nset ylabel 'contact force F'\nset offsets 0,0,graph 0.06,graph 0.06\nplot ";
  for (int c = 0; c < m; ++c) {
    const std::string lc = "lc rgb '" + colour(sys.contacts[c].dof) + "'";
    gp << (c ? ", " : "") << "'trajectory.dat' u 1:" << 2 + 2 * n + c << " w l lw 1.5 " << lc << " t "
       << quoted("F_" + std::to_string(c + 1) + " (contact " + std::to_string(c + 1) + ", DOF " + std::to_string(sys.contacts[c].dof + 1) + ")")
       << ", " << sys.contacts[c].s << " w l dt 3 " << lc << " t " << quoted("±s_" + std::to_string(c + 1)) << ", " << -sys.contacts[c].s
       << " w l dt 3 " << lc << " notitle";
  }
  gp << "\n";
  // one phase plane per contact's DOF
  gp << "set offsets 0,0,0,0\nset autoscale x\nunset logscale x\nset xtics autofreq\nset key outside below horizontal samplen 2\nset rmargin "
     << (canvas.narrow ? 1 : 3) << "\n";
  for (int c = 0; c < m; ++c) {
    const int k = sys.contacts[c].dof;
    const std::string dof = std::to_string(k + 1);
    gp << "set origin " << double(c) / m << ",0\nset size " << 1.0 / m << "," << plane - 0.01 << "\n"
       << "set lmargin " << (m > 2 || canvas.narrow ? 9 : 12) << "\nset xlabel " << quoted("x_" + dof) << "\nset ylabel " << quoted("v_" + dof) << "\n";
    if (po.yrange) gp << "set xrange [" << (*po.yrange)[0] << ":" << (*po.yrange)[1] << "]\n";
    // A column's phase plane is a third of 3.5 in wide: at most about four x tics (1, 2 or 5 times a power of ten).
    if (canvas.narrow && !po.yrange)
      gp << "stats 'trajectory.dat' u " << 2 + k << " nooutput\nr = (STATS_max - STATS_min) / 3.0\ne = r > 0 ? 10**floor(log10(r)) : 1\n"
         << "t = r / e >= 5 ? 5 * e : r / e >= 2 ? 2 * e : e\nset xtics t\n";
    gp << "set title " << quoted("phase plane of DOF " + dof + " (contact " + std::to_string(c + 1) + ")") << "\n"
       << "plot 'trajectory.dat' u " << 2 + k << ":" << 2 + n + k << " w l lw 1.5 lc rgb '" << colour(k) << "' notitle, "
       << sys.contacts[c].V << " w l dt 2 lc rgb 'gray40' t " << quoted("V_" + std::to_string(c + 1)) << ", 'switching.dat' u "
       << 2 + k << ":" << 2 + n + k << " w p pt 7 ps 1.0 lc rgb 'black' t 'switching'\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

SystemMotion orbit_motion(const LinearSystem& sys, const SystemOrbit& o, int per_period, int repeats) {
  SystemMotion m;
  const double h = kTwoPi / sys.omega / per_period, T = kTwoPi * o.periods / sys.omega;
  Flows flows(sys);
  for (int r = 0; r < repeats; ++r)
    for (const SystemSwitchingPoint& q : o.points) {
      SystemSwitchingPoint p = q;
      p.phase += kTwoPi * o.periods * r;
      m.points.push_back(p);
      const LinearDomainFlow& f = flows(q.domain);
      Eigen::VectorXd u0, u;
      f.augment(q.x, q.v, q.phase, u0);
      const double t0 = q.phase / sys.omega, dt = q.duration / sys.omega;
      const int steps = std::max(2, static_cast<int>(std::ceil(dt / h)));
      for (int s = 0; s <= steps; ++s) {
        f.advance(u0, dt * s / steps, u);
        m.samples.push_back(SystemSample{t0 + dt * s / steps + T * r, f.x(u), f.v(u), q.domain});
      }
    }
  return m;
}

std::string draw_system_motion(const LinearSystem& sys, const SystemMotion& m, double t_from, double t_to,
                               const std::string& title, const std::string& target, const PlotOptions& po) {
  Flows flows(sys);
  PlotData traj{"trajectory.dat", {}}, sw{"switching.dat", {}};
  for (const SystemSample& s : m.samples)
    if (s.t >= t_from && s.t <= t_to) traj.rows.push_back(row(sys, flows, s.t, s.x, s.v, s.domain));
  for (const SystemSwitchingPoint& q : m.points)
    if (const double t = q.phase / sys.omega; t >= t_from && t <= t_to) sw.rows.push_back(row(sys, flows, t, q.x, q.v, q.domain));
  if (traj.rows.empty()) return "no sample in the time window [" + num(t_from) + ", " + num(t_to) + "]";
  if (sw.rows.empty()) sw.rows.push_back(std::vector<double>(traj.rows.front().size(), NAN));  // gnuplot needs a point
  return run_gnuplot(motion_script(sys, title, target, po, t_from, t_to), {traj, sw}, target, po.keep_dir);
}

namespace {

// Per branch point: value, then per switching point j its phase (unwrapped along the branch),
// x's and v's, then the multipliers' moduli (NaN where not transversal).
std::vector<std::vector<double>> branch_rows(const SystemBranch& b, int n) {
  std::vector<std::vector<double>> rows;
  std::vector<double> last;
  for (const SystemBranchPoint& p : b.points) {
    std::vector<double> r{p.value};
    for (std::size_t j = 0; j < p.orbit.points.size(); ++j) {
      const SystemSwitchingPoint& q = p.orbit.points[j];
      double ph = reduced_phase(q.phase);
      if (!last.empty()) ph += kTwoPi * std::round((last[r.size()] - ph) / kTwoPi);  // no jump at 2π
      r.push_back(ph);
      for (int i = 0; i < n; ++i) r.push_back(q.x[i]);
      for (int i = 0; i < n; ++i) r.push_back(q.v[i]);
    }
    for (int k = 0; k < 2 * n; ++k)
      r.push_back(p.orbit.transversal && k < static_cast<int>(p.orbit.eigenvalues.size()) ? std::abs(p.orbit.eigenvalues[k]) : NAN);
    rows.push_back(r);
    last = r;
  }
  return rows;
}

// Runs of stable points (each joined to the next point, so that the line is unbroken) and of the
// others, as blank-line separated blocks.
void split_by_stability(const SystemBranch& b, const std::vector<std::vector<double>>& rows, PlotData& stable, PlotData& other) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool s = b.points[i].orbit.transversal && b.points[i].orbit.stable;
    PlotData& d = s ? stable : other;
    if (i > 0 && (b.points[i - 1].orbit.transversal && b.points[i - 1].orbit.stable) != s) {
      d.rows.push_back({});
      if (!s) d.rows.push_back(rows[i - 1]);  // the dashed run starts where the solid one ended
    }
    d.rows.push_back(rows[i]);
    if (s && i + 1 < rows.size() && !(b.points[i + 1].orbit.transversal && b.points[i + 1].orbit.stable)) d.rows.push_back(rows[i + 1]);
  }
  if (stable.rows.empty()) stable.rows.push_back(std::vector<double>(rows.front().size(), NAN));
  if (other.rows.empty()) other.rows.push_back(std::vector<double>(rows.front().size(), NAN));
}

}  // namespace

std::string draw_system_branch(const LinearSystem& sys, const SystemBranch& b, const std::string& target, const PlotOptions& po) {
  const int n = sys.dofs(), M = static_cast<int>(b.word.size());
  const std::vector<std::vector<double>> rows = branch_rows(b, n);
  PlotData stable{"stable.dat", {}}, other{"unstable.dat", {}}, ends{"ends.dat", {rows.front(), rows.back()}};
  split_by_stability(b, rows, stable, other);
  const int stride = 1 + 2 * n;  // per switching point
  auto col = [&](int j, int within) { return 2 + j * stride + within; };
  const std::string p = b.param.name();
  std::ostringstream gp;
  gp.precision(12);
  const Canvas c = figure_canvas(target, 1200, 1100, po, 0.92, 2.0);
  gp << c.terminal << gnuplot_output() << "set multiplot layout " << (c.narrow ? "4,1" : "2,2") << " title "
     << quoted("branch of " + structure_text(joint_word(b.word)) + (b.periods != 1 ? " (N = " + std::to_string(b.periods) + ")" : "") + " in " +
               param_text(p) + ": " + std::to_string(n) + " DOFs\nsolid stable, dashed unstable or not transversal, circles the ends")
     << "\nset grid\nset key outside below horizontal maxrows 4 samplen 2 font small\nset xlabel " << quoted(param_text(p)) << "\n";
  double lo = rows.front()[0], hi = rows.back()[0];
  gp << axis_script("x", plot_axis(std::min(lo, hi), std::max(lo, hi), po.xrange, 0.04, INFINITY));
  // One curve per (switching point, coordinate): solid on the stable runs, dashed on the others.
  // `marker_of(k)`: a point type telling the switching points apart where colours are per DOF (0: none).
  auto curves = [&](const std::vector<std::pair<int, std::string>>& cols, auto colour_of, auto marker_of) {
    std::ostringstream c;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const int pt = marker_of(k);
      const std::string style = (pt ? " w lp pt " + std::to_string(pt) + " pi 6 ps 0.8" : std::string(" w l")) + " lw 1.8 lc rgb '" + colour_of(k) + "'";
      c << (k ? ", " : "") << "'stable.dat' u 1:" << cols[k].first << style << " t " << quoted(cols[k].second) << ", 'unstable.dat' u 1:"
        << cols[k].first << style << " dt 2 notitle";
    }
    for (std::size_t k = 0; k < cols.size(); ++k)
      c << ", 'ends.dat' u 1:" << cols[k].first << " w p pt 6 ps 2.2 lw 1.5 lc rgb 'black' " << (k ? "notitle" : "t 'branch ends'");
    return c.str();
  };
  std::vector<std::pair<int, std::string>> phases, xs, vs, mus;
  for (int j = 0; j < M; ++j) {
    const std::string at = " at point " + std::to_string(j + 1) + " " + joint_domain_text(b.word[j]);
    phases.push_back({col(j, 0), "phase" + at});
    for (int i = 0; i < n; ++i) xs.push_back({col(j, 1 + i), "x_" + std::to_string(i + 1) + " (DOF " + std::to_string(i + 1) + ")" + at});
    for (int i = 0; i < n; ++i) vs.push_back({col(j, 1 + n + i), "v_" + std::to_string(i + 1) + " (DOF " + std::to_string(i + 1) + ")" + at});
  }
  for (int k = 0; k < 2 * n; ++k) mus.push_back({2 + M * stride + k, "|μ_" + std::to_string(k + 1) + "|"});
  auto by_index = [](std::size_t k) { return colour(static_cast<int>(k)); };
  auto by_dof = [n](std::size_t k) { return colour(static_cast<int>(k) % n); };
  auto none = [](std::size_t) { return 0; };
  auto by_point = [n](std::size_t k) {
    static const int kTypes[] = {1, 2, 4, 8, 10, 12, 3, 14};
    return kTypes[(k / n) % 8];
  };
  gp << "set ylabel " << (c.narrow ? "'phase Ωt (unwrapped)'" : "'switching phase Ωt (unwrapped along the branch)'") << "\nplot " << curves(phases, by_index, none) << "\n";
  gp << "set ylabel 'switching displacements x'\n";
  if (po.yrange) gp << "set yrange [" << (*po.yrange)[0] << ":" << (*po.yrange)[1] << "]\n";
  gp << "plot " << curves(xs, by_dof, by_point) << "\nset autoscale y\n";
  gp << "set ylabel 'switching velocities v'\nplot " << curves(vs, by_dof, by_point) << "\n";
  gp << "set ylabel 'multiplier moduli |μ|'\nset yrange [0:1.1<*]\nplot " << curves(mus, by_index, none)
     << ", 1 w l dt 3 lw 1.5 lc rgb 'black' t '|μ| = 1'\nunset multiplot\n";
  return run_gnuplot(gp.str(), {stable, other, ends}, target, po.keep_dir);
}

}  // namespace stickslip::cli
