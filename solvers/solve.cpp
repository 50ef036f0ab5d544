#include "stickslip/solve.hpp"
#include "stickslip/sliding.hpp"

#include <sstream>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/number_text.hpp"

namespace stickslip {

bool SolveOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    std::ostringstream os;
    os << "solve: the tolerance " << tolerance << " must be in [1e-14, 1)";
    return fail(os.str());
  }
  if (tolerance < 1e-14) {  // continuation.hpp's kResidualToleranceFloor
    std::ostringstream os;
    os << "solve: the tolerance " << tolerance << " is below 1e-14, the floor of a scaled residual in double precision";
    return fail(os.str());
  }
  std::string w;
  if (!newton.is_valid(&w)) return fail("solve: " + w);
  if (!ceres.is_valid(&w)) return fail("solve: " + w);
  if (guess && !(std::isfinite((*guess)[0]) && std::isfinite((*guess)[1])))
    return fail("solve: the guess (x, phase) must be finite");
  if (unknowns && !unknowns->allFinite()) return fail("solve: the full guess must be finite");
  if (!(simulate_periods > 0.0 && simulate_periods <= 1e6)) return fail("solve: simulate periods must be in (0, 1e6]");
  if (search_evaluations < 10 || search_evaluations > 10000000) return fail("solve: search evaluations must be in [10, 1e7]");
  if (search_candidates < 1 || search_candidates > 1000) return fail("solve: search candidates must be in [1, 1000]");
  return true;
}

namespace {

// Structures longer than this many maps are solved with the sparse Jacobian: the dense one of
// (21)^2048 takes 0.5 GB and its LU some 1e11 operations.
constexpr std::size_t kDenseMaps = 64;
// Above this rtol the numeric flow's error moves small admissibility margins through zero: orbits
// are found inadmissible that are not (docs/numerics.md, the continuation trade's table).
constexpr double kLooseRtol = 1e-6;

// The residual and the Jacobian as a sparse matrix: each map's 2x4 block, on its own point and
// the next (the last map's next point is the first, shifted by 2πN).

}  // namespace

SolverSummary converge(const EquationSystem& sys, Eigen::VectorXd& u, const SolveOptions& o) {
  if (o.solver == SolverKind::ceres) return ceres_solve(sys, u, o.ceres, o.tolerance);
  NewtonOptions no = o.newton;
  no.tolerance = o.tolerance;
  // Keep every duration positive (fraction to the boundary): the zero-length return is excluded.
  const std::size_t n = sys.maps();
  const StepLimit limit = [n, &sys](const Eigen::VectorXd& z, const Eigen::VectorXd& dz) {
    double alpha = 1.0;
    for (std::size_t k = 0; k < n; ++k) {
      // The last map ends at point 0 advanced by 2πN, or by the unknown Θ (autonomous).
      const double ph0 = z[2 * k + 1], ph1 = k + 1 < n ? z[2 * k + 3] : sys.closing_phase(z);
      const double d0 = dz[2 * k + 1];
      const double d1 = k + 1 < n ? dz[2 * k + 3] : dz[1] + (sys.autonomous() ? dz[static_cast<Eigen::Index>(2 * n)] : 0.0);
      const double len = ph1 - ph0, dlen = d1 - d0;
      if (len > 0.0 && dlen < 0.0) alpha = std::min(alpha, 0.9 * len / -dlen);
    }
    return alpha;
  };
  if (n > kDenseMaps) {
    const SparseResidualFunction F = [&](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::SparseMatrix<double>* J) {
      if (J) sys.sparse_jacobian(z, r, *J);
      else sys.residual(z, r);
    };
    return newton_solve_sparse(F, u, no, limit);
  }
  const ResidualFunction F = [&](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    if (J) sys.jacobian(z, r, *J);
    else sys.residual(z, r);
  };
  return newton_solve(F, u, no, limit);
}

