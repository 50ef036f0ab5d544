// stickslip simulate: the event-driven exact simulation and its steady state.
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "sweep_output.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "scene.hpp"
#include "simulation_output.hpp"
#include "system_plot.hpp"
#include "stickslip/error.hpp"
#include "stickslip/section.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/structure.hpp"
#include "stickslip/system_simulator.hpp"

namespace stickslip::cli {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;


class Simulate : public Command {
 public:
  explicit Simulate(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    add_number(*sub_, "--x0", x0_, "initial displacement (default 0)");
    add_number(*sub_, "--y0", y0_, "initial velocity (default V)");
    add_number(*sub_, "--phase0", phase0_, "initial phase Ωt (default 0)");
    add_number(*sub_, "--periods", periods_, "simulated length in excitation periods 2π/Ω; unforced (A0 = 0) in free-oscillation periods 2π/√c (default " +
               num(SimulateOptions{}.periods) + ")");
    add_integer(*sub_, "--samples", samples_, "dense samples per period for --csv/--plot, in [1, 100000] (default 200)");
    sub_->add_option("--csv", csv_, "write the dense trajectory: t,x,y,F1,F2,map");
    sub_->add_option("--plot", plot_, "draw x, y, forces against time and the phase plane (PNG)");
    sub_->add_option("--section", section_, "Poincaré section of the whole run: stroboscopic (x, y at each period's end), stick "
                                            "(each stick's start) or V (every switching point on y = V); --csv, --json and --plot then carry its points");
    plot_flags_.add_to(*sub_, "the time window of the time panels; default the last two periods of the orbit",
                       "the displacement x, in the x(t) panel and across the phase plane");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    plot_options_ = plot_flags_.resolve("simulate");
    if (const Scene file = scene_.read(true); file.several) return several(*file.several);
    const Scene scene = scene_.resolve("simulate");
    const Parameters& p = scene.params;
    State init = scene.initial();
    if (sub_->count("--x0")) init.x = x0_;
    if (sub_->count("--y0")) init.y = y0_;
    if (sub_->count("--phase0")) init.phase = phase0_;
    SimulateOptions so;
    so.periods = periods_;
    if (sub_->count("--samples") && !(samples_ >= 1 && samples_ <= 100000))
      throw InputError("simulate: --samples " + std::to_string(samples_) + " must be in [1, 100000] (samples per period for --csv/--plot)");
    const std::optional<SectionKind> section = section_kind();
    if ((!csv_.empty() || !plot_.empty()) && !section) so.samples_per_period = samples_;
    const auto t0 = std::chrono::steady_clock::now();
    ProgressReport progress("simulate");
    so.progress = progress.callback();
    const SimulationResult r = simulate(p, init, so);
    progress.finish();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r.stop == SimulationStop::observer)
      return report_interrupted("simulate", "after " + num(r.simulated_periods, 6) + " of " + num(periods_) + " " + run_period_unit(p));
    if (section) return with_section(p, init, r, *section, so, ms);
    const std::vector<SwitchingPoint> points = canonical_points(r.steady);
    const bool periodic = r.steady.kind == SteadyKind::periodic;

