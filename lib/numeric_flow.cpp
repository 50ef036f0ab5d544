#include "stickslip/numeric_flow.hpp"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <sstream>

namespace stickslip {

namespace odeint = boost::numeric::odeint;

std::string_view flow_kind_name(FlowKind k) {
  switch (k) {
    case FlowKind::automatic: return "auto";
    case FlowKind::exact: return "exact";
    case FlowKind::numeric: return "numeric";
  }
  return "?";
}

std::optional<FlowKind> flow_kind_from_name(std::string_view name) {
  for (FlowKind k : {FlowKind::automatic, FlowKind::exact, FlowKind::numeric})
    if (flow_kind_name(k) == name) return k;
  return std::nullopt;
}

bool FlowOptions::is_valid(std::string* why) const {
  if (rtol > 1e-14 && rtol < 1e-2) return true;
  if (why) {
    std::ostringstream os;
    os.precision(6);
    os << "rtol = " << rtol << " must be in (1e-14, 1e-2): the numeric flow's relative tolerance";
    *why = os.str();
  }
  return false;
}

namespace {

template <std::size_t N>
using StateN = std::array<double, N>;

// The step is controlled by the error of the state (x, w, cos φ, sin φ) alone; the sensitivities
// integrated with it follow at the same order. odeint's weighting (|x| + dt |dx/dt|) with separate absolute
// tolerances for displacement and velocity; a NaN error is a failed step, never a small one.
struct StateError {
  double rtol, atol_x, atol_w;
  template <class Algebra, class State, class Deriv, class Err, class Time>
  double error(Algebra&, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    const double adt = std::abs(dt);
    const double ex = std::abs(x_err[0]) / (atol_x + rtol * (std::abs(x_old[0]) + adt * std::abs(dxdt_old[0])));
    const double ew = std::abs(x_err[1]) / (atol_w + rtol * (std::abs(x_old[1]) + adt * std::abs(dxdt_old[1])));
    const double ec = std::max(std::abs(x_err[2]), std::abs(x_err[3])) / (rtol + rtol);  // cos φ, sin φ
    const double e = std::max({ex, ew, ec});
    return std::isfinite(e) ? e : 1e300;
  }
};

// Dormand-Prince 5(4) throughout: its error estimate is reliable here and it has a dense output.
// (Fehlberg 7(8) takes a fifth of the steps at rtol 1e-10 but its estimate misses the explicit
// forcing term: errors 20-50 times the tolerance; docs/numerics.md.)
template <std::size_t N>
using Dopri = odeint::runge_kutta_dopri5<StateN<N>>;
template <std::size_t N>
using Controlled = odeint::controlled_runge_kutta<Dopri<N>, StateError, odeint::default_step_adjuster<double, double>,
                                                  odeint::initially_resizer, odeint::explicit_error_stepper_fsal_tag>;

// A parameter direction θ (weights over the slots) as the coefficients of ∂F/∂P that domain α's
// force has: its own slots and the shared ones.
struct ForceDirection {
  double A0 = 0, omega = 0, V = 0, d = 0, c = 0, cubic = 0, friction[4] = {0, 0, 0, 0};  // b, s, vs, δ
  ForceDirection() = default;
  ForceDirection(const DomainModel<double>& m, const ParamArray<double>& th)
      : A0(th[slot(Param::A0)]),
        omega(th[slot(Param::omega)]),
        V(th[slot(Param::V)]),
        d(th[domain_slot(Param::d1, m.alpha)]),
        c(th[domain_slot(Param::c1, m.alpha)]),
        cubic(th[domain_slot(Param::cubic1, m.alpha)]),
        friction{th[domain_slot(Param::b1, m.alpha)], th[domain_slot(Param::s1, m.alpha)], th[slot(Param::vs)],
                 th[slot(Param::delta)]} {}
  // Σ θ_i ∂F/∂P_i at a state (t the time since the flow's start: φ = φ0 + Ω t), given the slip
  // law's partials g = ∂b/∂(b, s, vs, δ).
  double operator()(const DomainModel<double>& m, double x, double y, double cs, double sn, double t,
                    const double g[4]) const {
    return A0 * cs - omega * m.A0 * sn * t - V * 2.0 * m.d - d * 2.0 * y - c * x - cubic * x * x * x -
           (friction[0] * g[0] + friction[1] * g[1] + friction[2] * g[2] + friction[3] * g[3]);
  }
};

// The slip law as the integrator's stages see it: a stage lands just across w = 0 at every
// flight's start and end. There the law is extended from the domain's own side, C¹ at w = 0 (the
// value and slope the domain has there) and back to the kinetic value far across: with a = |u| and
// f the law's profile, f(a) - 2a f'(a), computed from the law at the mirrored velocity, with the
// mirrored slope. Taken at |w| alone, the slope changes sign across w = 0 (Jacobian errors of
// 1e-3 on a Stribeck flight at rtol 1e-10); continued analytically, the exponential grows and the
// rational law has a pole at u = -1 (stages far across w = 0 meet them where vs is tiny).
template <bool Partials>
double stage_friction(const SlipProfile& law, double y, double& slope, double* g) {
  if (law.own_side(y)) return law.at<Partials>(y, slope, g);
  const double f = law.at<Partials>(2.0 * law.V - y, slope, g);  // at the mirrored velocity, on the domain's side
  return f + 2.0 * (y - law.V) * slope;
}

// The flow's right-hand side. The state is (x, w, cos φ, sin φ): the excitation's phase is carried
// by its own harmonic equation, which costs less than a cosine per evaluation. With sensitivities
// it is followed by ∂(x, w) along S start directions (x0, φ0 and, for S = 3, w0) and D parameter
// directions θ_j; those of (cos φ, sin φ) are explicit.
template <int S, int D>
struct Rhs {
  static constexpr std::size_t N = 4 + 2 * static_cast<std::size_t>(S + D);
  const DomainModel<double>* m;
  SlipProfile law;  // the slip law's constants, taken once per flight (model.hpp)
  ForceDirection dirs[D > 0 ? D : 1] = {};
  // Without forcing (and no direction along A0) nothing reads the phase: it is held, so that Ω,
  // which then means nothing, does not set the steps (at Ω = 1e6 they would be 1e-7).
  bool hold_phase = false;

