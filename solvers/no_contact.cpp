#include "stickslip/no_contact.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "stickslip/arclength.hpp"
#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/newton.hpp"
#include "stickslip/sliding.hpp"

namespace stickslip {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

const char* no_contact_status_name(NoContactStatus s) {
  switch (s) {
    case NoContactStatus::found: return "found";
    case NoContactStatus::touches: return "touches y = V";
    case NoContactStatus::not_converged: return "not converged";
    case NoContactStatus::equilibrium: return "steady sliding";
    case NoContactStatus::unclosed: return "not closed";
  }
  return "?";
}

const char* no_contact_end_name(NoContactEndKind k) {
  switch (k) {
    case NoContactEndKind::grazing: return "grazing";
    case NoContactEndKind::hopf: return "Hopf";
    case NoContactEndKind::fold: return "fold";
    case NoContactEndKind::bound: return "range-end";
    case NoContactEndKind::min_step: return "min-step";
    case NoContactEndKind::corrector: return "corrector failure";
    case NoContactEndKind::step_limit: return "step limit";
    case NoContactEndKind::observer: return "stopped";
  }
  return "?";
}

bool NoContactOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (domain != 0 && domain != 1 && domain != 2) return fail("NM: domain = " + std::to_string(domain) + " must be 1 or 2");
  if (periods < 1 || periods > 64) return fail("NM: periods = " + std::to_string(periods) + " must be in [1, 64]");
  if (guess && !guess->allFinite()) return fail("NM: the guess must be finite");
  if (!(tolerance > 0.0)) return fail("NM: the tolerance must be > 0");
  return true;
}

bool NoContactBranchOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0.0)) return fail("NM: the event tolerance must be > 0");
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step)) return fail("NM: steps need 0 < min <= initial <= max");
  if (max_steps < 1) return fail("NM: max_steps must be >= 1");
  if (param == Param::A0 || param == Param::omega) {
    // Ω is a fine parameter of a forced NM orbit; only an unforced one has none.
  }
  return true;
}

int no_contact_domain(const Parameters& p, const NoContactOptions& o) {
  return o.domain != 0 ? o.domain : (p.V > 0.0 ? 2 : 1);
}

NoContactOrbit describe_no_contact(const NoContactSystem& sys, const Eigen::Vector2d& z) {
  NoContactOrbit o;
  o.domain = sys.domain();
  o.z = z;
  o.start = sys.start(z);
  o.period = sys.period(z);
  Eigen::Vector2d r;
  sys.residual(z, r);
  o.residual = r.cwiseAbs().maxCoeff();
  const Eigen::Matrix2d M = sys.monodromy(z);
  o.stability = stability_of(M);
  if (sys.autonomous()) {
    // The flow direction's multiplier is 1; the other is det M / 1 (Liouville), decided alone.
    const auto& l = o.stability.eigenvalues;
    const double trivial = (std::abs(l[0] - 1.0) < std::abs(l[1] - 1.0) ? l[0] : l[1]).real();
    o.stability = one_multiplier_stability(M, M.determinant() / trivial, trivial);
  }
  bool on_circle = true;
  for (int i = 0; i < o.stability.count; ++i) on_circle = on_circle && std::abs(std::abs(o.stability.eigenvalues[i]) - 1.0) < 1e-9;
  o.neutral = on_circle;
  if (o.neutral) o.stability.stable = false;
  o.closest = sys.closest_approach(z);
  // Half the velocity range: sampled (it is only reported, never decided on).
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector2d& q : sys.samples(z, 64)) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  o.amplitude = 0.5 * (hi[1] - lo[1]);
  o.displacement_amplitude = 0.5 * (hi[0] - lo[0]);
  o.status = o.closest.g > 0.0 ? NoContactStatus::found : NoContactStatus::touches;
  if (!o.ok())
    o.reason = "the orbit of domain " + std::to_string(o.domain) + "'s flow reaches y = V (closest approach " + number_text(o.closest.g) +
               " at t = " + number_text(o.closest.t) + "): it is no NM orbit";
  return o;
}

