// The numeric flow of a domain whose model is not linear (a Stribeck slip law, a cubic spring;
// model.hpp), by Boost.Odeint's Dormand-Prince 5(4) pair with its dense output (the choice and
// its measurements: docs/numerics.md). A linear domain never comes here unless the user asks for
// it (--flow numeric), which is how the numeric path is checked against the exact one.
//
// The state is (x, w) with w = y - V the relative velocity: a flight from the boundary starts at
// w = 0 exactly, so w(τ) keeps its full relative precision however short the flight, and the
// divided increments w/τ and (w - K0 τ)/τ² of the equation system (flow.hpp's
// divided_velocity_increment) need no series. Sensitivities come from the variational equations
// integrated with the state (error control on the state alone): ∂(x, w)/∂(x0, w0, φ0), and
// ∂(x, w)/∂θ along up to two parameter directions θ (weights over the parameter slots).
//
// Returns and closest approaches are located on the dense output, watching the sign of G = ±w
// and of its derivative ±F at both ends and the middle of every step (a sign test on w alone
// misses a shallow dip), and each located time is polished by a fresh step from the accepted step
// before it and a Newton correction, to the integrator's accuracy.
#pragma once

#include <atomic>

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "stickslip/flow.hpp"
#include "stickslip/model.hpp"

namespace stickslip {

// Which flow a scene's domains use: `automatic` is exact wherever the domain is linear.
enum class FlowKind { automatic, exact, numeric };
std::string_view flow_kind_name(FlowKind k);  // "auto", "exact", "numeric"
std::optional<FlowKind> flow_kind_from_name(std::string_view name);

struct FlowOptions {
  FlowKind kind = FlowKind::automatic;
  double rtol = 1e-10;  // the numeric flow's relative tolerance, in (1e-14, 1e-2)

  bool is_valid(std::string* why) const;
};

// A numeric flow's state: displacement and relative velocity w = y - V.
struct SlipState {
  double x = 0.0;
  double w = 0.0;
};

// ∂(x, w)(τ) with respect to the start (x0, w0, φ0) and along parameter directions.
struct FlowSensitivities {
  double start[2][3] = {};  // rows x, w; columns x0, w0, φ0
  double param[2][2] = {};  // rows x, w; column j: direction j
  int directions = 0;
};

// A flow's work. Its methods are const and threads that share a system share its flows, so the
// counts are atomic (relaxed: they order nothing); each integration adds its counts once, at its end.
struct NumericFlowStats {
  std::atomic<long> flights{0};  // integrations started
  std::atomic<long> steps{0};    // accepted steps
  std::atomic<long> rejected{0};

  NumericFlowStats() = default;
  NumericFlowStats(const NumericFlowStats& o) { *this = o; }
  NumericFlowStats& operator=(const NumericFlowStats& o) {
    flights.store(o.flights.load(std::memory_order_relaxed), std::memory_order_relaxed);
    steps.store(o.steps.load(std::memory_order_relaxed), std::memory_order_relaxed);
    rejected.store(o.rejected.load(std::memory_order_relaxed), std::memory_order_relaxed);
    return *this;
  }
  void add(long flights_, long steps_, long rejected_) {
    flights.fetch_add(flights_, std::memory_order_relaxed);
    steps.fetch_add(steps_, std::memory_order_relaxed);
    rejected.fetch_add(rejected_, std::memory_order_relaxed);
  }
};

class NumericFlow {
 public:
  static constexpr int kMaxDirections = 2;

  // The model must be valid; rtol in (1e-14, 1e-2).
  NumericFlow(const DomainModel<double>& m, double rtol);

  const DomainModel<double>& model() const { return m_; }
  double rtol() const { return rtol_; }
  const NumericFlowStats& stats() const { return stats_; }

  // The state after τ (of either sign) from (x0, w0) at phase φ0. NaN when the motion escapes
  // (a softening spring) or the integrator fails.
  SlipState advance(double x0, double w0, double phase0, double tau) const;
  // The same with its sensitivities along `count` (≤ 2) parameter directions; those to w0 only
  // when asked for (a flight from the boundary starts at w0 = 0 whatever the unknowns).
  SlipState advance(double x0, double w0, double phase0, double tau, const ParamArray<double>* directions, int count,
                    FlowSensitivities& out, bool with_w0 = true) const;

