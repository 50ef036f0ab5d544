#include "stickslip/flight_map.hpp"

#include <algorithm>
#include <cmath>

namespace stickslip {

namespace {
constexpr long kExactPhaseEvery = 16;

// The last few interior-minima walks of this thread, by their exact inputs. A continuation step
// asks for each flight's minima twice at the same point (the grazing clearance among the event
// functions, then the admissibility check); the walk is a pure function of these inputs, so the
// second asks gets the first's result, bit for bit.
struct MinimaKey {
  double d, b, c, A0, omega, V, x0, y0, phase0, tau;
  int alpha;
  bool tangent;
  bool operator==(const MinimaKey&) const = default;
};
struct MinimaMemo {
  static constexpr int kSize = 8;
  MinimaKey keys[kSize];
  std::vector<FlightMap::Minimum> values[kSize];
  int used = 0, next = 0;
  const std::vector<FlightMap::Minimum>* find(const MinimaKey& k) const {
    for (int i = 0; i < used; ++i)
      if (keys[i] == k) return &values[i];
    return nullptr;
  }
  void put(const MinimaKey& k, const std::vector<FlightMap::Minimum>& v) {
    keys[next] = k;
    values[next] = v;
    next = (next + 1) % kSize;
    used = std::min(used + 1, kSize);
  }
};
thread_local MinimaMemo minima_memo;
}  // namespace

FlightMap::FlightMap(const Parameters& p, int alpha)
    : osc_(p.oscillator(alpha)), alpha_(alpha), sigma_(alpha == 1 ? 1.0 : -1.0), V_(p.V) {
  xeq_ = -osc_.b / osc_.c;
  sqrt_c_ = std::sqrt(osc_.c);
  mu_ = std::max(0.0, -2.0 * osc_.d);
  // A quarter of the fastest time scale: most steps are certified by test 1 or 2 at once.
  short_time_ = 0.5 / fastest_rate(osc_);
  step_ = make_propagator(osc_, short_time_);
  step_cos_ = std::cos(osc_.omega * step_.tau);
  step_sin_ = std::sin(osc_.omega * step_.tau);
  if (p.numeric(alpha)) numeric_.emplace(p.domain_model(alpha), p.flow.rtol);
}

PhaseState<double> FlightMap::state_at(double x0, double y0, double phase0, double t) const {
  if (!numeric_) return flow(osc_, x0, y0, phase0, t);
  const SlipState z = numeric_->advance(x0, y0 - V_, phase0, t);
  return PhaseState<double>{z.x, V_ + z.w};
}

std::vector<PhaseState<double>> FlightMap::states_at(double x0, double y0, double phase0,
                                                     const std::vector<double>& times) const {
  std::vector<PhaseState<double>> out;
  out.reserve(times.size());
  if (!numeric_) {
    for (double t : times) out.push_back(flow(osc_, x0, y0, phase0, t));
    return out;
  }
  for (const SlipState& z : numeric_->states_at(x0, y0 - V_, phase0, times)) out.push_back(PhaseState<double>{z.x, V_ + z.w});
  return out;
}

Arrival FlightMap::numeric_arrival(double x0, double y0, double phase0, double horizon, bool tangent_start) const {
  const NumericFlow::Return r = numeric_->first_return(x0, y0 - V_, phase0, horizon, tangent_start);
  Arrival out;
  switch (r.end) {
    case NumericFlow::End::returned: out.end = FlightEnd::returned; break;
    case NumericFlow::End::horizon: out.end = FlightEnd::horizon; break;
    case NumericFlow::End::leaves_domain: out.end = FlightEnd::leaves_domain; break;
    case NumericFlow::End::escaped: out.end = FlightEnd::escaped; break;
    case NumericFlow::End::failed: out.end = FlightEnd::failed; break;
  }
  out.duration = r.t;
  out.x = r.z.x;
  out.y = out.end == FlightEnd::returned ? V_ : V_ + r.z.w;
  out.phase = phase0 + osc_.omega * r.t;
  out.force = r.force;
  return out;
}

RootSample FlightMap::sample(double t, double x, double y, double cos_phase, double sin_phase) const {
  const double a = osc_.A0 * cos_phase - osc_.b - 2.0 * osc_.d * y - osc_.c * x;  // F_α (Eq. 33)
  const double a1 = -osc_.A0 * osc_.omega * sin_phase - 2.0 * osc_.d * a - osc_.c * y;
  return RootSample{t, sigma_ * (y - V_), sigma_ * a, sigma_ * a1, x, y};
}

void FlightMap::bounds(const RootSample& a, double s, double M[4]) const {
  const double A = std::abs(osc_.A0), W = osc_.omega;
  const double u = sqrt_c_ * (a.x - xeq_);
  const double w = std::sqrt(u * u + a.y * a.y);
  const double B = (mu_ > 0.0 ? std::exp(mu_ * s) : 1.0) * (w + A * s);  // |y|, √c|x - x_eq| ≤ B
  const double d2 = 2.0 * std::abs(osc_.d);
  M[0] = A + (d2 + sqrt_c_) * B;                   // |x''| = |F|
  M[1] = A * W + d2 * M[0] + osc_.c * B;           // |x'''|
  M[2] = A * W * W + d2 * M[1] + osc_.c * M[0];    // |x''''|
  M[3] = A * W * W * W + d2 * M[2] + osc_.c * M[1];  // |x'''''|
  for (int i = 0; i < 4; ++i) M[i] *= 1.0 + 1e-12;
}

double FlightMap::bound3(const RootSample& a, const RootSample& b) const {
  double M[4];
  bounds(a, b.t - a.t, M);
  return M[2];
}

std::vector<FlightMap::Minimum> FlightMap::interior_minima(double x0, double y0, double phase0, double tau,
                                                           bool tangent_start) const {
  if (numeric_) return numeric_minima(x0, y0, phase0, tau, tangent_start && y0 == V_);
  const MinimaKey key{osc_.d, osc_.b, osc_.c, osc_.A0, osc_.omega, V_, x0, y0, phase0, tau, alpha_, tangent_start};
  if (const auto* known = minima_memo.find(key)) return *known;
  std::vector<Minimum> out = walk_minima(x0, y0, phase0, tau, tangent_start);
  minima_memo.put(key, out);
  return out;
}

std::vector<FlightMap::Minimum> FlightMap::walk_minima(double x0, double y0, double phase0, double tau,
                                                       bool tangent_start) const {
  std::vector<Minimum> out;
  const bool tangent = tangent_start && y0 == V_;
  // H = s G' with its derivatives; s flips at each root so that H > 0 left of the next root.
  double s = 1.0;
  // H and its derivatives at time t from the state z there and cos, sin of the phase.
  auto derivative_of = [&](double t, const PhaseState<double>& z, double c, double sn) {
    RootSample g = sample(t, z.x, z.y, c, sn);
    // After a stick G' = F_α starts from 0: early on, its divided increment is exact where F_α
    // itself would be rounding noise (and would show spurious minima at the start).
    if (tangent && t <= short_time_) g.g1 = sigma_ * t * divided_force_increment(osc_, x0, y0, phase0, t);
    const double a = sigma_ * g.g1, a1 = sigma_ * g.g2;
    const double a2 = -osc_.A0 * osc_.omega * osc_.omega * c - 2.0 * osc_.d * a1 - osc_.c * a;
    return RootSample{t, s * g.g1, s * g.g2, s * sigma_ * a2, z.x, z.y};
  };
  // Inside a step (roots, bisections): the flow from the flight's start.
  auto derivative_sample = [&](double t) {
    const double phase = phase0 + osc_.omega * t;
    const double c = std::cos(phase), sn = std::sin(phase);
    return derivative_of(t, advance_to(osc_, make_propagator(osc_, t), x0, y0, c, sn), c, sn);
  };
  // At a step's end: the state advanced from the step's start with the shared step propagator,
  // and cos, sin of the phase rotated by the step (recomputed every kExactPhaseEvery steps and
  // after each root), as the first-return walk does.
  double cph = std::cos(phase0), sph = std::sin(phase0);
  long rotations = 0;
  auto step_end = [&](const RootSample& from) {
    const double t = from.t + step_.tau;
    if (++rotations % kExactPhaseEvery == 0) {
      cph = std::cos(phase0 + osc_.omega * t);
      sph = std::sin(phase0 + osc_.omega * t);
    } else {
      const double c1 = cph * step_cos_ - sph * step_sin_;
      sph = sph * step_cos_ + cph * step_sin_;
      cph = c1;
    }
    return derivative_of(t, advance_to(osc_, step_, from.x, from.y, cph, sph), cph, sph);
  };
  auto bound = [&](const RootSample& l, const RootSample& r) {
    double M[4];
    bounds(l, r.t - l.t, M);
    return M[3];
  };
  RootSearchStats stats;
  RootSample a = derivative_sample(0.0);
  if (tangent) a.g = 0.0;  // G'(0) = F_α = 0 at a stick's end
  // G falls from the start, convex: the first minimum came in through the start.
  bool dip = false;
  if (a.g < 0.0 || (a.g == 0.0 && a.g1 < 0.0)) {  // G' starts negative: H = -G'
    s = -1.0;
    a = derivative_sample(0.0);
    if (tangent) a.g = 0.0;
    dip = tangent ? a.g2 < 0.0 : a.g1 < 0.0;  // G'''(0) > 0 (G''(0) > 0), with H = -G'
  }
  const double h = step_.tau;
  double t = 0.0;
  bool first = true, reached = false;
  while (t < tau && out.size() < 1000) {
    const double t_next = std::min(tau, t + h);
    // A full step past the start's divided range from the step's start; the last, short one, and
    // those near a tangent start, directly.
    const bool full = t + h < tau && (!tangent || t + h > short_time_);
    const RootSample b = full ? step_end(a) : derivative_sample(t_next);
    if (!full) {
      cph = std::cos(phase0 + osc_.omega * t_next);
      sph = std::sin(phase0 + osc_.omega * t_next);
      rotations = 0;
    }
    if (auto br = first_root_in(a, b, derivative_sample, bound, stats)) {
      const RootSample r = locate_root(*br, derivative_sample, stats);
      if (r.t >= tau) break;
      if (s < 0.0) {  // G' rose through zero: a local minimum of G
        const double phase = phase0 + osc_.omega * r.t;
        out.push_back(Minimum{r.t, sample(r.t, r.x, r.y, std::cos(phase), std::sin(phase)).g});
        out.back().through_start = first && dip;
      }
      first = false;
      s = -s;
      a = derivative_sample(r.t);
      a.g = 0.0;
      t = r.t;
      cph = std::cos(phase0 + osc_.omega * t);
      sph = std::sin(phase0 + osc_.omega * t);
      rotations = 0;
      continue;
    }
    if (stats.degenerate) break;
    a = b;
    t = t_next;
    reached = t >= tau;
  }
  // G rises from the last minimum into the end (H = G' > 0 there), convex at the end.
  if (reached && s > 0.0 && !out.empty() && a.g1 > 0.0) out.back().through_end = true;
  return out;
}

bool FlightMap::convex_start(double x0, double phase0, bool tangent_start) const {
  if (numeric_) {  // G'' = σ dF/dt, and G''' by its difference over a short time
    const NumericFlow& f = *numeric_;
    const double g2 = sigma_ * f.force_rate(x0, 0.0, phase0);
    if (!tangent_start) return g2 > 0.0;
    const double dt = 1e-6 * short_time_;
    const SlipState z = f.advance(x0, 0.0, phase0, dt);
    return sigma_ * f.force_rate(z.x, z.w, phase0 + osc_.omega * dt) > g2;
  }
  const RootSample a = sample(0.0, x0, V_, std::cos(phase0), std::sin(phase0));
  if (!tangent_start) return a.g2 > 0.0;
  // G''' = σ d²F/dt² = σ(-A0 Ω² cos φ - 2d dF/dt - c F), at the start.
  const double F = sigma_ * a.g1, dF = sigma_ * a.g2;
  return sigma_ * (-osc_.A0 * osc_.omega * osc_.omega * std::cos(phase0) - 2.0 * osc_.d * dF - osc_.c * F) > 0.0;
}

std::vector<FlightMap::Minimum> FlightMap::numeric_minima(double x0, double y0, double phase0, double tau,
                                                           bool tangent) const {
  std::vector<Minimum> out;
  const NumericFlow& f = *numeric_;
  for (const NumericFlow::Minimum& m : f.interior_minima(x0, y0 - V_, phase0, tau, tangent)) out.push_back(Minimum{m.t, m.g});
  if (out.empty()) return out;
  // The ends' derivatives, G' = σF, G'' = σ dF/dt (G''' from a tangent start by a difference).
  const double w0 = y0 - V_;
  const double g1 = sigma_ * f.force(x0, w0, phase0), g2 = sigma_ * f.force_rate(x0, w0, phase0);
  if (tangent ? g2 < 0.0 : g1 < 0.0) {
    bool convex = g2 > 0.0;
    if (tangent) {
      const double dt = 1e-3 * out.front().t;
      const SlipState z = f.advance(x0, w0, phase0, dt);
      convex = sigma_ * f.force_rate(z.x, z.w, phase0 + osc_.omega * dt) > g2;
    }
    out.front().through_start = convex;
  }
  const SlipState e = f.advance(x0, w0, phase0, tau);
  const double phase1 = phase0 + osc_.omega * tau;
  if (sigma_ * f.force(e.x, e.w, phase1) > 0.0 && sigma_ * f.force_rate(e.x, e.w, phase1) > 0.0) out.back().through_end = true;
  return out;
}

Arrival FlightMap::operator()(double x0, double y0, double phase0, double horizon, bool tangent_start) const {
  if (numeric_) return numeric_arrival(x0, y0, phase0, horizon, tangent_start);
  Arrival out;
  // cos, sin of the phase at the current step's start: advanced by the step's rotation, and
  // recomputed directly every kExactPhaseEvery steps so that its rounding cannot accumulate.
  double cph = std::cos(phase0), sph = std::sin(phase0);
  RootSample a = sample(0.0, x0, y0, cph, sph);
  if (a.g == 0.0) {
    // F_α = 0 at a stick's end by construction: rounding is set to zero, a real force is not.
    if (tangent_start && std::abs(a.g1) <= 1e-9 * (std::abs(osc_.A0) + std::abs(osc_.b) + osc_.c * std::abs(x0) + 1.0))
      a.g1 = 0.0;
    if (!(a.g1 > 0.0 || (a.g1 == 0.0 && a.g2 > 0.0))) {
      out.end = FlightEnd::leaves_domain;
      out.x = x0;
      out.y = y0;
      out.phase = phase0;
      out.force = sigma_ * a.g1;
      return out;
    }
  } else if (a.g < 0.0) {
    out.end = FlightEnd::leaves_domain;
    return out;
  }
  // From the boundary, the distance to it early in the flight is the velocity increment, which
  // the divided Taylor series gives to full relative precision (y - V itself would be rounding
  // noise for flights of 1e-10 s). From a tangent start (F_α(0) = 0) it is the increment beyond
  // the zero slope, and G' = F_α is the force increment, likewise divided: computed directly, F_α
  // has a rounding error of ~1e-14 which would swamp G'' t on a short flight and mislead the
  // certification.
  const bool from_boundary = a.g == 0.0, tangent = from_boundary && a.g1 == 0.0;
  auto at = [&](double t) {
    const double phase = phase0 + osc_.omega * t;
    const double c = std::cos(phase), s = std::sin(phase);
    const PhaseState<double> z = advance_to(osc_, make_propagator(osc_, t), x0, y0, c, s);
    RootSample r = sample(t, z.x, z.y, c, s);
    if (from_boundary && t <= short_time_) {
      if (tangent) {
        r.g = sigma_ * t * t * divided_velocity_increment(osc_, x0, y0, phase0, t, 2);
        r.g1 = sigma_ * t * divided_force_increment(osc_, x0, y0, phase0, t);
      } else {
        r.g = sigma_ * t * divided_velocity_increment(osc_, x0, y0, phase0, t, 1);
      }
    }
    return r;
  };
  auto bound = [&](const RootSample& l, const RootSample& r) { return bound3(l, r); };
  const double h = step_.tau;
  for (long k = 0;; ++k) {
    const double t_next = (k + 1) * h;
    RootSample b;
    if (t_next >= horizon) {
      b = at(horizon);
    } else {
      if ((k + 1) % kExactPhaseEvery == 0) {
        const double phase = phase0 + osc_.omega * t_next;
        cph = std::cos(phase);
        sph = std::sin(phase);
      } else {
        const double c1 = cph * step_cos_ - sph * step_sin_;
        sph = sph * step_cos_ + cph * step_sin_;
        cph = c1;
      }
      const PhaseState<double> z = advance_to(osc_, step_, a.x, a.y, cph, sph);
      b = sample(t_next, z.x, z.y, cph, sph);
    }
    if (auto br = first_root_in(a, b, at, bound, out.stats)) {
      const RootSample r = locate_root(*br, at, out.stats);
      if (out.stats.degenerate) {  // the departure could not be resolved from the return
        out.end = FlightEnd::degenerate;
        return out;
      }
      out.end = FlightEnd::returned;
      out.duration = r.t;
      out.x = r.x;
      out.y = V_;
      out.phase = phase0 + osc_.omega * r.t;
      out.force = sigma_ * r.g1;
      return out;
    }
    if (out.stats.degenerate) {
      out.end = FlightEnd::degenerate;
      return out;
    }
    if (b.t >= horizon) {
      out.end = FlightEnd::horizon;
      out.duration = b.t;
      out.x = b.x;
      out.y = b.y;
      out.phase = phase0 + osc_.omega * b.t;
      out.force = sigma_ * b.g1;
      return out;
    }
    a = b;
  }
}

}  // namespace stickslip