namespace {

// Seeds of an NM orbit when none is given.
std::optional<Eigen::Vector2d> default_seed(const NoContactSystem& sys, std::string& why) {
  const Parameters& p = sys.parameters();
  if (sys.autonomous()) {
    if (auto no = no_steady_sliding(p)) {
      why = *no;
      return std::nullopt;
    }
    const SteadySliding e = steady_sliding(p);
    const double mu = -0.5 * e.damping;
    if (!(e.stiffness > 0.0) || !(mu * e.lyapunov < 0.0)) {
      why = "no seed: the Hopf normal form of steady sliding gives no cycle here (mu = " + number_text(mu) + ", l1 = " + number_text(e.lyapunov) +
            "); give a guess (x0, T)";
      return std::nullopt;
    }
    const double r = std::sqrt(-mu / e.lyapunov);  // velocity amplitude; displacement r/ω
    return Eigen::Vector2d(e.x + r / e.frequency, kTwoPi / e.frequency);
  }
  // Forced: the strobe map of the domain's flow from rest at x = 0 iterated towards its attractor.
  Eigen::Vector2d z(0.0, 0.0);
  for (int i = 0; i < 200 && z.allFinite(); ++i) {
    Eigen::Vector2d r;
    sys.residual(z, r);
    z += r;
  }
  if (!z.allFinite()) {
    why = "no seed: the domain's flow escapes from rest";
    return std::nullopt;
  }
  return z;
}

// An unforced root is a cycle only if it moves (steady sliding solves r = 0 for every T) and
// its monodromy has the time shift's multiplier 1; otherwise it says which it is.
void check_cycle(const NoContactSystem& sys, NoContactOrbit& o) {
  if (!sys.autonomous() || o.status == NoContactStatus::not_converged) return;
  const Parameters& p = sys.parameters();
  const double x_star = no_steady_sliding(p) ? 0.0 : steady_sliding(p).x;
  if (o.displacement_amplitude <= kEquilibriumAmplitude * (1.0 + std::abs(x_star))) {
    o.status = NoContactStatus::equilibrium;
    o.reason = "no cycle: the solution is the steady-sliding equilibrium (x0 = " + number_text(o.start[0]) + ", displacement amplitude " +
               number_text(o.displacement_amplitude) + ")";
    return;
  }
  const double trivial = o.stability.trivial ? *o.stability.trivial : NAN;
  if (!(std::abs(trivial - 1.0) <= kTrivialMultiplierTolerance)) {
    o.status = NoContactStatus::unclosed;
    o.reason = "no cycle: the trivial multiplier of the time shift is " + number_text(trivial) + ", not 1 (to " +
               number_text(kTrivialMultiplierTolerance) + "): the flow does not close on itself there";
  }
}

}  // namespace

NoContactOrbit lone_flight_orbit(const Parameters& p, const Structure& s, std::size_t where) {
  NoContactOptions o;
  o.domain = s.map(where + 1);
  o.periods = s.periods();
  if (p.A0 == 0.0 && !no_steady_sliding(p)) {
    // Where a stick vanishes the flight is the cycle that grazes y = V, about steady sliding
    // (y = 0): velocity amplitude about |V|. Far from the Hopf point that seeds it better than
    // the normal form, which may lead to the equilibrium instead.
    const SteadySliding e = steady_sliding(p);
    if (e.frequency > 0.0 && e.domain == o.domain) {
      o.guess = Eigen::Vector2d(e.x + std::abs(p.V) / e.frequency, kTwoPi / e.frequency);
      const NoContactOrbit grazing = solve_no_contact(p, o);
      if (grazing.ok()) return grazing;
      o.guess.reset();
    }
  }
  return solve_no_contact(p, o);
}

NoContactOrbit solve_no_contact(const Parameters& p, const NoContactOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  const NoContactSystem sys(p, no_contact_domain(p, o), o.periods);
  NoContactOrbit out;
  out.domain = sys.domain();
  std::optional<Eigen::Vector2d> seed = o.guess ? o.guess : default_seed(sys, why);
  if (!seed) {
    out.reason = why;
    return out;
  }
  Eigen::VectorXd z = *seed;
  NewtonOptions no;
  no.tolerance = o.tolerance;
  const ResidualFunction F = [&](const Eigen::VectorXd& v, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    Eigen::Vector2d rr;
    Eigen::Matrix2d JJ;
    sys.jacobian(Eigen::Vector2d(v[0], v[1]), rr, JJ);
    r = rr;
    if (J) *J = JJ;
  };
  const StepLimit positive_period = [&](const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
    if (!sys.autonomous() || v[1] + dv[1] > 0.0) return 1.0;
    return 0.5 * v[1] / std::abs(dv[1]);
  };
  const SolverSummary sum = newton_solve(F, z, no, positive_period);
  if (!sum.converged()) {
    out.solver = sum;
    out.reason = "no NM orbit found from the seed: " + sum.brief_report();
    return out;
  }
  out = describe_no_contact(sys, Eigen::Vector2d(z[0], z[1]));
  out.solver = sum;
  check_cycle(sys, out);
  return out;
}

}  // namespace stickslip
