#include "stickslip/lyapunov.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "stickslip/error.hpp"
#include "stickslip/flow.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/number_text.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr long kMaxPeriods = 10'000'000;  // the simulator's own limit on a run's length

// Sums of log growth over the window's two halves, for an estimate and its spread.
struct HalfSums {
  double first = 0.0, second = 0.0;
  void add(long j, long n, double v) { (2 * j <= n ? first : second) += v; }
  ExponentEstimate estimate(long n, double period) const {
    const long n1 = n / 2, n2 = n - n1;
    ExponentEstimate e;
    e.period = period;
    e.per_time = (first + second) / (n * period);
    e.spread = n1 > 0 ? std::abs(first / (n1 * period) - second / (n2 * period)) : 0.0;
    return e;
  }
};

// The product of the variations' maps along the simulated motion, renormalised (QR) at every
// forcing period's end φ0 + 2πj; the logs are summed once j > transient.
class TangentWalk {
 public:
  TangentWalk(const Parameters& p, double phase0, long transient, long periods)
      : p_(p), model_{p.domain_model(1), p.domain_model(2)}, phase0_(phase0), transient_(transient), periods_(periods) {
    for (int a = 1; a <= 2; ++a)
      if (p.numeric(a)) numeric_[a - 1].emplace(model_[a - 1], p.flow.rtol);
  }
  // `keep_states`: the states at every period end, from the start, for the second route.
  TangentWalk(const Parameters& p, const State& initial, long transient, long periods, bool keep_states)
      : TangentWalk(p, initial.phase, transient, periods) {
    keep_states_ = keep_states;
    if (keep_states_) states_.push_back(initial);
  }

  // The flow of map `map` (0 stick, 1 or 2 flight) from (x0, y0) over phases [a, b].
  void segment(int map, double x0, double y0, double a, double b) {
    State s{x0, y0, a};
    for (; j_ <= transient_ + periods_ && boundary(j_) <= b; ++j_) {
      advance(map, s, boundary(j_));
      if (keep_states_) states_.push_back(s);
      renormalise();
    }
    advance(map, s, b);
  }

  // The saltation where map `from` hands over to map `to` at (x, V) and phase φ.
  void switching(int from, int to, double x, double phase) {
    if (from == to) return;
    const bool counted = j_ > transient_;
    Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
    if (to == 0) {  // into a stick: the velocity is fixed
      S(1, 1) = 0.0;
      sticks_ += counted;
    } else if (from == 0) {  // a stick ends on S_β = 0; the flight starts with K_β
      const DomainModel<double>& m = model_[to - 1];
      const double K = m.boundary_force(x, phase);
      if (K != 0.0) S(1, 0) = -(m.c + 3.0 * m.cubic * x * x) * K / m.stick_force_rate(x, phase);
    } else {  // crossing y = V
      S(1, 1) = model_[to - 1].boundary_force(x, phase) / model_[from - 1].boundary_force(x, phase);
      crossings_ += counted;
    }
    M_ = S * M_;
  }

  LyapunovResult result() const {
    LyapunovResult r;
    r.period = kTwoPi / p_.omega;
    r.exponents[0] = sums_[0].estimate(periods_, r.period);
    r.exponents[1] = sums_[1].estimate(periods_, r.period);
    r.sticks = sticks_;
    r.crossings = crossings_;
    r.collapsed = sticks_ > 0;
    if (r.collapsed) r.exponents[1] = ExponentEstimate{-std::numeric_limits<double>::infinity(), 0.0, r.period};
    return r;
  }
  // The motion's states at the period ends φ0 + 2πj, j = 0, ..., transient + periods (when kept).
  const std::vector<State>& states() const { return states_; }

 private:
  double boundary(long j) const { return phase0_ + kTwoPi * double(j); }

  // The state and the variations carried from s to phase φ in map `map`: the exact flow's
  // closed-form transition matrix, or the numeric flow's variational equations.
  void advance(int map, State& s, double phase) {
    const double t = (phase - s.phase) / p_.omega, phase0 = s.phase;
    if (!(t > 0.0)) return;
    s.phase = phase;
    if (map == 0) {  // a stick keeps δx; δy is 0 from its start
      s.x += p_.V * t;
      return;
    }
    Eigen::Matrix2d F;
    if (numeric_[map - 1]) {
      FlowSensitivities d;
      const SlipState z = numeric_[map - 1]->advance(s.x, s.y - p_.V, phase0, t, nullptr, 0, d, true);
      if (!std::isfinite(z.x) || !std::isfinite(z.w))
        throw LyapunovUnresolved("the numeric flow of domain " + std::to_string(map) + " failed near phase " + number_text(phase));
      F << d.start[0][0], d.start[0][1], d.start[1][0], d.start[1][1];
      s.x = z.x;
      s.y = p_.V + z.w;
    } else {
      const LinearOscillator<double> o = model_[map - 1].linear_oscillator();
      const Propagator<double> P = make_propagator(o, t);
      transition_matrix(o, P, F(0, 0), F(0, 1), F(1, 0), F(1, 1));
      const PhaseState<double> z = stickslip::advance(o, P, s.x, s.y, phase0);
      s.x = z.x;
      s.y = z.y;
    }
    M_ = F * M_;
  }

  // Gram-Schmidt of M Q in the plane: q2 is q1 turned by a right angle.
  void renormalise() {
    const Eigen::Matrix2d Y = M_ * Q_;
    const double r11 = Y.col(0).norm();
    if (!(r11 > 0.0) || !std::isfinite(r11))
      throw LyapunovUnresolved("the variations left double precision near phase " + number_text(boundary(j_)) +
                               " (a switching too close to grazing)");
    const Eigen::Vector2d q1 = Y.col(0) / r11, q2(-q1.y(), q1.x());
    const double r22 = q2.dot(Y.col(1));
    Q_.col(0) = q1;
    Q_.col(1) = q2;
    M_.setIdentity();
    if (j_ <= transient_) return;
    sums_[0].add(j_ - transient_, periods_, std::log(r11));
    sums_[1].add(j_ - transient_, periods_, std::log(std::abs(r22)));
  }

