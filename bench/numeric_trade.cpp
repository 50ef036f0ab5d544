// Issue 10's speed/accuracy trade of the numeric flow, measured for rtol from 1e-4 to 1e-13
// (docs/numerics.md; scripts/numeric-trade writes docs/data/numeric-trade.csv and the plot).
//
// On the paper's scene with every domain numeric (--flow numeric) against the exact path: the
// switching points and eigenvalues of the orbits 21 at Ω = 4, 201 at Ω = 70 and (02)^2 01 at
// Ω = 1.35, and the events that end the branches 21 from Ω = 4 (stick onsets at 3.54 and 52.60),
// 201 from Ω = 70 (its stick vanishing at 52.60, its flight vanishing at 80.21) and 201 from
// Ω = 3 (a grazing at 2.396, the stick vanishing at 3.54).
// On an exponential-Stribeck scene (s = ±40, vs = 1) and a cubic-spring scene (cubic = 50) of the
// paper's parameters against 50-digit shooting (tests/ref50_orbit.hpp): the orbits' residual
// under the 50-digit flow, their distance from the 50-digit orbit and their eigenvalues; the
// events ending 21 on both scenes (stick onsets; on the cubic scene a grazing below), located
// again by a 50-digit Newton on the orbit with the event's condition and Ω as an unknown.
//
// Times are CPU times (the minimum over repetitions, the machine being shared): an orbit's is a
// Newton solve from its switching points moved by 1e-3, a branch's the continuation both ways
// (event tolerance 1e-12 throughout, so that the integrator's error shows, not the location's).
// Output: CSV on stdout, one row per measured quantity:
//   scene, case, quantity, rtol (0: the exact path), error, time_ms, note
#include <time.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ref50_orbit.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;
using ref50::R;

namespace {

double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// The least CPU time of `reps` calls of f (f's last result kept in `out`).
template <class F, class T>
double timed(int reps, F&& f, T& out) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const double t0 = cpu_ms();
    out = f();
    best = std::min(best, cpu_ms() - t0);
  }
  return best;
}

void row(const char* scene, const std::string& what, const char* quantity, double rtol, double error, double ms,
         const std::string& note = "") {
  std::printf("%s,%s,%s,%.0e,%.3e,%.4g,%s\n", scene, what.c_str(), quantity, rtol, error, ms, note.c_str());
  std::fflush(stdout);
}

Parameters with_flow(Parameters p, double rtol) {
  if (rtol > 0.0) {
    p.flow.kind = FlowKind::numeric;
    p.flow.rtol = rtol;
  } else {
    p.flow.kind = FlowKind::exact;
  }
  return p;
}

// The larger distance between two eigenvalue pairs, under the better of the two matchings.
double eigen_distance(const std::array<std::complex<double>, 2>& a, const std::array<std::complex<double>, 2>& b) {
  const double same = std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1]));
  const double swapped = std::max(std::abs(a[0] - b[1]), std::abs(a[1] - b[0]));
  return std::min(same, swapped);
}

double max_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return NAN;
  return (a - b).lpNorm<Eigen::Infinity>();
}

// A Newton solve from u moved by 1e-3 (relative, alternating in sign), timed.
struct Solved {
  Orbit orbit;
  double ms = 0.0;
};

Solved solve_near(const Structure& s, const Parameters& p, const Eigen::VectorXd& u, int reps) {
  SolveOptions o;
  Eigen::VectorXd g = u;
  for (Eigen::Index i = 0; i < g.size(); ++i) g[i] += (i % 2 ? -1e-3 : 1e-3) * (1.0 + std::abs(g[i]));
  o.unknowns = g;
  Solved r;
  r.ms = timed(reps, [&] { return solve(s, p, o); }, r.orbit);
  return r;
}

std::string status_note(const Orbit& o) {
  if (o.ok()) return "";
  return o.status == OrbitStatus::inadmissible ? "inadmissible root" : "not converged";
}

// ---------------------------------------------------------------------------------------------
// Branches.

struct BranchCase {
  const char* structure;
  double from;
};

ContinuationOptions branch_options() {
  ContinuationOptions o;
  o.tolerance = 1e-12;
  return o;
}

struct Continued {
  Branch branch;
  double ms = 0.0;
};

Continued continue_at(const Structure& s, const Parameters& p, const Eigen::VectorXd& u, int reps) {
  const EquationSystem sys(s, p);
  Continued c;
  c.ms = timed(reps, [&] { return continue_from(sys, u, branch_options()); }, c.branch);
  return c;
}

const BranchEnd* end_of(const Branch& b, Direction d) {
  for (const BranchEnd& e : b.ends)
    if (e.direction == d) return &e;
  return nullptr;
}

std::string end_name(Direction d, const BranchEnd& e) {
  return std::string(d == Direction::up ? "high:" : "low:") + std::string(event_kind_name(e.event.kind));
}

// ---------------------------------------------------------------------------------------------
// The paper's scene: numeric against exact.