  Rhs(const DomainModel<double>* model, const ParamArray<double>* directions = nullptr)
      : m(model), law(model->slip_profile()) {
    for (int j = 0; j < D; ++j) dirs[j] = ForceDirection(*model, directions[j]);
    hold_phase = model->A0 == 0.0 && std::all_of(dirs, dirs + D, [](const ForceDirection& th) { return th.A0 == 0.0; });
  }

  void operator()(const StateN<N>& z, StateN<N>& dz, double t) const {
    const double x = z[0], w = z[1], cs = z[2], sn = z[3], y = m->V + w;
    double slope, g[4];
    const double friction = stage_friction<(D > 0)>(law, y, slope, g);
    dz[0] = y;
    dz[1] = m->A0 * cs - friction - 2.0 * m->d * y - m->spring(x);
    dz[2] = hold_phase ? 0.0 : -m->omega * sn;
    dz[3] = hold_phase ? 0.0 : m->omega * cs;
    if constexpr (S + D > 0) {
      const double Fx = -(m->c + 3.0 * m->cubic * x * x), Fw = -(slope + 2.0 * m->d);
      for (std::size_t j = 0; j < static_cast<std::size_t>(S + D); ++j) {
        const std::size_t i = 4 + 2 * j;
        const double Sx = z[i], Sw = z[i + 1];
        dz[i] = Sw;
        dz[i + 1] = Fx * Sx + Fw * Sw;
        if (j == 1) dz[i + 1] -= m->A0 * sn;  // φ0
        if (j >= static_cast<std::size_t>(S)) {
          const ForceDirection& th = dirs[j - S];
          dz[i] += th.V;
          dz[i + 1] += th(*m, x, y, cs, sn, t, g);
        }
      }
    }
  }
};

template <int S, int D>
StateN<Rhs<S, D>::N> start_state(double x0, double w0, double phase0) {
  StateN<Rhs<S, D>::N> z{};
  z[0] = x0;
  z[1] = w0;
  z[2] = std::cos(phase0);
  z[3] = std::sin(phase0);
  if constexpr (S > 0) z[4] = 1.0;  // ∂x/∂x0
  if constexpr (S > 2) z[9] = 1.0;  // ∂w/∂w0
  return z;
}

// One accepted step, with what dense output needs.
template <std::size_t N>
struct Step {
  double t0, t1;
  const StateN<N>*z0, *dz0, *z1, *dz1;
  const Dopri<N>* dopri;
  void state_at(double t, StateN<N>& z) const { dopri->calc_state(t, z, *z0, *dz0, t0, *z1, *dz1, t1); }
};

enum class WalkEnd { done, stopped, escaped, failed };

constexpr long kMaxSteps = 2'000'000;  // per flight: a bound, never reached by a flight that settles
constexpr int kMaxFailures = 200;      // rejected steps in a row: the integrator cannot go on

// Tolerances and bounds of a walk.
struct WalkLimits {
  StateError error;
  double max_step;  // 0: no cap
  double first_step;  // the first step of a walk (first_step below)
  double escape;    // |x| beyond this ends the walk
};

// A walk's counts, added to the flow's shared counters once, when the walk ends.
struct Tally {
  NumericFlowStats& to;
  long steps = 0, rejected = 0;
  ~Tally() { to.add(1, steps, rejected); }
};

// The fastest time scale times min(1, 2 rtol^(1/5)): one pow per rtol, not one per walk (every
// polish of an event is a walk).
double first_step(double scale, double rtol) {
  thread_local double last = -1.0, factor = 0.0;
  if (rtol != last) last = rtol, factor = std::min(1.0, 2.0 * std::pow(rtol, 0.2));
  return scale * factor;
}

// Integrates from z at t = 0 towards t_end (either sign), calling on_step(step) after each
// accepted step (it returns false to stop); with `land`, the last step ends exactly at t_end.
template <std::size_t N, class System, class OnStep>
WalkEnd walk(const System& rhs, StateN<N> z, double t_end, bool land, const WalkLimits& lim, NumericFlowStats& stats,
             OnStep&& on_step) {
  Controlled<N> ctrl(lim.error, odeint::default_step_adjuster<double, double>(lim.max_step));
  StateN<N> dz{}, z1{}, dz1{};
  rhs(z, dz, 0.0);
  const double dir = t_end >= 0.0 ? 1.0 : -1.0;
  double t = 0.0, dt = dir * lim.first_step;
  Tally tally{stats};
  int fails = 0;
  for (long n = 0; n < kMaxSteps; ++n) {
    if (dir * (t_end - t) <= 0.0) return WalkEnd::done;
    const bool last = land && dir * (t + dt - t_end) >= 0.0;
    double h = last ? t_end - t : dt;
    double t1 = t;
    if (ctrl.try_step(rhs, z, dz, t1, z1, dz1, h) == odeint::fail) {
      ++tally.rejected;
      if (++fails > kMaxFailures || !(std::abs(h) > 1e-300)) return WalkEnd::failed;
      dt = h;
      continue;
    }
    fails = 0;
    ++tally.steps;
    if (last) t1 = t_end;
    if (!std::isfinite(z1[0]) || !std::isfinite(z1[1])) return WalkEnd::failed;
    if (std::abs(z1[0]) > lim.escape) return WalkEnd::escaped;
    const Step<N> step{t, t1, &z, &dz, &z1, &dz1, &ctrl.stepper()};
    if (!on_step(step)) return WalkEnd::stopped;
    t = t1;
    z = z1;
    dz = dz1;
    dt = h;
  }
  return WalkEnd::failed;
}

// Integrates z from t = 0 to exactly t_end. Nothing is located on the way, so the steps are as
// long as the tolerance allows.
template <std::size_t N, class System>
WalkEnd land(const System& rhs, StateN<N>& z, double t_end, WalkLimits lim, NumericFlowStats& stats) {
  lim.max_step = 0.0;
  return walk<N>(rhs, z, t_end, true, lim, stats, [&](const Step<N>& s) {
    z = *s.z1;
    return true;
  });
}

// The root of g on [a, b] with g(a) > 0 ≥ g(b), by the Illinois method, to the resolution of t.
template <class G>
double bracket_root(G&& g, double a, double ga, double b, double gb) {
  int side = 0;
  for (int it = 0; it < 100; ++it) {
    if (gb == 0.0 || b - a <= 4e-16 * std::max(std::abs(a), std::abs(b))) return b;
    double t = b - gb * (b - a) / (gb - ga);
    if (!(t > a && t < b)) t = 0.5 * (a + b);
    const double gt = g(t);
    if (gt > 0.0) {
      a = t, ga = gt;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = t, gb = gt;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
  }
  return b;
}

template <int S, int D>
SlipState advance_sensitive(const DomainModel<double>& m, const ParamArray<double>* dirs, double x0, double w0,
                            double phase0, double tau, const WalkLimits& lim, NumericFlowStats& stats,
                            FlowSensitivities& out) {
  constexpr std::size_t N = Rhs<S, D>::N;
  StateN<N> z = start_state<S, D>(x0, w0, phase0);
  if (land<N>(Rhs<S, D>{&m, dirs}, z, tau, lim, stats) != WalkEnd::done) z.fill(NAN);
  constexpr int column[3] = {0, 2, 1};  // x0, φ0, w0 -> FlowSensitivities' x0, w0, φ0
  for (int r = 0; r < 2; ++r) {
    for (int j = 0; j < 3; ++j) out.start[r][column[j]] = j < S ? z[4 + 2 * j + r] : 0.0;
    for (int j = 0; j < D; ++j) out.param[r][j] = z[4 + 2 * (S + j) + r];
  }
  out.directions = D;
  return SlipState{z[0], z[1]};
}

// What the walks below see at a time of a step: G = σ w, G' = σ F and the state.
struct Probe {
  double t, g, g1;
  SlipState z;
};

Probe make_probe(const DomainModel<double>& m, double sigma, double t, const StateN<4>& z, const StateN<4>* dz) {
  const double F = dz ? (*dz)[1] : m.A0 * z[2] - m.friction(m.V + z[1]) - 2.0 * m.d * (m.V + z[1]) - m.spring(z[0]);
  return Probe{t, sigma * z[1], sigma * F, SlipState{z[0], z[1]}};
}

// At the step's ends the stepper's own derivatives give F (first same as last): no evaluation.
Probe probe(const DomainModel<double>& m, const Step<4>& s, double sigma, double t) {
  if (t == s.t0) return make_probe(m, sigma, t, *s.z0, s.dz0);
  if (t == s.t1) return make_probe(m, sigma, t, *s.z1, s.dz1);
  StateN<4> z;
  s.state_at(t, z);
  return make_probe(m, sigma, t, z, nullptr);
}

// G alone at t: the dense output's w, without the force (and its slip law).
double probe_g(const Step<4>& s, double sigma, double t) {
  if (t == s.t0) return sigma * (*s.z0)[1];
  if (t == s.t1) return sigma * (*s.z1)[1];
  StateN<4> z;
  s.state_at(t, z);
  return sigma * z[1];
}

// The state at t by a fresh integration, error-controlled, from the accepted step's start: more
// accurate than the dense output, which is of fourth order, and than the accepted step itself when
// it reached past the boundary, a step sized for the far side of the event (the state form is
// autonomous, so the integration may start at t0 = 0).
Probe polish(const DomainModel<double>& m, const Rhs<0, 0>& rhs, const Step<4>& s, double sigma, double t,
             const WalkLimits& lim, NumericFlowStats& stats) {
  if (t == s.t0) return make_probe(m, sigma, t, *s.z0, s.dz0);
  StateN<4> z = *s.z0, dz;
  if (land<4>(rhs, z, t - s.t0, lim, stats) != WalkEnd::done) z = *s.z1;
  rhs(z, dz, t);
  return make_probe(m, sigma, t, z, &dz);
}

}  // namespace

NumericFlow::NumericFlow(const DomainModel<double>& m, double rtol) : m_(m), rtol_(rtol) {
  const double f = std::abs(m.A0) + std::max(std::abs(m.b), std::abs(m.s)) + 2.0 * std::abs(m.d * m.V) + 1e-300;
  // The linear part's time scale caps the steps of walks (so that a step holds at most one closest
  // approach). The slip law's own scale, vs over its slope, acts only in a boundary layer next to
  // w = 0, which the step control resolves by itself: a cap from it would cost a small vs dearly.
  const double rate = m.rate();
  atol_x_ = rtol * f / m.c;
  atol_w_ = rtol * f / rate;
  max_step_ = 0.5 / rate;
  // Softening (k < 0): past the barrier √(c/|k|) the spring pushes outwards and the motion escapes.
  const double scale = f / m.c + std::abs(m.V) / rate;
  escape_ = m.cubic < 0.0 ? 1e3 * (std::sqrt(m.c / -m.cubic) + scale) : 1e12 * scale;
}

double NumericFlow::force_rate(double x, double w, double phase) const {
  double slope;
  const double y = m_.V + w;
  const double friction = stage_friction<false>(m_.slip_profile(), y, slope, nullptr);
  const double F = m_.A0 * std::cos(phase) - friction - 2.0 * m_.d * y - m_.spring(x);
  return -m_.A0 * m_.omega * std::sin(phase) - (slope + 2.0 * m_.d) * F - (m_.c + 3.0 * m_.cubic * x * x) * y;
}

SlipState NumericFlow::advance(double x0, double w0, double phase0, double tau) const {
  if (tau == 0.0) return SlipState{x0, w0};
  StateN<4> z = start_state<0, 0>(x0, w0, phase0);
  const WalkLimits lim{StateError{rtol_, atol_x_, atol_w_}, 0.0, first_step(max_step_, rtol_), escape_};
  if (land<4>(Rhs<0, 0>{&m_}, z, tau, lim, stats_) != WalkEnd::done) return SlipState{NAN, NAN};
  return SlipState{z[0], z[1]};
}

SlipState NumericFlow::advance(double x0, double w0, double phase0, double tau, const ParamArray<double>* directions,
                               int count, FlowSensitivities& out, bool with_w0) const {
  const WalkLimits lim{StateError{rtol_, atol_x_, atol_w_}, 0.0, first_step(max_step_, rtol_), escape_};
  if (with_w0) {
    if (count == 0) return advance_sensitive<3, 0>(m_, directions, x0, w0, phase0, tau, lim, stats_, out);
    if (count == 1) return advance_sensitive<3, 1>(m_, directions, x0, w0, phase0, tau, lim, stats_, out);
    return advance_sensitive<3, 2>(m_, directions, x0, w0, phase0, tau, lim, stats_, out);
  }
  if (count == 0) return advance_sensitive<2, 0>(m_, directions, x0, w0, phase0, tau, lim, stats_, out);
  if (count == 1) return advance_sensitive<2, 1>(m_, directions, x0, w0, phase0, tau, lim, stats_, out);
  return advance_sensitive<2, 2>(m_, directions, x0, w0, phase0, tau, lim, stats_, out);
}

// On each accepted step, G = σ w and G' = σ F at its ends and middle: the first root lies in the
// first half-step where G ends ≤ 0, or where G' rises through 0 to a minimum with G ≤ 0.
NumericFlow::Return NumericFlow::first_return(double x0, double w0, double phase0, double horizon,
                                              bool tangent_start) const {
  Return out;
  out.z = SlipState{x0, w0};
  const double sigma = m_.sigma();
  const Rhs<0, 0> rhs{&m_};
  const bool boundary = w0 == 0.0;
  int order = 1;
  if (boundary) {
    double K0 = sigma * force(x0, 0.0, phase0);
    const double noise = 1e-9 * (std::abs(m_.A0) + std::abs(m_.s) + std::abs(m_.spring(std::abs(x0))) + 1.0);
    if (tangent_start && std::abs(K0) <= noise) K0 = 0.0;
    if (K0 < 0.0 || (K0 == 0.0 && !(sigma * force_rate(x0, 0.0, phase0) > 0.0))) {
      out.end = End::leaves_domain;
      out.z = SlipState{x0, w0};
      out.force = sigma * K0;
      return out;
    }
    order = K0 == 0.0 ? 2 : 1;
  } else if (sigma * w0 < 0.0) {
    out.end = End::leaves_domain;
    out.z = SlipState{x0, w0};
    return out;
  }
  bool found = false;
  const WalkLimits lim{StateError{rtol_, atol_x_, atol_w_}, max_step_, first_step(max_step_, rtol_), escape_};
  auto on_step = [&](const Step<4>& s) {
    // From the boundary, the first step's G divided by t^order: positive from t = 0 on.
    const bool divided = boundary && s.t0 == 0.0;
    auto divide = [&](double g, double t) {
      if (!divided) return g;
      return t == 0.0 ? 1.0 : g / (order == 1 ? t : t * t);
    };
    auto g_at = [&](double t) { return divide(probe_g(s, sigma, t), t); };
    auto g1_at = [&](double t) { return probe(m_, s, sigma, t).g1; };
    const double ts[3] = {s.t0, 0.5 * (s.t0 + s.t1), s.t1};
    double G[3], G1[3];
    for (int i = 0; i < 3; ++i) {  // one dense-output probe per time gives both
      const Probe p = probe(m_, s, sigma, ts[i]);
      G[i] = divide(p.g, ts[i]);
      G1[i] = p.g1;
    }
    if (divided) G1[0] = std::max(G1[0], 0.0);  // the departure: G' ≥ 0 by the checks above
    for (int i = 0; i < 2; ++i) {
      double hi = ts[i + 1], ghi = G[i + 1];
      if (G1[i] < 0.0 && G1[i + 1] > 0.0) {  // a minimum inside: is it below y = V?
        const double tmin = bracket_root([&](double t) { return -g1_at(t); }, ts[i], -G1[i], ts[i + 1], -G1[i + 1]);
        const double gmin = g_at(tmin);
        if (gmin <= 0.0) hi = tmin, ghi = gmin;
      }
      if (ghi > 0.0) continue;
      double t = bracket_root(g_at, ts[i], G[i], hi, ghi);
      Probe p = polish(m_, rhs, s, sigma, t, lim, stats_);
      for (int it = 0; it < 3 && p.g1 != 0.0; ++it) {  // Newton on G with polished states
        const double dt = -p.g / p.g1;
        if (!(std::abs(dt) <= 0.5 * (s.t1 - s.t0))) break;
        t += dt;
        p = polish(m_, rhs, s, sigma, t, lim, stats_);
        if (std::abs(dt) <= 1e-15 * std::max(1.0, std::abs(t))) break;
      }
      // A return after the horizon (the last step reaches past it; the end may fall on the
      // return itself): the flight is still on at the horizon, whose state is reported below.
      if (t > horizon) break;
      out.end = End::returned;
      out.t = t;
      out.z = SlipState{p.z.x, 0.0};
      out.force = sigma * p.g1;
      found = true;
      return false;
    }
    if (s.t1 >= horizon) {
      const Probe p = probe(m_, s, sigma, horizon);
      out.t = horizon;
      out.z = p.z;
      out.force = sigma * p.g1;
    }
    return true;
  };
  const WalkEnd e = walk<4>(rhs, start_state<0, 0>(x0, w0, phase0), horizon, false, lim, stats_, on_step);
  if (found) return out;
  if (e == WalkEnd::escaped) out.end = End::escaped;
  else if (e == WalkEnd::failed) out.end = End::failed;
  else out.end = End::horizon;
  return out;
}

std::vector<NumericFlow::Minimum> NumericFlow::interior_minima(double x0, double w0, double phase0, double tau,
                                                               bool tangent_start) const {
  std::vector<Minimum> out;
  const double sigma = m_.sigma();
  const Rhs<0, 0> rhs{&m_};
  const WalkLimits lim{StateError{rtol_, atol_x_, atol_w_}, max_step_, first_step(max_step_, rtol_), escape_};
  walk<4>(rhs, start_state<0, 0>(x0, w0, phase0), tau, true, lim, stats_, [&](const Step<4>& s) {
    auto g1_at = [&](double t) { return probe(m_, s, sigma, t).g1; };
    const double ts[3] = {s.t0, 0.5 * (s.t0 + s.t1), s.t1};
    double G1[3];
    for (int i = 0; i < 3; ++i) G1[i] = g1_at(ts[i]);
    // After a stick G' = F starts from 0, and its computed value is rounding noise: not a minimum.
    if (tangent_start && s.t0 == 0.0) G1[0] = std::max(G1[0], 0.0);
    for (int i = 0; i < 2; ++i) {
      if (!(G1[i] < 0.0 && G1[i + 1] > 0.0)) continue;
      double t = bracket_root([&](double q) { return -g1_at(q); }, ts[i], -G1[i], ts[i + 1], -G1[i + 1]);
      Probe p = polish(m_, rhs, s, sigma, t, lim, stats_);
      for (int it = 0; it < 2; ++it) {  // Newton on G' = σF with G'' = σ dF/dt
        const double g2 = sigma * force_rate(p.z.x, p.z.w, phase0 + m_.omega * t);
        if (g2 == 0.0) break;
        const double dt = -p.g1 / g2;
        if (!(std::abs(dt) <= s.t1 - s.t0)) break;
        t += dt;
        p = polish(m_, rhs, s, sigma, t, lim, stats_);
      }
      if (t > 0.0 && t < tau) out.push_back(Minimum{t, p.g});
    }
    return out.size() < 1000;
  });
  return out;
}

std::vector<SlipState> NumericFlow::states_at(double x0, double w0, double phase0, const std::vector<double>& times) const {
  std::vector<SlipState> out;
  out.reserve(times.size());
  std::size_t i = 0;
  for (; i < times.size() && times[i] <= 0.0; ++i) out.push_back(SlipState{x0, w0});
  if (i == times.size()) return out;
  const WalkLimits lim{StateError{rtol_, atol_x_, atol_w_}, max_step_, first_step(max_step_, rtol_), escape_};
  walk<4>(Rhs<0, 0>{&m_}, start_state<0, 0>(x0, w0, phase0), times.back(), true, lim, stats_, [&](const Step<4>& s) {
    for (; i < times.size() && times[i] <= s.t1; ++i) {
      StateN<4> z;
      s.state_at(times[i], z);
      out.push_back(SlipState{z[0], z[1]});
    }
    return true;
  });
  while (out.size() < times.size()) out.push_back(SlipState{NAN, NAN});
  return out;
}

}  // namespace stickslip