namespace {

// The first map of zero length at u, described; "" when every map has a length.
std::string zero_length_map(const EquationSystem& sys, const Eigen::VectorXd& u) {
  const double period = 2.0 * M_PI * sys.structure().periods();
  for (std::size_t k = 0; k < sys.maps(); ++k) {
    const double len = sys.phase_length(u, k);
    if (std::abs(len) > kDegenerateLength * period) continue;
    std::ostringstream os;
    os.precision(3);
    const int m = sys.structure().map(k);
    os << "map " << k + 1 << " (P" << m << ") has zero length (" << len << " in phase): the orbit lies on a bifurcation boundary, where "
       << (m == 0 ? "a stick vanishes or a flight grazes y = V" : "a flight vanishes") << ", and the equations of "
       << sys.structure().str() << " are singular";
    return os.str();
  }
  return "";
}

// An unforced flight in an undamped domain whose friction does not depend on the slip moves on a
// centre's closed orbit (the flow conserves energy); leaving the stick tangentially (static limit
// = kinetic), it comes back to its start after one full turn. The stick has no length in exact
// arithmetic: the orbit is the grazing member of the centre's one-parameter family of cycles,
// neutral, and the equations' root is only as isolated as rounding makes it. "" otherwise.
std::string centre_flight(const Structure& s, const Parameters& p) {
  if (p.A0 != 0.0) return "";
  const std::size_t n = s.size();
  for (std::size_t k = 0; k < n; ++k) {
    const int a = s.map(k);
    if (a == 0 || s.map((k + n - 1) % n) != 0) continue;
    const DomainModel<double> m = p.domain_model(a);
    if (m.d != 0.0 || !(m.law == SlipLaw::coulomb || m.s == m.b) || !m.tangent_after_stick()) continue;
    return "map " + std::to_string(k + 1) + " (P" + std::to_string(a) + ") flies in domain " + std::to_string(a) +
           ", undamped (d" + std::to_string(a) + " = 0) with friction independent of the slip and leaving the stick tangentially: "
           "a centre's closed orbit, back at its start after one turn, so the stick before it has no length and the orbit is the "
           "grazing member of a one-parameter family of cycles (neutral)";
  }
  return "";
}

}  // namespace

Orbit describe_orbit(const EquationSystem& sys, const Eigen::VectorXd& u) {
  Orbit o;
  o.structure = sys.structure();
  o.params = sys.parameters();
  o.unknowns = u;
  o.residual = sys.residual_norm(u);
  o.period = sys.period(u);
  for (std::size_t k = 0; k < sys.maps(); ++k) {
    const Eigen::Vector2d pt = sys.point(u, k);
    const BoundaryForces f = boundary_forces(o.params, pt[0], pt[1]);
    o.points.push_back(OrbitPoint{sys.structure().map(k), pt[0], pt[1], sys.phase_length(u, k), f.F1, f.F2});
  }
  o.admissibility = check_admissibility(sys, u);
  o.stability = stability(sys, u);
  o.status = o.admissibility.ok ? OrbitStatus::admissible : OrbitStatus::inadmissible;
  o.reason = o.admissibility.reason();
  if (!o.admissibility.ok && (o.params.numeric(1) || o.params.numeric(2)) && o.params.flow.rtol > kLooseRtol)
    o.reason += "; rtol too loose: the numeric flow's rtol " + number_text(o.params.flow.rtol) + " is above " + number_text(kLooseRtol) +
                ", where its error moves small margins through zero (docs/numerics.md); the orbit may be admissible at --rtol 1e-10";
  o.degeneracy = zero_length_map(sys, u);
  if (const std::string c = centre_flight(sys.structure(), o.params); !c.empty()) {
    o.neutral = true;
    o.stability.stable = false;
    if (o.degeneracy.empty()) o.degeneracy = c;
  }
  o.degenerate = !o.degeneracy.empty();
  return o;
}

namespace {

// One solve: the seeds tried in turn (the guess, the simulation, the search), the best root kept,
// and the notes of what each seed gave.
class SeedTrials {
 public:
  SeedTrials(const EquationSystem& sys, const SolveOptions& options) : sys_(sys), options_(options) {
    best_.structure = sys.structure();
    best_.params = sys.parameters();
  }

  // The full guess or the guessed first point; true when it gave an admissible root.
  bool from_guess() {
    const Structure& s = sys_.structure();
    if (options_.unknowns) {
      if (options_.unknowns->size() != static_cast<Eigen::Index>(sys_.size()))
        throw InputError("solve: the full guess has " + std::to_string(options_.unknowns->size()) + " values; " +
                         s.str() + " needs " + std::to_string(sys_.size()));
      return attempt(Seed{SeedKind::guess, *options_.unknowns, "the full guess", 0.0});
    }
    if (!options_.guess) return false;
    std::string why;
    if (auto seed = seed_from_point(sys_, (*options_.guess)[0], (*options_.guess)[1], &why)) return attempt(*seed);
    note_why("the guess cannot be shot along " + s.str() + ": " + why);
    return false;
  }
  bool from_simulation() {
    if (!options_.use_simulation || stop_now("simulating from rest")) return false;
    std::string seen;
    if (auto seed = seed_from_simulation(sys_, options_.simulate_periods, &seen, options_.progress)) return attempt(*seed);
    note_why("the simulation from rest " + seen);
    simulated_elsewhere_ = true;
    return false;
  }
  bool from_search() {
    if (!options_.use_search || stop_now("searching")) return false;
    for (Seed& seed : seeds_from_search(sys_, options_.search_evaluations, options_.search_candidates, options_.progress)) {
      if (stop_now("converging the search's candidates")) break;
      if (attempt(std::move(seed))) return true;
    }
    return false;
  }