void paper_scene(const std::vector<double>& rtols, int reps) {
  struct OrbitCase {
    const char* structure;
    double omega;
  };
  const OrbitCase orbits[] = {{"21", 4.0}, {"201", 70.0}, {"(02)^2 01", 1.35}};
  for (const OrbitCase& oc : orbits) {
    Parameters p = Parameters::paper();
    p.omega = oc.omega;
    const Structure s = Structure::parse(oc.structure);
    const Orbit exact = solve(s, with_flow(p, 0.0));
    if (!exact.ok()) {
      std::fprintf(stderr, "paper: no exact orbit %s at %g\n", oc.structure, oc.omega);
      continue;
    }
    const std::string name = std::string(oc.structure) + " at " + std::to_string(oc.omega).substr(0, 4);
    const Solved ex = solve_near(s, with_flow(p, 0.0), exact.unknowns, reps);
    row("paper", name, "points", 0.0, max_distance(ex.orbit.unknowns, exact.unknowns), ex.ms);
    for (double rtol : rtols) {
      const Solved n = solve_near(s, with_flow(p, rtol), exact.unknowns, reps);
      const bool conv = n.orbit.status != OrbitStatus::not_converged;
      row("paper", name, "points", rtol, conv ? max_distance(n.orbit.unknowns, exact.unknowns) : NAN, n.ms, status_note(n.orbit));
      row("paper", name, "eigenvalues", rtol, conv ? eigen_distance(n.orbit.stability.eigenvalues, exact.stability.eigenvalues) : NAN,
          n.ms, status_note(n.orbit));
    }
  }
  const BranchCase branches[] = {{"21", 4.0}, {"201", 70.0}, {"201", 3.0}};
  for (const BranchCase& bc : branches) {
    Parameters p = Parameters::paper();
    p.omega = bc.from;
    const Structure s = Structure::parse(bc.structure);
    const Orbit start = solve(s, with_flow(p, 0.0));
    if (!start.ok()) continue;
    const std::string name = std::string(bc.structure) + " from " + std::to_string(bc.from).substr(0, 4);
    ContinuationOptions ro = branch_options();
    ro.tolerance = kEventToleranceFloor;
    const Branch ref = continue_from(EquationSystem(s, with_flow(p, 0.0)), start.unknowns, ro);
    const Continued ex = continue_at(s, with_flow(p, 0.0), start.unknowns, reps);
    for (double rtol : rtols) {
      const Continued c = rtol > 0.0 ? continue_at(s, with_flow(p, rtol), start.unknowns, std::max(1, reps / 2)) : ex;
      for (Direction d : {Direction::down, Direction::up}) {
        const BranchEnd* r = end_of(ref, d);
        const BranchEnd* e = end_of(c.branch, d);
        if (!r) continue;
        const bool same = e && e->cause == BranchEndCause::event && e->event.kind == r->event.kind;
        row("paper", name, end_name(d, *r).c_str(), rtol, same ? std::abs(e->event.value - r->event.value) : NAN, c.ms,
            same ? "" : (e ? std::string("ended by ") + std::string(event_kind_name(e->event.kind)) : "no end"));
      }
    }
    row("paper", name, "exact", 0.0, 0.0, ex.ms);
  }
}

// ---------------------------------------------------------------------------------------------
// Nonlinear scenes: against 50-digit shooting.

std::vector<R> to50(const Eigen::VectorXd& u) {
  std::vector<R> v;
  for (Eigen::Index i = 0; i < u.size(); ++i) v.emplace_back(u[i]);
  return v;
}

double distance50(const Eigen::VectorXd& u, const std::vector<R>& ref) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < u.size(); ++i) worst = std::max(worst, static_cast<double>(abs(R(u[i]) - ref[std::size_t(i)])));
  return worst;
}

// The 50-digit location of a branch end: the orbit at the event with the event's condition.
// Stick onsets (the static force of the domain entered at a crossing) and interior grazings (the
// touching flight split at its closest approach, its boundary force zero there) are handled.
std::optional<double> locate50(const Structure& s, const Parameters& p0, const Event& e) {
  Parameters p = p0;
  p.omega = e.value;
  p.flow.rtol = 1e-12;
  const std::size_t n = s.size();
  std::vector<int> maps = s.maps();
  std::vector<R> u = to50(e.unknowns);
  ref50::EventCondition cond;
  if (e.kind == EventKind::stick_onset) {
    const std::size_t k = (e.where + 1) % n;
    cond = ref50::EventCondition{int(k), s.map(k), true};
  } else if (e.kind == EventKind::grazing && !e.at_end) {
    const std::size_t k = e.where;
    const int alpha = s.map(k);
    const double x0 = e.unknowns[Eigen::Index(2 * k)], ph0 = e.unknowns[Eigen::Index(2 * k + 1)];
    const double ph1 = k + 1 == n ? e.unknowns[1] + 2.0 * M_PI * s.periods() : e.unknowns[Eigen::Index(2 * k + 3)];
    const NumericFlow nf(p.domain_model(alpha), 1e-12);
    const auto minima = nf.interior_minima(x0, 0.0, ph0, (ph1 - ph0) / p.omega);
    if (minima.empty()) return std::nullopt;
    const auto& m = *std::min_element(minima.begin(), minima.end(), [](auto& a, auto& b) { return a.g < b.g; });
    const SlipState z = nf.advance(x0, 0.0, ph0, m.t);
    maps.insert(maps.begin() + long(k) + 1, alpha);
    u.insert(u.begin() + long(2 * k) + 2, {R(z.x), R(ph0 + p.omega * m.t)});
    cond = ref50::EventCondition{int(k + 1), alpha, false};
  } else {
    return std::nullopt;
  }
  u.emplace_back(e.value);
  const ref50::Shooting50 sh(p, maps, s.periods(), cond);
  const ref50::Orbit50 r = sh.solve(u);
  if (!r.converged) return std::nullopt;
  return static_cast<double>(r.u.back());
}

