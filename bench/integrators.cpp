// Issue 10's integrator choice, measured on the project's work: short flights from the boundary,
// each needing its end point and its Jacobian ∂(x, w)/∂(x0, φ0). Per method, scene and tolerance:
// the error of the end state and of the Jacobian against a 50-digit variational integration
// (tests/ref50_orbit.hpp) and the CPU time per flight (Google Benchmark; one flight per
// iteration, cycling through the set). scripts/integrators turns the CSV into docs/numerics.md's
// table.
//
// The flights: 24 per scene, alternately in Ω1 and Ω2, from (x0, y = V) at a random phase φ0
// where the flight enters its domain, over its whole duration (to its first return, located at
// rtol 1e-13). Scenes: the paper's at Ω = 4 with an exponential Stribeck law (s = ±40, vs = 1),
// with a cubic spring (cubic = 50), and the paper's own (linear, through the numeric flow).
// STICKSLIP_FLIGHT_FRACTION=0.999 (environment) ends every flight that fraction of the way
// instead, just inside its domain.
//
// Methods. `ours` is the library (NumericFlow::advance: Dormand-Prince 5(4), the excitation
// carried as the state (cos φ, sin φ), error control on the state alone). The others integrate
// the same variational system with the stepper exchanged, in one of two formulations: H, the
// harmonic state of the library, or E, the excitation explicit in time, A0 cos(φ0 + Ωt) (a
// cosine and sine per evaluation); a suffix c marks the slip law continued from the flight's own
// domain past w = 0 (slip_law below, the library's) instead of |w| (the library's before). Odeint's controlled
// Runge-Kutta steppers use the library's error weighting on the state; odeint's Bulirsch-Stoer
// controls every component (it takes no error checker). CVODES (when SUNDIALS is found) integrates (x, w) with two forward sensitivities
// (x0, and φ0 as a parameter of the forcing), analytic sensitivity right-hand sides and Jacobian,
// dense direct linear solver, staggered corrector, sensitivities out of the error test, one solver
// object re-initialised per flight.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ref50_orbit.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/parameters.hpp"

#ifdef STICKSLIP_HAVE_CVODES
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#endif

using namespace stickslip;
namespace odeint = boost::numeric::odeint;

