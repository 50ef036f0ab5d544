// Periodic orbits of a LinearSystem (n DOFs, one or more contacts) of a given word and N
// (docs/several-masses.md, "Periodic orbits"). The unknowns are the switching points: at point j
// (the start of segment j, in joint domain word[j]) every x, the velocities not pinned there (a
// contact stuck in word[j], or the contact c_j that switched, moves at its belt's speed) and the
// phase. Segment j's exact flow (linear_flow.hpp) from point j over the phase difference to
// point j + 1 (the last one closing after 2πN) must end on it: the x's, its free velocities, and
// the switching condition of c_{j+1} (w = 0 where it slipped; its stick force at +s or −s where
// it stuck). The Jacobian is the closed form's: ∂u(T)/∂u0 = e^{S T}, ∂u(T)/∂T = S u(T).
//
// The simulator (system_simulator.hpp) never uses these equations: it seeds them and checks them.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stickslip/linear_flow.hpp"
#include "stickslip/linear_system.hpp"
#include "stickslip/system_simulator.hpp"

namespace stickslip {

// One admissibility condition (as the one-mass Admissibility): ok when margin ≥ −tolerance.
struct SystemOrbitCheck {
  int segment = 0;          // 0-based, application order
  std::string condition{};  // "duration", "stays in its domain", "crossing force", "stick force"
  std::string detail{};
  double margin = 0.0;
  bool ok = true;
};

struct SystemOrbit {
  std::vector<JointDomain> word{};            // application order
  int periods = 1;                            // N
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;                      // max |equation| at the end
  std::vector<SystemSwitchingPoint> points{};  // the start of each segment; phase not reduced
  // Stability: the monodromy of (x, v) over N periods, the product of the segments'
  // state-transition matrices and the saltation matrix at each switching; its 2n multipliers,
  // larger modulus first (a stick makes one exactly 0).
  Eigen::MatrixXd monodromy{};
  std::vector<std::complex<double>> eigenvalues{};
  double spectral_radius = 0.0;
  bool stable = false;  // every multiplier inside the unit circle
  // A switching reached tangentially (its condition's rate within kTransversal of its terms'
  // size) has no saltation (it divides by that rate): no monodromy, no stability, `reason` says where.
  bool transversal = true;
  // Per switching (at the end of segment j): the rate of the condition that ends it, signed
  // positive where the orbit arrives transversally, relative to the size of its terms.
  std::vector<double> arrival_rates{};
  bool admissible = false;
  std::vector<SystemOrbitCheck> checks{};
  std::string reason{};  // why not converged / not admissible (one line)
  double time_ms = 0.0;

  const SystemOrbitCheck* first_failure() const;
  const SystemOrbitCheck* tightest() const;
};

// A switching whose rate is within this of its terms' size is not transversal: near a tangency
// the roots are double and resolved to ~√ε only, so a smaller rate is not told from 0 (and the
// saltation, divided by it, would carry its error magnified).
inline constexpr double kTransversal = 1e-6;

struct SystemOrbitOptions {
  double tolerance = 1e-11;  // on each equation, relative to the size of its terms
  int max_iterations = 60;
};

// The contact that switches at the start of each letter (the one in which it differs from the
// letter before, cyclically); throws InputError unless exactly one differs, or on a letter of
// the wrong size.
std::vector<int> switching_contacts(const LinearSystem& s, const std::vector<JointDomain>& word);

// The switching-point equations of a word with N periods on a system (copied): the layout of
// the unknowns z (per point: every x, its free velocities, the phase), the residual and its
// closed-form Jacobian. The flows of the joint domains are made once, when first needed.
class SystemOrbitEquations {
 public:
  SystemOrbitEquations(const LinearSystem& s, const std::vector<JointDomain>& word, int periods);

  const LinearSystem& system() const { return s_; }
  const std::vector<JointDomain>& word() const { return word_; }
  int periods() const { return N_; }
  int size() const { return size_; }
  int segments() const { return M_; }
  int switching(int j) const { return switching_[j]; }
  const LinearDomainFlow& flow(const JointDomain& d) const;
  const LinearDomainFlow& flow(int j) const { return flow(word_[j]); }
  // The event that ends segment j (contact c_{j+1} switching) as g·u + offset = 0.
  std::pair<const LinearFunctional*, double> end_event(int j) const;
  // Point j of the unknowns: pinned velocities at their belts' speeds.
  SystemSwitchingPoint point(const Eigen::VectorXd& z, int j) const;
  Eigen::VectorXd unknowns(const std::vector<SystemSwitchingPoint>& points) const;
  // The phase at which segment j ends (point j + 1's, by 2πN more for the last).
  double end_phase(const Eigen::VectorXd& z, int j) const;
  int phase_index(int j) const { return offset_[j] + n_ + static_cast<int>(free_[j].size()); }
  // Whether unknown i is a phase (else an x or a v).
  bool is_phase(int i) const;
  // The residual F and (with J) its Jacobian by the closed form; with `size`, each equation's
  // size, the sum of its terms' magnitudes (what its rounding is relative to).
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J, Eigen::VectorXd* size = nullptr) const;

 private:
  LinearSystem s_;
  std::vector<JointDomain> word_;
  int N_, n_, M_;
  int size_ = 0;
  std::vector<int> switching_, offset_;
  std::vector<std::vector<int>> free_;
  mutable std::map<int, std::unique_ptr<LinearDomainFlow>> cache_;
};

// The orbit at a root z of the equations (no Newton): its points, monodromy and multipliers
// (or why it is not transversal), arrival rates and admissibility; converged is set true.
SystemOrbit system_orbit_at(const SystemOrbitEquations& eq, const Eigen::VectorXd& z);

// Solves the word (application order; consecutive letters, cyclically, differ in exactly one
// contact) with N periods from `seed` (one point per letter, the start of its segment). Throws
// InputError on a bad word, a seed of the wrong size or an unforced system.
SystemOrbit solve_system_orbit(const LinearSystem& s, const std::vector<JointDomain>& word, int periods,
                               const std::vector<SystemSwitchingPoint>& seed, const SystemOrbitOptions& options = {});

// The same on equations already made (their flows kept: a continuation's trial at a parameter
// value it has evaluated). Throws InputError on an invalid or unforced system or a seed of the
// wrong size.
SystemOrbit solve_system_orbit(const SystemOrbitEquations& eq, const std::vector<SystemSwitchingPoint>& seed,
                               const SystemOrbitOptions& options = {});

// A seed from the simulator from `initial`: its steady state (word empty: whatever it is, in its
// canonical rotation), or the last stretch of the run whose segments follow `word` over N periods.
// Empty points with `why` set when there is none.
struct SystemSeed {
  std::vector<JointDomain> word{};
  int periods = 0;
  std::vector<SystemSwitchingPoint> points{};
  std::string detail{};  // where it came from
  std::string why{};     // why there is none
};
SystemSeed seed_by_simulation(const LinearSystem& s, const SystemState& initial, const std::vector<JointDomain>& word,
                              int periods, const SimulateOptions& options = {});

}  // namespace stickslip