  const Parameters& p_;
  const DomainModel<double> model_[2];
  std::optional<NumericFlow> numeric_[2];
  const double phase0_;
  const long transient_, periods_;
  long j_ = 1;  // the next period end to renormalise at
  Eigen::Matrix2d M_ = Eigen::Matrix2d::Identity(), Q_ = Eigen::Matrix2d::Identity();
  HalfSums sums_[2];
  bool keep_states_ = false;
  std::vector<State> states_;
  long sticks_ = 0, crossings_ = 0;
};

void check_run(const SimulationResult& r, const char* what) {
  if (r.stop != SimulationStop::end_of_time && r.stop != SimulationStop::stuck)
    throw LyapunovUnresolved(std::string(what) + " stopped after " + number_text(r.simulated_periods, 6) +
                             " periods: " + r.message + "; the exponents are not claimed");
}

// The second route: a neighbour δ away from the motion's state at each period end, simulated over
// the period by the plain simulator and compared with the motion's next period end; its growth is
// summed once past the transient (through which its direction aligns, as the first route's frame
// does) and it is put back to δ along the difference (Benettin). The motion is the same run the
// first route walked, so the two differ only by linearisation.
ExponentEstimate benettin(const Parameters& p, const std::vector<State>& states, const LyapunovOptions& o) {
  if (states.size() != std::size_t(o.transient + o.periods + 1))
    throw LyapunovUnresolved("the run's period ends were not all reached (" + std::to_string(states.size()) + " states)");
  SimulateOptions so;
  so.periods = 1.0;
  double ux = 1.0 / std::sqrt(2.0), uy = ux;
  HalfSums sums;
  for (long j = 1; j <= o.transient + o.periods; ++j) {
    const State& a = states[j - 1];
    const double eps = o.separation * (1.0 + std::abs(a.x) + std::abs(a.y));
    const SimulationResult rb = simulate(p, State{a.x + eps * ux, a.y + eps * uy, a.phase}, so);
    check_run(rb, "the neighbour's simulation");
    const double dx = rb.final_state.x - states[j].x, dy = rb.final_state.y - states[j].y, d = std::hypot(dx, dy);
    if (!(d > 0.0) || !std::isfinite(d))
      throw LyapunovUnresolved("the neighbour merged with the motion or overflowed after " + std::to_string(j) + " periods");
    if (j > o.transient) sums.add(j - o.transient, o.periods, std::log(d / eps));
    if (j % 256 == 0 && stop_requested(o.progress, 0.5 + 0.5 * double(j) / double(o.transient + o.periods)))
      throw LyapunovUnresolved("stopped on request after " + std::to_string(j) + " of the second route's periods");
    ux = dx / d, uy = dy / d;
  }
  return sums.estimate(o.periods, kTwoPi / p.omega);
}

}  // namespace

bool LyapunovOptions::is_valid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (periods < 2 || periods > kMaxPeriods)
    return fail("periods = " + std::to_string(periods) + " must be in [2, " + std::to_string(kMaxPeriods) + "] (two halves for the spread)");
  if (transient < 0 || transient > kMaxPeriods - periods)
    return fail("transient = " + std::to_string(transient) + " must be in [0, " + std::to_string(kMaxPeriods - periods) +
                "] (transient + periods at most " + std::to_string(kMaxPeriods) + ")");
  if (!(separation > 1e-14 && separation < 1e-2))
    return fail("separation = " + number_text(separation) + " must be in (1e-14, 1e-2)");
  return true;
}

LyapunovResult lyapunov_spectrum(const Parameters& p, const State& initial, const LyapunovOptions& o) {
  p.validate();
  std::string why;
  if (!o.is_valid(&why)) throw InputError("lyapunov: " + why);
  if (p.A0 == 0.0) throw InputError("lyapunov: A0 = 0 leaves no forcing period to renormalise over; give a forced scene (A0 != 0)");
  SimulateOptions so;
  so.periods = double(o.transient + o.periods);
  // The run is the work's first half when the second route follows (about as long again).
  if (o.progress) so.progress = [&](const Progress& q) {
    Progress scaled = q;
    scaled.fraction = o.two_routes ? 0.5 * q.fraction : q.fraction;
    return o.progress(scaled);
  };
  const SimulationResult r = simulate(p, initial, so);
  check_run(r, "the simulation");
  TangentWalk walk(p, initial, o.transient, o.periods, o.two_routes);
  const double end = initial.phase + kTwoPi * double(o.transient + o.periods);
  const int first = initial.y > p.V ? 1 : initial.y < p.V ? 2 : 0;
  if (r.points.empty()) walk.segment(first, initial.x, initial.y, initial.phase, end);
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const SwitchingPoint& q = r.points[k];
    if (k == 0 && q.phase > initial.phase) {
      walk.segment(first, initial.x, initial.y, initial.phase, q.phase);
      walk.switching(first, q.map, q.x, q.phase);
    } else if (k > 0) {
      walk.switching(r.points[k - 1].map, q.map, q.x, q.phase);
    }
    walk.segment(q.map, q.x, p.V, q.phase, k + 1 < r.points.size() ? r.points[k + 1].phase : end);
  }
  LyapunovResult out = walk.result();
  out.steady = r.steady;
  if (o.two_routes) out.benettin = benettin(p, walk.states(), o);
  return out;
}

}  // namespace stickslip
