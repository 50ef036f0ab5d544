// The closed-form partial derivatives of an exact flight from the boundary (flow.hpp), for the
// Newton Jacobians of the equation systems.
#pragma once

#include "stickslip/flow.hpp"

namespace stickslip {

// A flight from (x0, y0) at φ0 over τ with its divided velocity increment of order m (flow.hpp),
// and their partial derivatives with respect to x0, φ0 and τ (y0 held), in closed form: the
// transition matrix's column for x0, the forcing's phase derivative Re[i e^{iφ1} (I, L)] for φ0,
// the vector field at the end for τ (the Taylor series, differentiated term by term, where the
// increment is summed from it). The end state and the increment are those of flow() and
// divided_velocity_increment() bit for bit. Used for the Newton Jacobians of exact domains in
// place of dual numbers through the flow.
struct FlightPartials {
  PhaseState<double> end;
  double divided = 0.0;
  double x[3] = {0.0, 0.0, 0.0};        // ∂x(τ)/∂(x0, φ0, τ)
  double increment[3] = {0.0, 0.0, 0.0};  // ∂divided/∂(x0, φ0, τ)
};
FlightPartials flight_partials(const LinearOscillator<double>& o, double x0, double y0, double phase0, double tau,
                               int m);

}  // namespace stickslip
