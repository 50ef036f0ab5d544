// The accuracy of the exact flows (flow.hpp) against a 50-digit route (tests/flow50.hpp: the
// exponential of the forcing-augmented matrix in cpp_bin_float_50), over random oscillators of
// each damping regime and flight times from 1e-8 to 100 natural periods. The error is that of the
// state (√c x, y) relative to its size; printed as the table in docs/numerics.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "flow50.hpp"

using namespace stickslip;

namespace {

struct Regime {
  const char* name;
  double (*damping)(double c, std::mt19937& g);  // d from c
};

double log_uniform(std::mt19937& g, double a, double b) {
  return a * std::pow(b / a, std::uniform_real_distribution<double>(0.0, 1.0)(g));
}

}  // namespace

int main() {
  const Regime regimes[] = {
      {"undamped (d = 0)", [](double, std::mt19937&) { return 0.0; }},
      {"underdamped (0 < d < sqrt c)", [](double c, std::mt19937& g) { return std::sqrt(c) * log_uniform(g, 1e-3, 0.99); }},
      {"critically damped (d = sqrt c)", [](double c, std::mt19937&) { return std::sqrt(c); }},
      {"overdamped (d > sqrt c)", [](double c, std::mt19937& g) { return std::sqrt(c) * log_uniform(g, 1.01, 1e3); }},
      {"negative damping (d < 0)", [](double c, std::mt19937& g) { return -std::sqrt(c) * log_uniform(g, 1e-3, 0.5); }},
  };
  const struct {
    const char* name;
    double lo, hi;  // τ in natural periods 2π/√c
  } spans[] = {{"1e-8 to 1e-3", 1e-8, 1e-3}, {"1e-3 to 1", 1e-3, 1.0}, {"1 to 100", 1.0, 100.0}};
  std::mt19937 gen(2026);
  const int n = 400;
  std::printf("| regime | tau (natural periods) | cases | median error | max error | max error / (eps (1 + (Ω + √c + abs d) τ)) |\n|---|---|---|---|---|---|\n");
  for (const Regime& r : regimes)
    for (const auto& s : spans) {
      std::vector<double> err;
      double worst_ratio = 0.0;  // error over eps (1 + Ωτ + √c τ): the rounding of the phase and time
      for (int i = 0; i < n; ++i) {
        LinearOscillator<double> o;
        o.c = log_uniform(gen, 1e-2, 1e3);
        o.d = r.damping(o.c, gen);
        o.omega = std::sqrt(o.c) * log_uniform(gen, 1e-2, 1e2);
        o.A0 = log_uniform(gen, 1e-1, 1e3) * o.c;
        o.b = std::uniform_real_distribution<double>(-1.0, 1.0)(gen) * o.c;
        // Negative damping grows as e^{|d|τ}: keep the growth below e^30 so that the state stays finite.
        double tau = log_uniform(gen, s.lo, s.hi) * 2.0 * M_PI / std::sqrt(o.c);
        if (o.d < 0.0) tau = std::min(tau, 30.0 / -o.d);
        const double x0 = std::uniform_real_distribution<double>(-2.0, 2.0)(gen);
        const double y0 = std::uniform_real_distribution<double>(-2.0, 2.0)(gen) * std::sqrt(o.c);
        const double phase0 = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(gen);
        const PhaseState<double> z = flow(o, x0, y0, phase0, tau);
        const ref50::State50 ref = ref50::flow50(o, x0, y0, phase0, tau);
        const ref50::R50 w = sqrt(ref50::R50(o.c));
        const ref50::R50 ex = (ref50::R50(z.x) - ref.x) * w, ey = ref50::R50(z.y) - ref.y;
        const ref50::R50 size = sqrt(ref.x * ref.x * o.c + ref.y * ref.y);
        err.push_back(static_cast<double>(sqrt(ex * ex + ey * ey) / size));
        worst_ratio = std::max(worst_ratio, err.back() / (2.2e-16 * (1.0 + (o.omega + std::sqrt(o.c) + std::abs(o.d)) * tau)));
      }
      std::sort(err.begin(), err.end());
      std::printf("| %s | %s | %d | %.1e | %.1e | %.1f |\n", r.name, s.name, n, err[err.size() / 2], err.back(), worst_ratio);
    }
}