namespace {

// ---------------------------------------------------------------------------------------------
// The flights and their 50-digit references.

struct FlightCase {
  DomainModel<double> m;
  double x0 = 0.0, phase0 = 0.0, tau = 0.0;
  double x = 0.0, w = 0.0, J[2][2] = {};  // the reference end and ∂(x, w)/∂(x0, φ0)
};

struct Scene {
  const char* name;
  Parameters p;
  double x_range;  // starts x0 in [-x_range, x_range]
};

const std::vector<Scene>& scenes() {
  static const std::vector<Scene> s = [] {
    Parameters st = Parameters::paper(), cu = Parameters::paper(), li = Parameters::paper();
    st.friction = SlipLaw::exponential;
    st.set(Param::s, 40.0);
    st.vs = 1.0;
    cu.set(Param::cubic, 50.0);
    li.flow.kind = FlowKind::numeric;
    return std::vector<Scene>{{"stribeck", st, 6.0}, {"cubic", cu, 2.0}, {"paper", li, 6.0}};
  }();
  return s;
}

std::vector<FlightCase> make_flights(const Scene& sc) {
  std::vector<FlightCase> out;
  std::mt19937 gen(10);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  while (out.size() < 24) {
    FlightCase f;
    f.m = sc.p.domain_model(1 + static_cast<int>(out.size() % 2));
    f.x0 = sc.x_range * (2.0 * U(gen) - 1.0);
    f.phase0 = 2.0 * M_PI * U(gen);
    if (!(f.m.sigma() * f.m.boundary_force(f.x0, f.phase0) > 1e-3)) continue;  // must enter its domain
    const NumericFlow::Return r = NumericFlow(f.m, 1e-13).first_return(f.x0, 0.0, f.phase0, 4.0 * M_PI / f.m.omega);
    if (r.end != NumericFlow::End::returned) continue;
    f.tau = r.t * (std::getenv("STICKSLIP_FLIGHT_FRACTION") ? std::atof(std::getenv("STICKSLIP_FLIGHT_FRACTION")) : 1.0);
    const ref50::Flight50 e = ref50::flight50(ref50::Domain50(f.m), ref50::R(f.x0), ref50::R(0), ref50::R(f.phase0),
                                              ref50::R(f.m.omega), ref50::R(f.tau));
    f.x = static_cast<double>(e.x);
    f.w = static_cast<double>(e.w);
    for (int r2 = 0; r2 < 2; ++r2)
      for (int j = 0; j < 2; ++j) f.J[r2][j] = static_cast<double>(e.J[r2][j]);
    out.push_back(f);
  }
  return out;
}

const std::vector<FlightCase>& flights(std::size_t scene) {
  static std::vector<std::vector<FlightCase>> cache(scenes().size());
  if (cache[scene].empty()) cache[scene] = make_flights(scenes()[scene]);
  return cache[scene];
}

struct Result {
  double x = NAN, w = NAN, J[2][2] = {{NAN, NAN}, {NAN, NAN}};
  long steps = 0;
};

// The tolerances of the library (NumericFlow's constructor), for the other methods.
struct Tolerance {
  double rtol, atol_x, atol_w, first_step;
  Tolerance(const DomainModel<double>& m, double r) : rtol(r) {
    const double f = std::abs(m.A0) + std::max(std::abs(m.b), std::abs(m.s)) + 2.0 * std::abs(m.d * m.V) + 1e-300;
    double rate = m.rate();
    if (m.law != SlipLaw::coulomb) rate = std::max(rate, std::abs(m.s - m.b) * std::max(1.0, m.delta) / m.vs);
    atol_x = r * f / m.c;
    atol_w = r * f / rate;
    first_step = 0.5 / rate * std::min(1.0, 2.0 * std::pow(r, 0.2));
  }
};

// ---------------------------------------------------------------------------------------------
// The variational systems for odeint.

template <std::size_t N>
using StateN = std::array<double, N>;

// The slip law b_α(y) and its slope. `continued` is the library's (model.hpp): u = σ w / vs, the
// law of the flight's own domain continued analytically past w = 0, where every flight starts and
// ends. Without it, u = |w| / vs (the library's law before this measurement): a stage that lands
// on the far side of w = 0 sees the kink and the slope's sign flips. The scenes here have δ = 1.
template <bool Continued>
double slip_law(const DomainModel<double>& m, double y, double& slope) {
  if constexpr (Continued) {
    return m.friction_with_slope(y, slope);
  } else {
    slope = 0.0;
    if (m.law == SlipLaw::coulomb) return m.b;
    const double w = y - m.V, sign = w >= 0.0 ? 1.0 : -1.0, ds = m.s - m.b, u = std::abs(w) / m.vs;
    if (m.law == SlipLaw::rational) {
      const double q = 1.0 / (1.0 + u);
      slope = -ds * sign * q * q / m.vs;
      return m.b + ds * q;
    }
    const double e = std::exp(-u);
    slope = -ds * sign * e / m.vs;
    return m.b + ds * e;
  }
}

// Harmonic (the library's): x, w, cos φ, sin φ, then (∂x, ∂w) along x0 and φ0.
template <bool Continued>
struct HarmonicRhs {
  static constexpr std::size_t N = 8;
  static constexpr bool harmonic = true;
  const DomainModel<double>* m;
  void operator()(const StateN<N>& z, StateN<N>& dz, double) const {
    double slope;
    const double y = m->V + z[1], b = slip_law<Continued>(*m, y, slope);
    const double Fx = -(m->c + 3.0 * m->cubic * z[0] * z[0]), Fw = -(slope + 2.0 * m->d);
    dz[0] = y;
    dz[1] = m->A0 * z[2] - b - 2.0 * m->d * y - m->spring(z[0]);
    dz[2] = -m->omega * z[3];
    dz[3] = m->omega * z[2];
    dz[4] = z[5];
    dz[5] = Fx * z[4] + Fw * z[5];
    dz[6] = z[7];
    dz[7] = Fx * z[6] + Fw * z[7] - m->A0 * z[3];
  }
  static StateN<N> start(double x0, double phase0) { return {x0, 0.0, std::cos(phase0), std::sin(phase0), 1.0, 0.0, 0.0, 0.0}; }
  static constexpr int sens = 4;  // index of the first sensitivity
};

// Explicit in time: x, w, then (∂x, ∂w) along x0 and φ0; the forcing A0 cos(φ0 + Ωt).
template <bool Continued>
struct ExplicitRhs {
  static constexpr std::size_t N = 6;
  static constexpr bool harmonic = false;
  const DomainModel<double>* m;
  double phase0 = 0.0;
  void operator()(const StateN<N>& z, StateN<N>& dz, double t) const {
    double slope;
    const double phase = phase0 + m->omega * t, y = m->V + z[1], b = slip_law<Continued>(*m, y, slope);
    const double Fx = -(m->c + 3.0 * m->cubic * z[0] * z[0]), Fw = -(slope + 2.0 * m->d);
    dz[0] = y;
    dz[1] = m->A0 * std::cos(phase) - b - 2.0 * m->d * y - m->spring(z[0]);
    dz[2] = z[3];
    dz[3] = Fx * z[2] + Fw * z[3];
    dz[4] = z[5];
    dz[5] = Fx * z[4] + Fw * z[5] - m->A0 * std::sin(phase);
  }
  static StateN<N> start(double x0, double) { return {x0, 0.0, 1.0, 0.0, 0.0, 0.0}; }
  static constexpr int sens = 2;
};

// The library's error weighting (numeric_flow.cpp's StateError) on the state's components alone.
template <bool Harmonic>
struct StateError {
  double rtol, atol_x, atol_w;
  template <class Algebra, class State, class Deriv, class Err, class Time>
  double error(Algebra&, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    const double adt = std::abs(dt);
    const double ex = std::abs(x_err[0]) / (atol_x + rtol * (std::abs(x_old[0]) + adt * std::abs(dxdt_old[0])));
    const double ew = std::abs(x_err[1]) / (atol_w + rtol * (std::abs(x_old[1]) + adt * std::abs(dxdt_old[1])));
    double e = std::max(ex, ew);
    if constexpr (Harmonic) e = std::max(e, std::max(std::abs(x_err[2]), std::abs(x_err[3])) / (2.0 * rtol));
    return std::isfinite(e) ? e : 1e300;
  }
};

template <class Rhs>
Result collect(const StateN<Rhs::N>& z, long steps) {
  Result r;
  r.x = z[0];
  r.w = z[1];
  for (int row = 0; row < 2; ++row)
    for (int j = 0; j < 2; ++j) r.J[row][j] = z[Rhs::sens + 2 * j + row];
  r.steps = steps;
  return r;
}

template <class Rhs>
Rhs make_rhs(const FlightCase& f) {
  if constexpr (Rhs::harmonic) return Rhs{&f.m};
  else return Rhs{&f.m, f.phase0};
}

// A controlled odeint Runge-Kutta stepper from t = 0 to exactly τ.
template <template <class> class Stepper, class Rhs, bool Fsal>
Result odeint_rk(const FlightCase& f, double rtol) {
  using S = StateN<Rhs::N>;
  using Tag = std::conditional_t<Fsal, odeint::explicit_error_stepper_fsal_tag, odeint::explicit_error_stepper_tag>;
  using Err = StateError<Rhs::harmonic>;
  const Tolerance tol(f.m, rtol);
  odeint::controlled_runge_kutta<Stepper<S>, Err, odeint::default_step_adjuster<double, double>, odeint::initially_resizer, Tag>
      ctrl(Err{rtol, tol.atol_x, tol.atol_w});
  const Rhs rhs = make_rhs<Rhs>(f);
  S z = Rhs::start(f.x0, f.phase0), dz{};
  if constexpr (Fsal) rhs(z, dz, 0.0);
  double t = 0.0, dt = tol.first_step;
  long steps = 0;
  for (int fails = 0; t < f.tau && fails < 200;) {
    const bool last = t + dt >= f.tau;
    if (last) dt = f.tau - t;
    odeint::controlled_step_result res;
    if constexpr (Fsal) res = ctrl.try_step(rhs, z, dz, t, dt);
    else res = ctrl.try_step(rhs, z, t, dt);
    if (res == odeint::fail) {
      ++fails;
      continue;
    }
    fails = 0;
    ++steps;
    if (last) break;
  }
  return collect<Rhs>(z, steps);
}

template <class S>
using Dopri5 = odeint::runge_kutta_dopri5<S>;
template <class S>
using Fehlberg78 = odeint::runge_kutta_fehlberg78<S>;
template <class S>
using CashKarp54 = odeint::runge_kutta_cash_karp54<S>;

// Odeint's Bulirsch-Stoer: its own error test, over every component (eps_abs the smaller of the
// state's absolute tolerances).
template <class Rhs>
Result odeint_bs(const FlightCase& f, double rtol) {
  using S = StateN<Rhs::N>;
  const Tolerance tol(f.m, rtol);
  odeint::bulirsch_stoer<S> bs(std::min(tol.atol_x, tol.atol_w), rtol);
  const Rhs rhs = make_rhs<Rhs>(f);
  S z = Rhs::start(f.x0, f.phase0);
  double t = 0.0, dt = tol.first_step;
  long steps = 0;
  for (int fails = 0; t < f.tau && fails < 200;) {
    const bool last = t + dt >= f.tau;
    if (last) dt = f.tau - t;
    if (bs.try_step(rhs, z, t, dt) == odeint::fail) {
      ++fails;
      continue;
    }
    fails = 0;
    ++steps;
    if (last) break;
  }
  return collect<Rhs>(z, steps);
}

Result ours(const FlightCase& f, double rtol) {
  const NumericFlow nf(f.m, rtol);
  FlowSensitivities S;
  const SlipState z = nf.advance(f.x0, 0.0, f.phase0, f.tau, nullptr, 0, S, false);
  Result r;
  r.x = z.x;
  r.w = z.w;
  for (int row = 0; row < 2; ++row) r.J[row][0] = S.start[row][0], r.J[row][1] = S.start[row][2];
  r.steps = nf.stats().steps;
  return r;
}

#ifdef STICKSLIP_HAVE_CVODES
// ---------------------------------------------------------------------------------------------
// CVODES: (x, w) with sensitivities to x0 and φ0; one solver object per benchmark, re-initialised
// for each flight (what a map evaluation would do).

struct CvodesData {
  const DomainModel<double>* m = nullptr;
  double phase0 = 0.0;
  bool continued = false;
  double law(double y, double& slope) const { return continued ? slip_law<true>(*m, y, slope) : slip_law<false>(*m, y, slope); }
};

int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  const auto* d = static_cast<const CvodesData*>(data);
  const DomainModel<double>& m = *d->m;
  const double* z = N_VGetArrayPointer(y);
  double* dz = N_VGetArrayPointer(ydot);
  const double yv = m.V + z[1];
  double slope;
  dz[0] = yv;
  dz[1] = m.A0 * std::cos(d->phase0 + m.omega * t) - d->law(yv, slope) - 2.0 * m.d * yv - m.spring(z[0]);
  return 0;
}