  enum class End { returned, horizon, leaves_domain, escaped, failed };
  struct Return {
    End end = End::horizon;
    double t = 0.0;  // the return time, or how far the flight got
    SlipState z;     // the state there (w = 0 exactly when returned)
    double force = 0.0;  // F there
  };
  // The first return to y = V (w = 0) within `horizon` from (x0, w0) at φ0, in the domain of the
  // model (G = σ w > 0 inside). From the boundary (w0 = 0) the flight must enter: σF > 0, or
  // with `tangent_start` (F = 0 by construction) σ dF/dt > 0.
  Return first_return(double x0, double w0, double phase0, double horizon, bool tangent_start = false) const;

  struct Minimum {
    double t = 0.0;
    double g = 0.0;  // σ w at the minimum
  };
  // The interior local minima of G = σ w on (0, τ): a flight's closest approaches to y = V.
  // After a stick (`tangent_start`) G' starts from 0: its rounding is not a minimum.
  std::vector<Minimum> interior_minima(double x0, double w0, double phase0, double tau, bool tangent_start = false) const;

  // The states at ascending times (≥ 0) from (x0, w0) at φ0, for dense output.
  std::vector<SlipState> states_at(double x0, double w0, double phase0, const std::vector<double>& times) const;

  // F and dF/dt at a state.
  double force(double x, double w, double phase) const { return m_.force(x, m_.V + w, phase); }
  double force_rate(double x, double w, double phase) const;

 private:
  DomainModel<double> m_;
  double rtol_;
  double atol_x_, atol_w_;  // absolute tolerances: rtol times the displacement and velocity scales
  double max_step_;         // a step never spans more than a fraction of the fastest time scale
  double escape_;           // |x| beyond this: the motion escapes (softening) or has overflowed
  mutable NumericFlowStats stats_;
};

// The flow of a numeric domain from (x0, w0) at φ0 over τ, for a scalar T: double, or a
// ceres::Jet whose derivatives (with respect to x0, w0, φ0, τ and the parameter vector P) follow
// by the chain rule from the flow's sensitivities. At most two distinct parameter directions may
// carry derivatives (the Jacobian of a map has none, a parameter column one, an event curve two).
// Returns (x, w) at the end: w = y - V keeps its relative precision.
template <class T>
struct SlipStateT {
  T x{0.0};
  T w{0.0};
};

template <class T>
SlipStateT<T> numeric_flow(const NumericFlow& f, const T& x0, const T& w0, const T& phase0, const T& tau,
                           const ParamArray<T>& P) {
  if constexpr (std::is_arithmetic_v<T>) {
    (void)P;
    const SlipState s = f.advance(x0, w0, phase0, tau);
    return SlipStateT<T>{s.x, s.w};
  } else {
    constexpr int N = static_cast<int>(decltype(x0.v)::RowsAtCompileTime);
    ParamArray<double> dirs[NumericFlow::kMaxDirections];
    int which[N > 0 ? N : 1];  // the direction of each Jet component, -1 for none (a Jet<double, 0> has none)
    int count = 0;
    for (int j = 0; j < N; ++j) {
      ParamArray<double> d;
      bool any = false;
      for (std::size_t i = 0; i < kPrimaryParams; ++i) {
        d[i] = P[i].v[j];
        any = any || d[i] != 0.0;
      }
      which[j] = -1;
      if (!any) continue;
      for (int k = 0; k < count && which[j] < 0; ++k)
        if (dirs[k] == d) which[j] = k;
      if (which[j] >= 0) continue;
      if (count == NumericFlow::kMaxDirections)
        throw std::logic_error("numeric_flow: more than two parameter directions carry derivatives");
      dirs[count] = d;
      which[j] = count++;
    }
    FlowSensitivities S;
    const SlipState s = f.advance(x0.a, w0.a, phase0.a, tau.a, dirs, count, S, !w0.v.isZero());
    const double F = f.force(s.x, s.w, phase0.a + f.model().omega * tau.a);
    const double dz_dtau[2] = {f.model().V + s.w, F};
    T out[2];
    for (int r = 0; r < 2; ++r) {
      out[r] = T(r == 0 ? s.x : s.w);
      for (int j = 0; j < N; ++j) {
        double v = S.start[r][0] * x0.v[j] + S.start[r][1] * w0.v[j] + S.start[r][2] * phase0.v[j] + dz_dtau[r] * tau.v[j];
        if (which[j] >= 0) v += S.param[r][which[j]];
        out[r].v[j] = v;
      }
    }
    return SlipStateT<T>{out[0], out[1]};
  }
}

}  // namespace stickslip