    if (!csv_.empty()) write_csv(r, provenance(p, options_json(so)));
    if (!plot_.empty()) {
      const std::string why = draw(p, r);
      if (!why.empty()) {
        std::cerr << "stickslip simulate: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) {
      const nlohmann::json j = simulation_json(p, r, init, periods_, ms);
      std::cout << with_provenance(j, p, options_json(so)).dump(2) << '\n';
    } else {
      std::cout << "parameters: " << parameters_text(p) << '\n'
                << "initial state: x0 = " << num(init.x) << ", y0 = " << num(init.y) << ", phase0 = " << num(init.phase)
                << "; " << simulated_length(r, p) << " (" << r.points.size() << " maps, " << fixed(ms, 1) << " ms)\n"
                << "steady state: " << steady_label(r.steady, true);
      if (periodic) std::cout << " (closure " << num(r.steady.closure, 2) << ")";
      else std::cout << ": " << r.steady.reason;
      std::cout << '\n';
      if (r.steady.degenerate) std::cout << "degenerate orbit: " << r.steady.degeneracy << '\n';
      if (!points.empty()) {
        // Forced by phase Ωt; unforced by time from the first point, since Ω means nothing there.
        const bool forced = p.A0 != 0.0;
        NumberTable t({{"x", 13, 10, 15}, {forced ? "phase" : "t", 15, 10, 15}, {"F1", 15, 6, 15}, {"F2", 15, 6, 15},
                       {"duration", 11, 6, 11}});
        for (const SwitchingPoint& q : points)
          t.add("  " + map_name(q.map) + "  ",
                {q.x, forced ? reduced_phase(q.phase) : (q.phase - points.front().phase) / p.omega, q.F1, q.F2,
                 forced ? q.duration : q.duration / p.omega});
        std::cout << (forced ? "switching points of one period (each the start of its map; phase = Ωt mod 2π):\n"
                             : "switching points of one period (each the start of its map; t from the first point; duration in time):\n")
                  << t.str("  map");
      }
    }
    if (r.steady.kind == SteadyKind::unsettled) {
      std::cerr << "stickslip simulate: " << r.steady.reason << '\n';
      return 1;
    }
    return 0;
  }

 private:
  std::optional<SectionKind> section_kind() const {
    if (!sub_->count("--section")) return std::nullopt;
    const std::optional<SectionKind> k = section_from_name(section_);
    if (!k) throw InputError("simulate: --section " + section_ + " is not a section; allowed: stroboscopic, stick, V");
    return k;
  }