int cv_jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  const auto* d = static_cast<const CvodesData*>(data);
  const DomainModel<double>& m = *d->m;
  const double* z = N_VGetArrayPointer(y);
  SM_ELEMENT_D(J, 0, 0) = 0.0;
  SM_ELEMENT_D(J, 0, 1) = 1.0;
  SM_ELEMENT_D(J, 1, 0) = -(m.c + 3.0 * m.cubic * z[0] * z[0]);
  double slope;
  d->law(m.V + z[1], slope);
  SM_ELEMENT_D(J, 1, 1) = -(slope + 2.0 * m.d);
  return 0;
}

int cv_sens(int ns, sunrealtype t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* data, N_Vector, N_Vector) {
  const auto* d = static_cast<const CvodesData*>(data);
  const DomainModel<double>& m = *d->m;
  const double* z = N_VGetArrayPointer(y);
  double slope;
  d->law(m.V + z[1], slope);
  const double Fx = -(m.c + 3.0 * m.cubic * z[0] * z[0]), Fw = -(slope + 2.0 * m.d);
  for (int j = 0; j < ns; ++j) {
    const double* s = N_VGetArrayPointer(yS[j]);
    double* ds = N_VGetArrayPointer(ySdot[j]);
    ds[0] = s[1];
    ds[1] = Fx * s[0] + Fw * s[1] - (j == 1 ? m.A0 * std::sin(d->phase0 + m.omega * t) : 0.0);
  }
  return 0;
}