  // The best orbit found, with the reason when there is none and the distinct notes.
  Orbit result() {
    if (stopped_) best_.end = SolveEnd::stopped;
    if (!have_root_) {
      best_.status = OrbitStatus::not_converged;
      best_.reason = "no root of " + sys_.structure().str() + " found";
      if (stopped_) best_.reason += " before the solve was stopped";
      for (const std::string& n : explained_) best_.reason += "; " + n;
      best_.reason += stalled_note();
      best_.simulated_elsewhere = simulated_elsewhere_;
      if (best_.degenerate) best_.reason += "; " + best_.degeneracy;
    }
    // The distinct outcomes of the seeds tried, for the record.
    for (const std::string& n : notes_)
      if (std::find(best_.attempts.begin(), best_.attempts.end(), n) == best_.attempts.end()) best_.attempts.push_back(n);
    return best_;
  }

 private:
  // Newton (or Ceres) from the seed; true when it converged to an admissible root.
  bool attempt(Seed seed) {
    Eigen::VectorXd u = seed.unknowns;
    const SolverSummary sum = converge(sys_, u, options_);
    if (!sum.converged()) {
      if (sum.stop == SolverStop::no_descent) stalled_ = std::min(stalled_, sum.residual);
      if (!have_root_) keep_failure(seed, sum, u);
      notes_.push_back(seed_kind_name(seed.kind) + " seed: " + sum.brief_report());
      return false;
    }
    Orbit o = describe_orbit(sys_, u);
    o.solver = sum;
    o.seed = seed.kind;
    o.seed_detail = seed.detail;
    if (o.ok() || !have_root_) {
      best_ = o;
      have_root_ = true;
    }
    if (!o.ok()) notes_.push_back(seed_kind_name(seed.kind) + " seed: converged to an inadmissible root: " + o.reason);
    return o.ok();
  }
  void keep_failure(const Seed& seed, const SolverSummary& sum, const Eigen::VectorXd& u) {
    best_.solver = sum;
    best_.seed = seed.kind;
    best_.seed_detail = seed.detail;
    // Stuck on a singular Jacobian where a map has no length: a degenerate orbit, not a failure to find one.
    if (sum.stop == SolverStop::singular_jacobian && !best_.degenerate) {
      best_.degeneracy = zero_length_map(sys_, u);
      best_.degenerate = !best_.degeneracy.empty();
      if (best_.degenerate) best_.degeneracy = "the " + seed_kind_name(seed.kind) + " seed's " + best_.degeneracy;
    }
  }
  // A note that says why no seed could be had (the guess cannot be shot, the simulation shows
  // something else): it joins the reason when no root is found.
  void note_why(const std::string& n) {
    notes_.push_back(n);
    explained_.push_back(n);
  }
  // A seed that stalled close to a root on a numeric flow: the flow's error is the residual's
  // floor there (near a steep slip law), which the tolerance asked for is below.
  std::string stalled_note() const {
    const Parameters& p = sys_.parameters();
    if (!(p.numeric(1) || p.numeric(2)) || !(stalled_ < 1e-6)) return "";
    return "; the residual stalled at " + number_text(stalled_, 2) + ", above the tolerance " + number_text(options_.tolerance, 2) +
           ": the numeric flow's error (rtol " + number_text(p.flow.rtol, 2) +
           ") is its floor here; a looser --tol (such as " + number_text(std::min(0.1, 10.0 * stalled_), 1) + ") accepts that root";
  }
  bool stop_now(const char* news) { return stopped_ || (stopped_ = stop_requested(options_.progress, NAN, news)); }

  const EquationSystem& sys_;
  const SolveOptions& options_;
  Orbit best_;
  bool have_root_ = false, stopped_ = false, simulated_elsewhere_ = false;
  double stalled_ = INFINITY;  // the smallest residual a seed's solver stalled at
  std::vector<std::string> notes_, explained_;
};

}  // namespace

Orbit solve(const Structure& s, const Parameters& p, const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InputError(why);
  if (auto nothing = nothing_self_excites(p)) throw InputError(*nothing);
  const EquationSystem sys(s, p);
  SeedTrials trials(sys, options);
  // A full guess is the only seed tried; otherwise each next seed only if the last gave nothing.
  if (!trials.from_guess() && !options.unknowns && !trials.from_simulation()) trials.from_search();
  Orbit best = trials.result();
  best.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace stickslip