  // The run's section points: --csv, --json and --plot carry them, the text shows the last few. A
  // section the motion never meets is no answer (exit 1), not an empty success.
  int with_section(const Parameters& p, const State& init, const SimulationResult& r, SectionKind kind, const SimulateOptions& so,
                   double ms) const {
    const std::vector<SectionPoint> pts = section_points(p, init, r, kind);
    const std::string name = section_name(kind);
    // A stroboscopic point's phase is φ0 + 2πk exactly; reduced, rounding would show it as 0 or 2π.
    auto phase = [&](const SectionPoint& q) { return reduced_phase(kind == SectionKind::stroboscopic ? init.phase : q.phase); };
    if (pts.empty()) {
      std::cerr << "stickslip simulate: the motion never meets the " << name << " section in the " << num(r.simulated_periods)
                << " periods simulated (" << steady_label(r.steady, true) << ")\n";
      return 1;
    }
    if (!csv_.empty()) write_section_csv(pts, p, phase, provenance(p, options_json(so)));
    if (!plot_.empty()) {
      const std::string why = draw_section(p, r, pts, kind);
      if (!why.empty()) {
        std::cerr << "stickslip simulate: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) {
      nlohmann::json j = simulation_json(p, r, init, periods_, ms);
      // The contract's rows [phase, x, v]: the phase Ωt along the run, not reduced (t = phase/Ω).
      nlohmann::json rows = nlohmann::json::array(), maps = nlohmann::json::array();
      for (const SectionPoint& q : pts) {
        rows.push_back({q.phase, q.x, q.y});
        maps.push_back(q.map);
      }
      j["section"] = rows;
      j["section_kind"] = name;
      j["section_maps"] = maps;  // the map each point starts (0 a stick)
      std::cout << with_provenance(j, p, options_json(so)).dump(2) << '\n';
      return 0;
    }
    std::cout << "parameters: " << parameters_text(p) << '\n'
              << "initial state: x0 = " << num(init.x) << ", y0 = " << num(init.y) << ", phase0 = " << num(init.phase) << "; "
              << simulated_length(r, p) << " (" << r.points.size() << " maps, " << fixed(ms, 1) << " ms)\n"
              << "steady state: " << steady_label(r.steady, true) << '\n'
              << "section " << name << ": " << pts.size() << " points" << (pts.size() > 5 ? "; the last 5" : "") << ":\n";
    NumberTable t({{"t", 15, 6, 15}, {"x", 15, 10, 15}, {"y", 15, 10, 15}, {"phase", 15, 10, 15}});
    for (std::size_t k = pts.size() > 5 ? pts.size() - 5 : 0; k < pts.size(); ++k)
      t.add("  " + map_name(pts[k].map) + "  ", {pts[k].phase / p.omega, pts[k].x, pts[k].y, phase(pts[k])});
    std::cout << t.str("  map");
    return 0;
  }

  template <class Phase>
  void write_section_csv(const std::vector<SectionPoint>& pts, const Parameters& p, Phase phase, const nlohmann::json& provenance) const {
    OutputFile f(csv_);
    std::ostream& out = f.stream();
    out.precision(17);
    out << "t,x,y,phase,map\n";
    for (const SectionPoint& q : pts) out << q.phase / p.omega << ',' << q.x << ',' << q.y << ',' << phase(q) << ',' << q.map << '\n';
    f.commit();
    write_csv_provenance(csv_, provenance);
  }

  // The section's points: (x, y) for the stroboscopic one, (phase, x) on y = V.
  std::string draw_section(const Parameters& p, const SimulationResult& r, const std::vector<SectionPoint>& pts, SectionKind kind) const {
    const bool strobe = kind == SectionKind::stroboscopic;
    PlotData d{"section.dat", {}};
    for (const SectionPoint& q : pts) d.rows.push_back(strobe ? std::vector<double>{q.x, q.y} : std::vector<double>{reduced_phase(q.phase), q.x});
    const std::string title = "Poincaré section " + section_name(kind) + " (" + std::to_string(pts.size()) + " points, " +
                              (r.steady.kind == SteadyKind::periodic ? orbit_text(Structure::from_maps(r.steady.maps, r.steady.periods)) : "not periodic") + ")";
    const Canvas canvas = figure_canvas(plot_, 1000, 800, plot_options_, 0.8, 1.0);
    const PanelLayout layout = panel_layout(canvas, 1, 1, title + "\n" + scene_title(p), 0, 0, false);
    std::ostringstream gp;
    gp << canvas.terminal << gnuplot_output() << layout.multiplot << "set grid\nunset key\n"
       << (strobe ? "set xlabel 'x'\nset ylabel 'y = dx/dt'\n" : "set xlabel 'phase Ωt mod 2π'\nset ylabel 'x'\n")
       << "plot 'section.dat' u 1:2 w p pt 7 ps 0.4 lc rgb '#1f4e9c'\nunset multiplot\n";
    return run_gnuplot(gp.str(), {d}, plot_, plot_options_.keep_dir);
  }

  // A scene of several masses (docs/several-masses.md): the n-DOF simulator, its steady word
  // (joint_word.hpp) and one period's switching points, each with every DOF's x and v.
  int several(const SystemScene& sc) const {
    const LinearSystem& sys = sc.system;
    const int n = sys.dofs();
    for (const char* opt : {"--x0", "--y0", "--section"})
      if (sub_->count(opt))
        throw InputError(std::string("simulate: ") + opt + " does not apply to a scene of several masses (give [initial] x0 and v0 lists in the scene; sections are of one mass yet)");
    if (const std::string o = scene_.first_override(); !o.empty())
      throw InputError("simulate: " + o + " does not apply to a scene of several masses (its values are in [system] and [[contact]])");
    SystemState init = sc.initial();
    if (sub_->count("--phase0")) init.phase = phase0_;
    SimulateOptions so;
    so.periods = periods_;
    if (sub_->count("--samples") && !(samples_ >= 1 && samples_ <= 100000))
      throw InputError("simulate: --samples " + std::to_string(samples_) + " must be in [1, 100000] (samples per period for --csv/--plot)");
    if (!csv_.empty() || !plot_.empty()) so.samples_per_period = samples_;
    const auto t0 = std::chrono::steady_clock::now();
    ProgressReport progress("simulate");
    so.progress = progress.callback();
    const SystemSimulation r = simulate(sys, init, so);
    progress.finish();
    if (r.stop == SimulationStop::observer)
      return report_interrupted("simulate", "after " + num(r.simulated_periods, 6) + " of " + num(periods_) + " periods");
    if (!csv_.empty()) write_system_csv(r, n);
    if (!plot_.empty())
      if (const std::string why = draw_several(sys, r); !why.empty()) {
        std::cerr << "stickslip simulate: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const bool periodic = r.steady.kind == SteadyKind::periodic;
    const std::vector<SystemSwitchingPoint> points = canonical_points(r.steady);
    auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
    const bool forced = !sys.forcing.isZero(), one = sys.contacts.size() == 1;  // one contact: maps 0, 1, 2 as for one mass
    const std::string unit = forced ? "excitation periods" : "free-oscillation periods";
    if (scene_.json()) {
      nlohmann::json j;
      j["structure"] = periodic ? nlohmann::json(joint_word(r.steady.maps)) : nlohmann::json(nullptr);
      j["periods"] = periodic ? nlohmann::json(r.steady.periods) : nlohmann::json(nullptr);
      j["dofs"] = n;
      j["contacts"] = sys.contacts.size();
      j["points"] = nlohmann::json::array();
      for (const SystemSwitchingPoint& q : points)
        j["points"].push_back({{"map", one ? nlohmann::json(q.domain[0]) : nlohmann::json(joint_domain_text(q.domain))},
                               {"contact", q.contact + 1}, {"x", vec(q.x)}, {"v", vec(q.v)},
                               {"phase", reduced_phase(q.phase)}, {"duration", q.duration}});
      j["steady"] = steady_kind_name(r.steady.kind);
      if (!periodic) j["reason"] = r.steady.reason;
      j["closure"] = periodic ? nlohmann::json(r.steady.closure) : nlohmann::json(nullptr);
      j["initial"] = {{"x0", vec(init.x)}, {"v0", vec(init.v)}, {"phase0", init.phase}};
      j["simulated_periods"] = r.simulated_periods;
      j["requested_periods"] = periods_;
      j["period_unit"] = unit;
      j["stop"] = simulation_stop_name(r.stop);
      j["stop_detail"] = r.message;
      j["maps_applied"] = r.points.size();
      j["time_ms"] = ms;
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << "system: " << n << " DOFs, " << sys.contacts.size() << " contact" << (sys.contacts.size() > 1 ? "s" : "")
                << (forced ? ", omega = " + num(sys.omega) : std::string(", unforced")) << '\n'
                << "initial state: x0 = " << list(init.x) << ", v0 = " << list(init.v) << ", phase0 = " << num(init.phase) << "; "
                << num(r.simulated_periods) << " " << unit << " simulated (" << r.points.size() << " segments, " << fixed(ms, 1) << " ms)\n"
                << "steady state: ";
      if (periodic) std::cout << "periodic " << joint_describe(r.steady.maps, r.steady.periods) << " (closure " << num(r.steady.closure, 2) << ")";
      else std::cout << steady_kind_name(r.steady.kind) << ": " << r.steady.reason;
      std::cout << '\n';
      if (!points.empty()) {
        std::cout << "switching points of one period (each the start of its joint domain; phase = Ωt mod 2π; c: the contact that switched):\n";
        for (const SystemSwitchingPoint& q : points)
          std::cout << "  " << joint_domain_text(q.domain) << "  c" << q.contact + 1 << "  phase " << fixed(reduced_phase(q.phase), 10, 13)
                    << "  duration " << fixed(q.duration, 6, 9) << "  x = " << list(q.x) << "  v = " << list(q.v) << '\n';
      }
    }
    if (r.steady.kind == SteadyKind::unsettled) {
      std::cerr << "stickslip simulate: " << r.steady.reason << '\n';
      return 1;
    }
    return 0;
  }

  // The last two periods of the steady state (one run period each when it is not periodic), or --xrange.
  std::string draw_several(const LinearSystem& sys, const SystemSimulation& r) const {
    const double t_end = r.final_state.phase / sys.omega;
    const bool periodic = r.steady.kind == SteadyKind::periodic;
    const double T = sys.forcing.isZero() ? run_period(sys) : kTwoPi * (periodic ? r.steady.periods : 1) / sys.omega;
    const PlotOptions& po = plot_options_;
    const double from = po.xrange ? (*po.xrange)[0] : t_end - 2.0 * T, to = po.xrange ? (*po.xrange)[1] : t_end;
    const std::string title = "simulate: " + std::to_string(sys.dofs()) + " DOFs, " + std::to_string(sys.contacts.size()) + " contact(s)" +
                              (sys.forcing.isZero() ? std::string(", unforced") : ", Ω = " + num(sys.omega)) + "; steady state " +
                              (periodic ? structure_text(joint_describe(r.steady.maps, r.steady.periods)) : std::string(steady_kind_name(r.steady.kind)));
    const std::string why = draw_system_motion(sys, SystemMotion{r.samples, r.points}, from, to, title, plot_, po);
    if (!why.empty() && po.xrange) throw InputError("simulate: --xrange " + num(from) + "," + num(to) + ": " + why + "; the run covers t in [0, " + num(t_end) + "]");
    return why;
  }

  // t, x1..xn, v1..vn, map (the joint domain: a digit for one contact, else "[01]").
  void write_system_csv(const SystemSimulation& r, int n) const {
    OutputFile f(csv_);
    std::ostream& out = f.stream();
    out.precision(12);
    out << "t";
    for (const char* q : {"x", "v"})
      for (int i = 1; i <= n; ++i) out << ',' << q << i;
    out << ",map\n";
    std::size_t k = 0;
    for (const SystemSample& s : r.samples) {
      if ((++k & 0xffff) == 0 && interrupted()) throw Interrupted();
      out << s.t;
      for (int i = 0; i < n; ++i) out << ',' << s.x[i];
      for (int i = 0; i < n; ++i) out << ',' << s.v[i];
      out << ',' << joint_domain_text(s.domain) << '\n';
    }
    f.commit();
  }

  static std::string list(const Eigen::VectorXd& v) {
    std::string s = "[";
    for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i], 10);
    return s + "]";
  }