class Cvodes {
 public:
  Cvodes(int lmm, bool continued, const FlightCase& first, double rtol) : continued_(continued), rtol_(rtol) {
    SUNContext_Create(nullptr, &ctx_);
    y_ = N_VNew_Serial(2, ctx_);
    atol_ = N_VNew_Serial(2, ctx_);
    yS_ = N_VCloneVectorArray(2, y_);
    set_start(first);
    mem_ = CVodeCreate(lmm, ctx_);
    CVodeInit(mem_, cv_rhs, 0.0, y_);
    set_tolerances(first);
    A_ = SUNDenseMatrix(2, 2, ctx_);
    ls_ = SUNLinSol_Dense(y_, A_, ctx_);
    CVodeSetLinearSolver(mem_, ls_, A_);
    CVodeSetJacFn(mem_, cv_jac);
    CVodeSetMaxNumSteps(mem_, 1000000);
    CVodeSetUserData(mem_, &data_);
    CVodeSensInit(mem_, 2, CV_STAGGERED, cv_sens, yS_);
    CVodeSensEEtolerances(mem_);
    CVodeSetSensErrCon(mem_, SUNFALSE);
  }
  ~Cvodes() {
    CVodeFree(&mem_);
    SUNLinSolFree(ls_);
    SUNMatDestroy(A_);
    N_VDestroyVectorArray(yS_, 2);
    N_VDestroy(atol_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Cvodes(const Cvodes&) = delete;
  Cvodes& operator=(const Cvodes&) = delete;

  Result run(const FlightCase& f) {
    set_start(f);
    CVodeReInit(mem_, 0.0, y_);
    set_tolerances(f);
    CVodeSensReInit(mem_, CV_STAGGERED, yS_);
    CVodeSetStopTime(mem_, f.tau);
    sunrealtype t = 0.0;
    Result r;
    if (CVode(mem_, f.tau, y_, &t, CV_NORMAL) < 0) return r;
    CVodeGetSens(mem_, &t, yS_);
    const double* z = N_VGetArrayPointer(y_);
    r.x = z[0];
    r.w = z[1];
    for (int j = 0; j < 2; ++j)
      for (int row = 0; row < 2; ++row) r.J[row][j] = N_VGetArrayPointer(yS_[j])[row];
    long n = 0;
    CVodeGetNumSteps(mem_, &n);
    r.steps = n;
    return r;
  }

 private:
  void set_tolerances(const FlightCase& f) {
    const Tolerance tol(f.m, rtol_);
    N_VGetArrayPointer(atol_)[0] = tol.atol_x;
    N_VGetArrayPointer(atol_)[1] = tol.atol_w;
    CVodeSVtolerances(mem_, rtol_, atol_);
  }
  void set_start(const FlightCase& f) {
    data_ = CvodesData{&f.m, f.phase0, continued_};
    N_VGetArrayPointer(y_)[0] = f.x0;
    N_VGetArrayPointer(y_)[1] = 0.0;
    N_VConst(0.0, yS_[0]);
    N_VConst(0.0, yS_[1]);
    N_VGetArrayPointer(yS_[0])[0] = 1.0;
  }
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr;
  N_Vector* yS_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  CvodesData data_;
  bool continued_;
  double rtol_;
};
#endif

// ---------------------------------------------------------------------------------------------
// The benchmarks.

// A method: a function of (flight, rtol), or a factory of a stateful runner (CVODES).
using Runner = std::function<Result(const FlightCase&)>;
struct Method {
  const char* name;
  std::function<Runner(const FlightCase& first, double rtol)> make;
};

template <Result (*F)(const FlightCase&, double)>
Method plain(const char* name) {
  return Method{name, [](const FlightCase&, double rtol) { return Runner([rtol](const FlightCase& f) { return F(f, rtol); }); }};
}

std::vector<Method> methods() {
  std::vector<Method> m = {
      plain<ours>("ours:dopri5-H"),
      plain<odeint_rk<Dopri5, HarmonicRhs<true>, true>>("odeint:dopri5-Hc"),
      plain<odeint_rk<Dopri5, ExplicitRhs<false>, true>>("odeint:dopri5-E"),
      plain<odeint_rk<Fehlberg78, HarmonicRhs<false>, false>>("odeint:rkf78-H"),
      plain<odeint_rk<Fehlberg78, ExplicitRhs<false>, false>>("odeint:rkf78-E"),
      plain<odeint_rk<Fehlberg78, HarmonicRhs<true>, false>>("odeint:rkf78-Hc"),
      plain<odeint_rk<CashKarp54, HarmonicRhs<false>, false>>("odeint:cash-karp54-H"),
      plain<odeint_bs<HarmonicRhs<false>>>("odeint:bulirsch-stoer-H"),
      plain<odeint_bs<HarmonicRhs<true>>>("odeint:bulirsch-stoer-Hc"),
  };
#ifdef STICKSLIP_HAVE_CVODES
  struct Cv {
    const char* name;
    int lmm;
    bool continued;
  };
  for (const Cv c : {Cv{"cvodes:adams-E", CV_ADAMS, false}, Cv{"cvodes:adams-Ec", CV_ADAMS, true},
                     Cv{"cvodes:bdf-E", CV_BDF, false}, Cv{"cvodes:bdf-Ec", CV_BDF, true}}) {
    m.push_back(Method{c.name, [c](const FlightCase& first, double rtol) {
                         auto cv = std::make_shared<Cvodes>(c.lmm, c.continued, first, rtol);
                         return Runner([cv](const FlightCase& f) { return cv->run(f); });
                       }});
  }
#endif
  return m;
}

// Errors over a scene's flights: the end state's (x scaled by 1 + |x|, w by 1 + |y|), the
// Jacobian's (by 1 + its largest entry), the maximum and the median.
struct Errors {
  double state_max = 0.0, state_median = 0.0, jacobian_max = 0.0, steps = 0.0;
};

Errors errors_of(const std::vector<FlightCase>& fs, const Runner& run) {
  std::vector<double> e;
  Errors out;
  for (const FlightCase& f : fs) {
    const Result r = run(f);
    const double es = std::max(std::abs(r.x - f.x) / (1.0 + std::abs(f.x)), std::abs(r.w - f.w) / (1.0 + std::abs(f.m.V + f.w)));
    double jmax = 0.0, ej = 0.0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) jmax = std::max(jmax, std::abs(f.J[i][j]));
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) ej = std::max(ej, std::abs(r.J[i][j] - f.J[i][j]) / (1.0 + jmax));
    e.push_back(std::isfinite(es) ? es : 1.0);
    out.jacobian_max = std::max(out.jacobian_max, std::isfinite(ej) ? ej : 1.0);
    out.steps += static_cast<double>(r.steps) / static_cast<double>(fs.size());
  }
  std::sort(e.begin(), e.end());
  out.state_max = e.back();
  out.state_median = e[e.size() / 2];
  return out;
}

void run_benchmark(benchmark::State& st, std::size_t scene, const Method& method, int digits) {
  const double rtol = std::pow(10.0, -digits);
  const std::vector<FlightCase>& fs = flights(scene);
  const Runner run = method.make(fs.front(), rtol);
  const Errors e = errors_of(fs, run);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(run(fs[i]));
    i = (i + 1) % fs.size();
  }
  st.counters["rtol"] = rtol;
  st.counters["state_error"] = e.state_max;
  st.counters["state_error_median"] = e.state_median;
  st.counters["jacobian_error"] = e.jacobian_max;
  st.counters["error_over_rtol"] = e.state_max / rtol;
  st.counters["steps"] = e.steps;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const std::vector<Method> ms = methods();
  for (std::size_t s = 0; s < scenes().size(); ++s)
    for (const Method& m : ms)
      for (int digits : {6, 8, 10, 12}) {
        const std::string name = std::string("Integrator/") + scenes()[s].name + "/" + m.name + "/rtol:1e-" + std::to_string(digits);
        benchmark::RegisterBenchmark(name.c_str(), [s, m, digits](benchmark::State& st) { run_benchmark(st, s, m, digits); })
            ->Unit(benchmark::kMicrosecond)
            ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
      }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