void nonlinear_scene(const char* scene, const Parameters& base, const std::vector<std::pair<const char*, double>>& orbits,
                     const BranchCase& branch, const std::vector<double>& rtols, int reps) {
  for (const auto& [structure, omega] : orbits) {
    Parameters p = base;
    p.omega = omega;
    const Structure s = Structure::parse(structure);
    const Orbit guess = solve(s, with_flow(p, 1e-12));
    if (!guess.ok()) {
      std::fprintf(stderr, "%s: no orbit %s at %g\n", scene, structure, omega);
      continue;
    }
    const ref50::Shooting50 sh(p, s.maps(), s.periods());
    const ref50::Orbit50 ref = sh.solve(to50(guess.unknowns));
    if (!ref.converged) {
      std::fprintf(stderr, "%s: the 50-digit shooting of %s did not converge\n", scene, structure);
      continue;
    }
    const std::string name = std::string(structure) + " at " + std::to_string(omega).substr(0, 4);
    for (double rtol : rtols) {
      const Solved n = solve_near(s, with_flow(p, rtol), guess.unknowns, reps);
      const bool conv = n.orbit.status != OrbitStatus::not_converged;
      const std::string note = status_note(n.orbit);
      row(scene, name, "points", rtol, conv ? distance50(n.orbit.unknowns, ref.u) : NAN, n.ms, note);
      row(scene, name, "residual50", rtol, conv ? sh.residual(to50(n.orbit.unknowns)) : NAN, n.ms, note);
      row(scene, name, "eigenvalues", rtol, conv ? eigen_distance(n.orbit.stability.eigenvalues, ref.eigenvalues) : NAN, n.ms, note);
    }
  }
  Parameters p = base;
  p.omega = branch.from;
  const Structure s = Structure::parse(branch.structure);
  const Orbit start = solve(s, with_flow(p, 1e-12));
  if (!start.ok()) return;
  const std::string name = std::string(branch.structure) + " from " + std::to_string(branch.from).substr(0, 4);
  // The 50-digit ends, from the branch at rtol 1e-12.
  const Branch fine = continue_from(EquationSystem(s, with_flow(p, 1e-12)), start.unknowns, branch_options());
  std::optional<double> ref[2];
  for (Direction d : {Direction::down, Direction::up})
    if (const BranchEnd* e = end_of(fine, d); e && e->cause == BranchEndCause::event) {
      ref[d == Direction::up] = locate50(s, p, e->event);
      std::fprintf(stderr, "%s %s: %s at %.15g, 50 digits %.15g\n", scene, name.c_str(), end_name(d, *e).c_str(), e->event.value,
                   ref[d == Direction::up].value_or(NAN));
    }
  for (double rtol : rtols) {
    const Continued c = continue_at(s, with_flow(p, rtol), start.unknowns, std::max(1, reps / 2));
    for (Direction d : {Direction::down, Direction::up}) {
      const BranchEnd* f = end_of(fine, d);
      const BranchEnd* e = end_of(c.branch, d);
      if (!f || !ref[d == Direction::up]) continue;
      const bool same = e && e->cause == BranchEndCause::event && e->event.kind == f->event.kind;
      row(scene, name, end_name(d, *f).c_str(), rtol, same ? std::abs(e->event.value - *ref[d == Direction::up]) : NAN, c.ms,
          same ? "" : (e ? std::string("ended by ") + std::string(event_kind_name(e->event.kind)) : "no end"));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  // --quick: three tolerances and single runs (a smoke test of the program).
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::vector<double> rtols;
  if (quick) rtols = {1e-6, 1e-9, 1e-12};
  else
    for (int k = 4; k <= 13; ++k) rtols.push_back(std::pow(10.0, -k));
  const int reps = quick ? 1 : 5;
  std::printf("scene,case,quantity,rtol,error,time_ms,note\n");
  paper_scene(rtols, reps);
  Parameters stribeck = Parameters::paper();
  stribeck.friction = SlipLaw::exponential;
  stribeck.set(Param::s, 40.0);
  stribeck.vs = 1.0;
  nonlinear_scene("stribeck", stribeck, {{"21", 4.0}, {"201", 50.0}}, BranchCase{"21", 4.0}, rtols, reps);
  Parameters cubic = Parameters::paper();
  cubic.set(Param::cubic, 50.0);
  nonlinear_scene("cubic", cubic, {{"21", 10.0}}, BranchCase{"21", 10.0}, rtols, reps);
}
