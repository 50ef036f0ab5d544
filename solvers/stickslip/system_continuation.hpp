// Pseudo-arclength continuation of an n-DOF orbit (system_orbit.hpp) in one parameter of the
// system (docs/several-masses.md, "Continuation"): the generic ArclengthTracker (arclength.hpp)
// on the switching-point equations with their closed-form Jacobian. Every admissibility
// condition, each segment's duration, each switching's arrival rate and the stability tests are
// watched; the first to change its verdict ends the direction, located by bisection in arclength
// until the bracket in the parameter is within the tolerance.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/events.hpp"
#include "stickslip/system_orbit.hpp"

namespace stickslip {

// A continuable parameter: omega; contact i's V, b or s ("V" or "contact1.V" for contact 1,
// "contact2.V", ...); an entry of a matrix, "mass[2]" (a diagonal entry), "stiffness[1,2]" (both
// symmetric entries, in both domains' matrices), "damping2[1,1]" (domain 2's only), or of the
// forcing, "forcing[1]" (1-based, as in scenes).
struct SystemParameter {
  enum Kind { omega, V, b, s, matrix, forcing } kind = omega;
  int contact = 0;
  std::string which{};  // the matrix: mass, damping, damping1, damping2, stiffness, stiffness1, stiffness2
  int i = 0, j = 0;     // 0-based entry
  std::string name() const;
  double get(const LinearSystem& sys) const;
  void set(LinearSystem& sys, double value) const;
};
// Throws InputError naming the allowed names.
SystemParameter system_parameter(const std::string& name, const LinearSystem& sys, const std::string& command = "continue");

// "name = value" to `digits` significant digits, for messages.
std::string parameter_value_text(const SystemParameter& p, double v, int digits = 12);

// Throws InputError "COMMAND: ..." unless from < to are finite and both ends give valid, forced
// systems (what a sweep or an atlas over the range needs).
void check_forced_range(const std::string& command, const LinearSystem& s, const SystemParameter& p, double from, double to);

// The orbit equations of one word on a system at values of one parameter, the last `keep`
// values' kept with the flows they have made: the corrector evaluates at λ and λ ± h (the
// parameter's central difference), then describes the accepted point at λ again, and each
// flow (an exponential's balancing, functionals, a step map) is made once per value. The
// equations at a value are those a fresh SystemOrbitEquations makes there, bit for bit.
class SystemEquationsCache {
 public:
  SystemEquationsCache(const LinearSystem& s, const SystemParameter& p, const std::vector<JointDomain>& word, int periods,
                       std::size_t keep = 8);
  // The system at the value, or nullopt where the equations mean nothing (Ω ≤ 0; M not positive
  // definite or another invalid matrix). The physical edges b ≥ 0, s ≥ b are no part of it.
  std::optional<LinearSystem> system(double value) const;
  // The equations at the value, null where system() is nullopt.
  std::shared_ptr<const SystemOrbitEquations> at(double value);
  std::size_t builds() const { return builds_; }  // equations made (not found kept)

 private:
  LinearSystem s_;
  SystemParameter p_;
  std::vector<JointDomain> word_;
  int N_;
  std::size_t keep_;
  std::size_t builds_ = 0;
  std::vector<std::pair<double, std::shared_ptr<const SystemOrbitEquations>>> kept_;  // most recent first
};

struct SystemBranchPoint {
  double value = 0.0;
  SystemOrbit orbit{};
};

struct SystemBranchEnd {
  Direction direction = Direction::up;
  std::string event{};   // event_kind_name, "range-end", "min-step", "corrector-failure", "step-limit", "no-start"
  double value = 0.0;
  double bracket = 0.0;  // |Δparameter| of the final bracket
  std::string detail{};
  std::string beyond{};  // "not named (why)"
};

struct SystemContinuationOptions {
  double tolerance = 1e-10;  // events located to |Δparameter| ≤ this
  double corrector_tolerance = 1e-11;
  Direction direction = Direction::both;
  std::optional<double> lower_bound{}, upper_bound{};
  int max_steps = 400;  // per direction
  double initial_step = 0.02, max_step = 0.3;
};

struct SystemBranch {
  std::vector<JointDomain> word{};
  int periods = 1;
  SystemParameter param{};
  std::vector<SystemBranchPoint> points{};  // lower end to upper end (in arclength)
  std::vector<SystemBranchEnd> ends{};
  std::vector<std::pair<double, double>> unstable{};
  int steps = 0, rejected = 0, event_solves = 0;
  double time_ms = 0.0;
  std::string reason{};  // why it was not continued (empty: it was)
  bool ok() const { return reason.empty(); }
};

// Continues the admissible orbit `start` (solved on s) in `param` from its value in s.
SystemBranch continue_system_orbit(const LinearSystem& s, const SystemOrbit& start, const SystemParameter& param,
                                   const SystemContinuationOptions& options = {});

}  // namespace stickslip
