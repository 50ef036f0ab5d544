// stickslip lyapunov: the Lyapunov exponents of a one-mass scene (solvers/stickslip/lyapunov.hpp).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "sweep_output.hpp"
#include "stickslip/error.hpp"
#include "stickslip/lyapunov.hpp"
#include "stickslip/structure.hpp"

namespace stickslip::cli {

namespace {

constexpr const char* kCollapsed = "collapsed by a stick";

// A number, or null where a stick collapsed the direction (JSON has no −∞).
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The spectrum by the contract's names: "exponents" per unit time (largest first), "per_period",
// "error" (the convergence estimate: the halves' difference), and which a stick collapsed.
void spectrum_json(const std::vector<ExponentEstimate>& es, nlohmann::json& j) {
  j["exponents"] = j["per_period"] = j["error"] = j["collapsed"] = nlohmann::json::array();
  for (const ExponentEstimate& e : es) {
    j["exponents"].push_back(finite_or_null(e.per_time));
    j["per_period"].push_back(finite_or_null(e.per_period()));
    j["error"].push_back(std::isfinite(e.per_time) ? finite_or_null(e.spread) : nlohmann::json(nullptr));
    j["collapsed"].push_back(!std::isfinite(e.per_time));
  }
}

nlohmann::json estimate_json(const ExponentEstimate& e) {
  return {{"exponent", finite_or_null(e.per_time)}, {"per_period", finite_or_null(e.per_period())}, {"error", finite_or_null(e.spread)}};
}

std::string estimate_text(const ExponentEstimate& e, long sticks) {
  if (!std::isfinite(e.per_time)) return "−∞ (" + std::string(kCollapsed) + ": " + std::to_string(sticks) + " sticks in the window)";
  return num(e.per_time, 10) + " per unit time, " + num(e.per_period(), 10) + " per forcing period (halves differ by " +
         num(e.spread, 2) + ")";
}

class Lyapunov : public Command {
 public:
  explicit Lyapunov(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    add_number(*sub_, "--x0", x0_, "initial displacement (default 0)");
    add_number(*sub_, "--y0", y0_, "initial velocity (default V)");
    add_number(*sub_, "--phase0", phase0_, "initial phase Ωt (default 0)");
    add_integer(*sub_, "--periods", periods_, "forcing periods averaged over, at least 2 (default " + std::to_string(LyapunovOptions{}.periods) + ")");
    add_integer(*sub_, "--transient", transient_, "forcing periods simulated first, at least 0 (default " + std::to_string(LyapunovOptions{}.transient) + ")");
    sub_->add_flag("--two-routes", two_routes_, "also estimate the largest exponent from two nearby trajectories (Benettin)");
    add_number(*sub_, "--separation", separation_, "--two-routes: the neighbour's distance relative to 1 + |x| + |x'|, in (1e-14, 1e-2) (default " +
               num(LyapunovOptions{}.separation) + ")");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    const Scene scene = scene_.resolve("lyapunov");
    const Parameters& p = scene.params;
    State init = scene.initial();
    if (sub_->count("--x0")) init.x = x0_;
    if (sub_->count("--y0")) init.y = y0_;
    if (sub_->count("--phase0")) init.phase = phase0_;
    LyapunovOptions o;
    o.periods = periods_;
    o.transient = transient_;
    o.two_routes = two_routes_;
    check_option("lyapunov", "--periods", std::to_string(periods_), LyapunovOptions{o.periods, 0});
    check_option("lyapunov", "--transient", std::to_string(transient_), LyapunovOptions{o.periods, o.transient});
    if (sub_->count("--separation")) {
      o.separation = separation_;
      check_option("lyapunov", "--separation", separation_, o);
    }
    const auto t0 = std::chrono::steady_clock::now();
    LyapunovResult r;
    ProgressReport progress("lyapunov");
    o.progress = progress.callback();
    try {
      r = lyapunov_spectrum(p, init, o);
    } catch (const LyapunovUnresolved& e) {
      progress.finish();
      if (interrupted()) return report_interrupted("lyapunov", e.what());
      std::cerr << "stickslip lyapunov: " << e.what() << '\n';
      return 1;
    }
    progress.finish();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const bool periodic = r.steady.kind == SteadyKind::periodic;
    if (scene_.json()) {
      nlohmann::json j;
      spectrum_json({r.exponents[0], r.exponents[1]}, j);
      j["period"] = r.period;
      j["periods"] = o.periods;
      j["transient"] = o.transient;
      j["sticks"] = r.sticks;
      j["crossings"] = r.crossings;
      j["steady"] = steady_kind_name(r.steady.kind);
      j["structure"] = periodic ? nlohmann::json(Structure::from_maps(r.steady.maps, r.steady.periods).str()) : nlohmann::json(nullptr);
      j["two_routes"] = r.benettin ? estimate_json(*r.benettin) : nlohmann::json(nullptr);
      j["time_ms"] = ms;
      nlohmann::json opts = {{"periods", o.periods}, {"transient", o.transient}, {"two_routes", o.two_routes},
                             {"separation", o.separation}, {"x0", init.x}, {"y0", init.y}, {"phase0", init.phase}};
      std::cout << with_provenance(j, p, opts).dump(2) << '\n';
      return 0;
    }
    std::cout << "parameters: " << p.str() << '\n'
              << "initial state: x0 = " << num(init.x) << ", y0 = " << num(init.y) << ", phase0 = " << num(init.phase) << "; "
              << o.transient << " transient + " << o.periods << " forcing periods of T = " << num(r.period, 10) << " ("
              << fixed(ms, 1) << " ms)\n"
              << "motion at the end: " << steady_label(r.steady, true) << "; " << r.sticks << " sticks, " << r.crossings
              << " crossings of y = V in the window\n"
              << "lambda1 = " << estimate_text(r.exponents[0], r.sticks) << '\n'
              << "lambda2 = " << estimate_text(r.exponents[1], r.sticks) << '\n';
    if (r.benettin) std::cout << "lambda1 by two nearby trajectories = " << estimate_text(*r.benettin, r.sticks) << '\n';
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  double x0_ = 0.0, y0_ = 0.0, phase0_ = 0.0, separation_ = LyapunovOptions{}.separation;
  int periods_ = int(LyapunovOptions{}.periods), transient_ = int(LyapunovOptions{}.transient);
  bool two_routes_ = false;
};

}  // namespace

std::unique_ptr<Command> make_lyapunov(CLI::App& sub) { return std::make_unique<Lyapunov>(sub); }

}  // namespace stickslip::cli