  // "400 excitation periods simulated" (unforced: "free-oscillation periods of 6.28"), or how far
  // it got and why it stopped there.
  std::string simulated_length(const SimulationResult& r, const Parameters& p) const {
    const std::string unit = std::string(run_period_unit(p)) + (p.A0 != 0.0 ? "" : " of " + num(run_period(p), 6));
    const bool whole = r.stop == SimulationStop::end_of_time || r.stop == SimulationStop::stuck;
    if (whole) return num(r.simulated_periods) + " " + unit + " simulated";
    return num(r.simulated_periods, 10) + " of " + num(periods_) + " " + unit + " simulated (" +
           (r.stop == SimulationStop::settled ? "stopped once settled" : r.message) + ")";
  }

  void write_csv(const SimulationResult& r, const nlohmann::json& provenance) const {
    OutputFile f(csv_);
    std::ostream& out = f.stream();
    out.precision(12);
    out << "t,x,y,F1,F2,map\n";
    std::size_t i = 0;
    for (const TrajectorySample& s : r.samples) {
      if ((++i & 0xffff) == 0 && interrupted()) throw Interrupted();
      out << s.t << ',' << s.x << ',' << s.y << ',' << s.F1 << ',' << s.F2 << ',' << s.map << '\n';
    }
    f.commit();
    write_csv_provenance(csv_, provenance);
  }

