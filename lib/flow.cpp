#include "stickslip/flow.hpp"

namespace stickslip {
template Propagator<double> make_propagator(const LinearOscillator<double>&, const double&);
}  // namespace stickslip
