// stickslip solve: the periodic orbit of a structure, with admissibility and stability.
#include <CLI/CLI.hpp>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "no_contact_output.hpp"
#include "numbers.hpp"
#include "orbit_output.hpp"
#include "plot.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "stickslip/error.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/system_orbit.hpp"
#include "system_solve.hpp"

namespace stickslip::cli {

namespace {

// What the simulator sees instead, for the one-line reason of a failed solve.
std::string simulated_instead(const Parameters& p, const ProgressObserver& progress) {
  SimulateOptions so;
  so.progress = progress;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, so);
  switch (r.steady.kind) {
    case SteadyKind::periodic:
      return "the simulated steady state is " + Structure::from_maps(r.steady.maps, r.steady.periods).describe() +
             (r.steady.degenerate ? ", a degenerate orbit: its " + r.steady.degeneracy : "");
    case SteadyKind::no_contact: return "the simulated motion does not reach y = V";
    case SteadyKind::stuck: return "the simulated mass sticks to the belt";
    case SteadyKind::unsettled: return "the simulation does not settle";
  }
  return "";
}

class Solve : public Command {
 public:
  explicit Solve(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    sub_->add_option("--structure", structure_, "mapping structure in the paper's notation, e.g. \"(02)^2 01\"");
    add_integer(*sub_, "--periods", periods_, "excitation periods N of the orbit (default: the scene's, " + std::to_string(Scene{}.periods) + ")", 1, 4096)->check(CLI::Range(1, 4096));
    add_numbers(*sub_, "--guess", guess_, 2, "first switching point X,PHASE (the start of the first applied map)");
    sub_->add_option("--solver", solver_, "newton (default) or ceres")->check(CLI::IsMember({"newton", "ceres"}));
    add_number(*sub_, "--tol", tol_, "scaled residual tolerance (default " + num(SolveOptions{}.tolerance) + ")");
    sub_->add_option("--plot", plot_, "scenes of several masses: draw the orbit's motion over two periods (PNG)");
    plot_flags_.add_to(*sub_, "the time window; default two periods from the first switching point",
                       "the displacement x, in the x(t) panel and across the phase planes");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    plot_options_ = plot_flags_.resolve("solve");
    if (const Scene file = scene_.read(true); file.several) return several(*file.several);
    for (const char* opt : {"--plot", "--xrange", "--yrange", "--keep-plot-data"})
      if (sub_->count(opt)) throw InputError(std::string("solve: ") + opt + " applies to scenes of several masses; one mass: simulate --plot draws the motion");
    const Scene scene = scene_.resolve("solve");
    const Parameters& p = scene.params;
    std::string text = structure_;
    if (text.empty() && scene.structure) text = *scene.structure;
    if (text.empty()) throw InputError("solve: --structure is required (e.g. --structure 201), or [orbit] structure in the scene");
    const int N = sub_->count("--periods") ? periods_ : scene.periods;
    SolveOptions so;
    so.tolerance = tol_;
    check_option("solve", "--tol", tol_, so);  // for every structure, NM's too
    if (text == "NM") return solve_no_contact_command(scene, scene_.json(), guess_, N, tol_);
    if (text == "sliding") return solve_sliding_command(scene, scene_.json());
    const Structure s = Structure::parse(text, N);
    so.solver = solver_ == "ceres" ? SolverKind::ceres : SolverKind::newton;
    if (guess_.size() == 2) so.guess = Eigen::Vector2d(guess_[0], guess_[1]);
    else if (scene.guess && structure_.empty()) so.guess = Eigen::Vector2d((*scene.guess)[0], (*scene.guess)[1]);
    ProgressReport progress("solve");
    so.progress = progress.callback();
    const Orbit o = solve(s, p, so);
    std::string why = o.reason;
    // What the simulator sees, unless the solve already says (it seeds from a simulation).
    if (!o.ok() && o.end == SolveEnd::finished && !o.simulated_elsewhere)
      why += "; " + simulated_instead(p, progress.callback());
    progress.finish();
    if (o.end == SolveEnd::stopped || interrupted())
      return report_interrupted("solve", o.ok() ? "after finding an orbit" : "before an orbit was found");

    if (scene_.json()) {
      const nlohmann::json j = orbit_json(s, p, o, solver_, why);
      std::cout << with_provenance(j, p, options_json(so)).dump(2) << '\n';
    } else {
      print_text(s, p, o);
    }
    if (!o.ok()) {
      std::cerr << "stickslip solve: no admissible orbit of " << s.str() << (p.A0 == 0.0 ? " at V = " + num(p.V) : " at omega = " + num(p.omega)) << ": " << why
                << '\n';
      return 1;
    }
    return 0;
  }

 private:
  // A scene of several masses: the n-DOF orbit solver (cli/system_solve.cpp).
  int several(const SystemScene& sc) const {
    for (const char* opt : {"--guess", "--solver"})
      if (sub_->count(opt))
        throw InputError(std::string("solve: ") + opt + " does not apply to a scene of several masses yet (it is seeded by simulation from [initial], and solved by Newton)");
    if (const std::string o = scene_.first_override(); !o.empty())
      throw InputError("solve: " + o + " does not apply to a scene of several masses (its values are in [system] and [[contact]])");
    const double tol = sub_->count("--tol") ? tol_ : SystemOrbitOptions{}.tolerance;
    return solve_several(sc, scene_.path(), structure_, sub_->count("--periods") ? std::optional<int>(periods_) : std::nullopt, tol,
                         scene_.json(), plot_, plot_options_);
  }