  // One period of the steady state in time (2πN/Ω; unforced its maps' sum), else one run period.
  static double orbit_time(const Parameters& p, const SteadyState& st) {
    if (p.A0 != 0.0) return std::max(1, st.periods) * kTwoPi / p.omega;
    double phase = 0.0;
    for (const SwitchingPoint& q : st.points) phase += q.duration;
    return phase > 0.0 ? phase / p.omega : run_period(p);
  }

  // The paper's Figs. 17-22: x, y and forces against time over the last periods, and the phase
  // plane, switching points marked.
  std::string draw(const Parameters& p, const SimulationResult& r) const {
    const double t_end = r.final_state.phase / p.omega;
    const PlotOptions& po = plot_options_;
    const double t_from = po.xrange ? (*po.xrange)[0] : t_end - 2.0 * orbit_time(p, r.steady);
    const double t_to = po.xrange ? (*po.xrange)[1] : t_end;
    PlotData traj{"trajectory.dat", {}}, sw{"switching.dat", {}};
    for (const TrajectorySample& s : r.samples)
      if (s.t >= t_from && s.t <= t_to) traj.rows.push_back({s.t, s.x, s.y, s.F1, s.F2, double(s.map)});
    for (const SwitchingPoint& q : r.points)
      if (q.phase / p.omega >= t_from && q.phase / p.omega <= t_to) sw.rows.push_back({q.phase / p.omega, q.x, p.V, q.F1, q.F2, double(q.map)});
    if (traj.rows.empty())
      throw InputError("simulate: --xrange " + num(t_from) + "," + num(t_to) + ": no sample in it; the run covers t in [0, " + num(t_end) + "]");
    if (sw.rows.empty()) sw.rows.push_back({NAN, NAN, NAN, NAN, NAN, NAN});
    const std::string xrange = "set xrange [" + num(t_from, 17) + ":" + num(t_to, 17) + "]\n";
    const std::string yrange = range_script("y", po.yrange, "");
    const std::string title = r.steady.kind == SteadyKind::periodic
                                  ? orbit_text(Structure::from_maps(r.steady.maps, r.steady.periods))
                                  : "not periodic";
    std::ostringstream gp;
    // The page's canvas and panels (plot.hpp): 2×2, or one column of four in a column; the legends
    // inside the panels.
    const Canvas canvas = figure_canvas(plot_, 1400, 1000, po, 0.72, 1.9);
    const PanelLayout layout = panel_layout(canvas, canvas.narrow ? 4 : 2, canvas.narrow ? 1 : 2, title + "\n" + scene_title(p), 0, 0, false);
    gp << canvas.terminal << gnuplot_output() << layout.multiplot
       << "set grid\nset key top right" << (canvas.narrow ? " font small samplen 1" : "") << "\n" << xrange << yrange
       << "set offsets 0, 0, graph 0.05, graph 0.05\n"  // curves clear of the frame (a range given is kept)
       << "set xlabel 't'\nset ylabel 'x'\n"
       << "plot 'trajectory.dat' u 1:2 w l lw 1.5 lc rgb '#1f4e9c' t 'displacement', "
          "'switching.dat' u 1:2 w p pt 7 ps 1.2 lc rgb 'black' t 'switching points'\n"
       << "set autoscale y\nset ylabel 'y = dx/dt'\n"
       << "plot 'trajectory.dat' u 1:3 w l lw 1.5 lc rgb '#1f4e9c' t 'velocity', " << p.V
       << " w l dt 2 lc rgb 'gray40' t 'belt speed V', 'switching.dat' u 1:3 w p pt 7 ps 1.2 lc rgb 'black' t ''\n"
       << "set ylabel 'force'\n"
       << "plot 'trajectory.dat' u 1:4 w l lw 1.5 lc rgb '#c0392b' t 'F_1', 'trajectory.dat' u 1:5 w l lw 1.5 lc rgb "
          "'#27ae60' t 'F_2', 0 w l dt 2 lc rgb 'gray40' t '', 'switching.dat' u 1:4 w p pt 7 ps 1 lc rgb 'black' t '', "
          "'switching.dat' u 1:5 w p pt 6 ps 1 lc rgb 'black' t ''\n"
       << "set autoscale y\n" << range_script("x", po.yrange, "set autoscale x\n")
       << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\nset xlabel 'x'\nset ylabel 'y'\n"
       << "plot 'trajectory.dat' u 2:3 w l lw 1.5 lc rgb '#1f4e9c' t 'phase trajectory', " << p.V
       << " w l dt 2 lc rgb 'gray40' t 'y = V', 'switching.dat' u 2:3 w p pt 7 ps 1.4 lc rgb 'black' t 'switching points'\n"
       << "unset multiplot\n";
    return run_gnuplot(gp.str(), {traj, sw}, plot_, po.keep_dir);
  }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  PlotOptions plot_options_;
  double x0_ = 0.0, y0_ = 0.0, phase0_ = 0.0, periods_ = SimulateOptions{}.periods;
  int samples_ = 200;
  std::string csv_, plot_, section_;
};

}  // namespace

std::unique_ptr<Command> make_simulate(CLI::App& sub) { return std::make_unique<Simulate>(sub); }

}  // namespace stickslip::cli