  // Forced orbits by phase Ωt (the paper's); unforced ones by time, since Ω means nothing there.
  static void print_points(const Parameters& p, const Orbit& o) {
    const bool unforced = p.A0 == 0.0;
    std::cout << (unforced ? "switching points (application order; t from the first point; duration in time):\n"
                           : "switching points (application order; phase = Ωt mod 2π; duration in phase):\n");
    NumberTable t({{"x", 13, 10, 15}, {unforced ? "t" : "phase", 15, 10, 15}, {"duration", 15, 8, 15}, {"F1", 15, 6, 15},
                   {"F2", 15, 6, 15}});
    for (const OrbitPoint& q : o.points)
      t.add("  " + map_name(q.map) + "  ", {q.x, unforced ? q.phase / p.omega : reduced_phase(q.phase),
                                             unforced ? q.duration / p.omega : q.duration, q.F1, q.F2});
    std::cout << t.str("  map");
    std::cout << "period T = " << num(o.period, 12) << (unforced ? " (unforced: an unknown of the equations)" : " (2πN/Ω)")
              << '\n';
  }

  static void print_stability(const Stability& st) {
    if (st.trivial) {
      // Autonomous: one deciding multiplier; the time shift's 1 is reported apart.
      const double mu = st.eigenvalues[0].real();
      std::cout << "Floquet multiplier: " << num(mu, 8) << (mu == 0.0 ? " (a stick forces 0)" : "")
                << "; trivial multiplier of the time shift: " << num(*st.trivial, 12) << '\n'
                << "bifurcation tests: 1-μ = " << num(st.saddle_node, 6) << " (saddle-node), 1+μ = "
                << num(st.period_doubling, 6) << " (period doubling)\n";
      return;
    }
    std::cout << "eigenvalues of DP: ";
    for (int i = 0; i < 2; ++i) {
      const auto l = st.eigenvalues[i];
      std::cout << (i ? ", " : "") << num(l.real(), 8);
      if (l.imag() != 0.0) std::cout << (l.imag() > 0 ? " + " : " - ") << num(std::abs(l.imag()), 8) << "i";
    }
    std::cout << "  (|λ|max = " << num(st.spectral_radius, 6) << ")\n"
              << "bifurcation tests: det-tr+1 = " << num(st.saddle_node, 6) << " (saddle-node), det+tr+1 = "
              << num(st.period_doubling, 6) << " (period doubling), det-1 = " << num(st.neimark_sacker, 6)
              << " (Neimark-Sacker)\n";
  }

  void print_text(const Structure& s, const Parameters& p, const Orbit& o) const {
    std::cout << "structure " << s.str() << " (as given " << s.word() << "), N = " << s.periods() << ": "
              << orbit_status_name(o.status);
    if (o.status == OrbitStatus::admissible) std::cout << ", " << (o.neutral ? "neutral" : o.stability.stable ? "stable" : "unstable");
    else if (o.status != OrbitStatus::not_converged) std::cout << " root (its DP is " << (o.stability.stable ? "stable" : "unstable") << ")";
    if (o.status != OrbitStatus::not_converged)
      if (const std::string r = repeated_orbit(s, p, o.unknowns); !r.empty()) std::cout << " (" << r << ")";
    std::cout << "\nparameters: " << p.str() << '\n';
    if (o.degenerate) std::cout << "degenerate orbit: " << o.degeneracy << '\n';
    if (o.status == OrbitStatus::not_converged) {
      // No seed led to a root: what each one did.
      std::cout << "no seed converged (" << fixed(o.time_ms, 2) << " ms):\n";
      for (const std::string& a : o.attempts) std::cout << "  " << a << '\n';
      if (o.attempts.empty()) std::cout << "  " << seed_kind_name(o.seed) << " (" << o.seed_detail << "): " << o.solver.brief_report() << '\n';
      return;
    }
    std::cout << "seed: " << seed_kind_name(o.seed) << " (" << o.seed_detail << ")\n";
    for (const std::string& a : o.attempts) std::cout << "  tried: " << a << '\n';
    std::cout << "solver: " << solver_ << ", " << o.solver.brief_report() << "; " << fixed(o.time_ms, 2) << " ms\n";
    print_points(p, o);
    print_stability(o.stability);
    std::size_t met = 0;
    for (const auto& c : o.admissibility.checks) met += c.ok;
    std::cout << "admissibility: " << met << " of " << o.admissibility.checks.size() << " conditions met";
    if (const AdmissibilityCheck* f = o.admissibility.first_failure())
      std::cout << "; first broken: " << f->condition << " at map " << f->map + 1 << ": " << f->detail << " (margin "
                << num(f->margin, 4) << ")";
    else if (const AdmissibilityCheck* t = o.admissibility.tightest())
      std::cout << "; closest to failing: " << t->condition << " at map " << t->map + 1 << ": " << t->detail
                << " (margin " << num(t->margin, 4) << ")";
    std::cout << '\n';
  }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  std::string structure_, solver_ = "newton", plot_;
  PlotFlags plot_flags_;
  PlotOptions plot_options_;
  int periods_ = Scene{}.periods;
  std::vector<double> guess_;
  double tol_ = SolveOptions{}.tolerance;
};

}  // namespace

std::unique_ptr<Command> make_solve(CLI::App& sub) { return std::make_unique<Solve>(sub); }

}  // namespace stickslip::cli
