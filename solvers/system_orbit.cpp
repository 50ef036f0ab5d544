#include "stickslip/system_orbit.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/linear_flow.hpp"
#include "stickslip/number_text.hpp"

namespace stickslip {

std::vector<int> switching_contacts(const LinearSystem& s, const std::vector<JointDomain>& word) {
  const int nc = static_cast<int>(s.contacts.size()), M = static_cast<int>(word.size());
  std::vector<int> out;
  for (int j = 0; j < M; ++j) {
    const JointDomain &prev = word[(j + M - 1) % M], &cur = word[j];
    if (static_cast<int>(cur.size()) != nc)
      throw InputError("solve: letter " + joint_domain_text(cur) + " has " + std::to_string(cur.size()) + " digits, the system has " +
                       std::to_string(nc) + " contacts");
    std::vector<int> changed;
    for (int i = 0; i < nc; ++i)
      if (prev[i] != cur[i]) changed.push_back(i);
    if (changed.size() != 1)
      throw InputError("solve: the letters " + joint_domain_text(prev) + " then " + joint_domain_text(cur) + " differ in " +
                       std::to_string(changed.size()) + " contacts; consecutive letters (also the last then the first) must differ in exactly one (simultaneous switches are not solved)");
    out.push_back(changed[0]);
  }
  return out;
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

SystemOrbitEquations::SystemOrbitEquations(const LinearSystem& s, const std::vector<JointDomain>& word, int periods)
    : s_(s), word_(word), N_(periods), n_(s.dofs()), M_(static_cast<int>(word.size())) {
  const int nc = static_cast<int>(s.contacts.size());
  switching_ = switching_contacts(s, word);
  for (int j = 0; j < M_; ++j) {
    std::vector<char> pinned(n_, 0);
    for (int i = 0; i < nc; ++i)
      if (word[j][i] == 0 || i == switching_[j]) pinned[s.contacts[i].dof] = 1;
    std::vector<int> fr;
    for (int k = 0; k < n_; ++k)
      if (!pinned[k]) fr.push_back(k);
    offset_.push_back(size_);
    size_ += n_ + static_cast<int>(fr.size()) + 1;
    free_.push_back(std::move(fr));
  }
}

const LinearDomainFlow& SystemOrbitEquations::flow(const JointDomain& d) const {
  int code = 0;
  for (int l : d) code = 3 * code + l;
  auto& slot = cache_[code];
  if (!slot) slot = std::make_unique<LinearDomainFlow>(s_, d);
  return *slot;
}

std::pair<const LinearFunctional*, double> SystemOrbitEquations::end_event(int j) const {
  const int next = (j + 1) % M_, c = switching_[next];
  const LinearDomainFlow& f = flow(j);
  if (word_[j][c] != 0) return {&f.relative_velocity(c), 0.0};
  const int toward = word_[next][c];
  const double si = s_.contacts[c].s;
  return {&f.stick_force(c, toward), toward == 1 ? -si : si};
}

SystemSwitchingPoint SystemOrbitEquations::point(const Eigen::VectorXd& z, int j) const {
  SystemSwitchingPoint p;
  p.domain = word_[j];
  p.contact = switching_[j];
  const int o = offset_[j];
  p.x = z.segment(o, n_);
  p.v = Eigen::VectorXd::Zero(n_);
  for (std::size_t i = 0; i < s_.contacts.size(); ++i)
    if (word_[j][i] == 0 || static_cast<int>(i) == switching_[j]) p.v[s_.contacts[i].dof] = s_.contacts[i].V;
  for (std::size_t a = 0; a < free_[j].size(); ++a) p.v[free_[j][a]] = z[o + n_ + static_cast<int>(a)];
  p.phase = z[o + n_ + static_cast<int>(free_[j].size())];
  return p;
}

Eigen::VectorXd SystemOrbitEquations::unknowns(const std::vector<SystemSwitchingPoint>& pts) const {
  Eigen::VectorXd z(size_);
  for (int j = 0; j < M_; ++j) {
    const int o = offset_[j];
    z.segment(o, n_) = pts[j].x;
    for (std::size_t a = 0; a < free_[j].size(); ++a) z[o + n_ + static_cast<int>(a)] = pts[j].v[free_[j][a]];
    z[o + n_ + static_cast<int>(free_[j].size())] = pts[j].phase;
  }
  return z;
}

double SystemOrbitEquations::end_phase(const Eigen::VectorXd& z, int j) const {
  const int next = (j + 1) % M_;
  return z[phase_index(next)] + (next == 0 ? kTwoPi * N_ : 0.0);
}

bool SystemOrbitEquations::is_phase(int i) const {
  for (int j = 0; j < M_; ++j)
    if (i == phase_index(j)) return true;
  return false;
}

void SystemOrbitEquations::evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J, Eigen::VectorXd* size) const {
  F.setZero(size_);
  if (size) size->setZero(size_);
  if (J) J->setZero(size_, size_);
  Eigen::VectorXd u0, ue, dT;
  Eigen::MatrixXd E;  // one for all segments: no allocation per segment
  for (int j = 0; j < M_; ++j) {
    const int next = (j + 1) % M_;
    const LinearDomainFlow& f = flow(j);
    const SystemSwitchingPoint p = point(z, j), q = point(z, next);
    const double T = (end_phase(z, j) - p.phase) / s_.omega;
    f.augment(p.x, p.v, p.phase, u0);
    f.flight(u0, T, ue, E, dT);
    const auto [g, off] = end_event(j);
    // Rows of segment j: point j + 1's x, its free v, the switching condition.
    const int r0 = offset_[next], nf = static_cast<int>(free_[next].size());
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n_ + nf + 1, f.size());
    P.leftCols(n_).topRows(n_).setIdentity();
    for (int a = 0; a < nf; ++a) P(n_ + a, n_ + free_[next][a]) = 1.0;
    P.row(n_ + nf) = g->c;
    Eigen::VectorXd r = P * ue;
    r.head(n_) -= q.x;
    for (int a = 0; a < nf; ++a) r[n_ + a] -= q.v[free_[next][a]];
    r[n_ + nf] += off;
    F.segment(r0, n_ + nf + 1) = r;
    if (size) {
      Eigen::VectorXd qv(n_ + nf + 1);
      qv.head(n_) = q.x.cwiseAbs();
      for (int a = 0; a < nf; ++a) qv[n_ + a] = std::abs(q.v[free_[next][a]]);
      qv[n_ + nf] = std::abs(off);
      size->segment(r0, n_ + nf + 1) = P.cwiseAbs() * (E.cwiseAbs() * u0.cwiseAbs()) + qv;
    }
    if (!J) continue;
    dT /= s_.omega;  // ∂u(T)/∂phase_end
    Eigen::VectorXd du0 = Eigen::VectorXd::Zero(f.size());
    du0[2 * n_ + 1] = -std::sin(p.phase);
    du0[2 * n_ + 2] = std::cos(p.phase);
    const int o = offset_[j], nfj = static_cast<int>(free_[j].size());
    J->block(r0, o, n_ + nf + 1, n_) += P * E.leftCols(n_);
    for (int a = 0; a < nfj; ++a) J->col(o + n_ + a).segment(r0, n_ + nf + 1) += P * E.col(n_ + free_[j][a]);
    J->col(phase_index(j)).segment(r0, n_ + nf + 1) += P * (E * du0 - dT);
    J->col(phase_index(next)).segment(r0, n_ + nf + 1) += P * dT;
    J->block(r0, r0, n_ + nf, n_ + nf) -= Eigen::MatrixXd::Identity(n_ + nf, n_ + nf);
  }
}

namespace {

using OrbitEquations = SystemOrbitEquations;

// Newton with halving of the step while the residual does not fall.
void newton(const OrbitEquations& eq, Eigen::VectorXd& z, const SystemOrbitOptions& o, SystemOrbit& r) {
  Eigen::VectorXd F, Ft, size;
  Eigen::MatrixXd J;
  eq.evaluate(z, F, &J, &size);
  // Each equation relative to the size of its own terms (a displacement's, a velocity's, a
  // force's): 1 + |unknown| would be absolute for a system of small quantities and would pair a
  // switching condition with a phase.
  auto scaled = [&](const Eigen::VectorXd& v) { return (v.array().abs() / size.array().max(1e-300)).maxCoeff(); };
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    if (!F.allFinite()) break;
    const bool polish = scaled(F) <= o.tolerance;  // met: one more step, kept where it lowers |F|
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    if (!lu.isInvertible()) {
      r.converged = polish;
      if (polish) break;
      r.reason = "the Jacobian of the equations is singular at iteration " + std::to_string(r.iterations);
      break;
    }
    const Eigen::VectorXd dz = lu.solve(F);
    double lambda = 1.0;
    Eigen::VectorXd zt;
    for (int k = 0; k < (polish ? 1 : 30); ++k, lambda *= 0.5) {
      zt = z - lambda * dz;
      eq.evaluate(zt, Ft, nullptr);
      if (Ft.allFinite() && Ft.norm() < F.norm()) break;
    }
    if (polish) {
      r.converged = true;
      if (Ft.allFinite() && Ft.norm() < F.norm()) z = zt, F = Ft, ++r.iterations;
      break;
    }
    if (!Ft.allFinite() || !(Ft.norm() < F.norm())) {
      // No step lowers |F| (a rounding floor above the tolerance): not converged, say so.
      r.reason = "Newton stalled at a scaled residual " + number_text(scaled(F), 3) + " above the tolerance " +
                 number_text(o.tolerance, 3) + " (no step lowers it; iteration " + std::to_string(r.iterations) + ")";
      break;
    }
    z = zt;
    eq.evaluate(z, F, &J, &size);
  }
  r.residual = F.allFinite() ? F.cwiseAbs().maxCoeff() : INFINITY;
  if (!r.converged && r.reason.empty())
    r.reason = "Newton did not converge in " + std::to_string(r.iterations) + " iterations (scaled residual " + number_text(scaled(F), 3) + ")";
}

// The monodromy of (x, v): Sal_{M-1} Φ_{M-1} ⋯ Sal_0 Φ_0 with Φ_j the (x, v) block of e^{S_j T_j}
// (the held velocities projected out: they are no state while stuck) and the saltation
// Sal = I + (f⁺ − f⁻) ∇hᵀ / ḣ at each switching (a stick's makes the held velocity's row zero).
// The arrival rates σ ḣ / |terms of ḣ| go to r.arrival_rates (σ: positive when transversal); at
// one within kTransversal the saltation is not formed (it would divide by ~0): r.transversal is
// false and r.reason names the switching.
void monodromy(const LinearSystem& s, const OrbitEquations& eq, const Eigen::VectorXd& z, SystemOrbit& r) {
  const int n = s.dofs(), m = 2 * n;
  Eigen::MatrixXd Mo = Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd u0, ue, up;
  r.arrival_rates.clear();
  for (int j = 0; j < eq.segments(); ++j) {
    const int next = (j + 1) % eq.segments();
    const LinearDomainFlow& f = eq.flow(j);
    const SystemSwitchingPoint p = eq.point(z, j);
    const double T = (eq.end_phase(z, j) - p.phase) / s.omega;
    f.augment(p.x, p.v, p.phase, u0);
    const Eigen::MatrixXd E = f.exponential(T);
    ue = E * u0;
    const LinearFunctional& h = *eq.end_event(j).first;
    // The condition falls to 0 from inside: w from domain 1, −w from 2, s − F₁ and F₂ + s.
    const int c = eq.switching(next), letter = p.domain[c];
    const double sigma = letter == 1 ? -1.0 : letter == 2 ? 1.0 : eq.word()[next][c] == 1 ? 1.0 : -1.0;
    const double scale = h.c1.cwiseAbs().dot(ue.cwiseAbs());
    const double rate = scale > 0.0 ? sigma * h.rate(ue) / scale : 0.0;
    r.arrival_rates.push_back(rate);
    if (!(std::abs(rate) > kTransversal) && r.transversal) {
      r.transversal = false;
      r.reason = "non-transversal: segment " + std::to_string(j + 1) + " (" + joint_domain_text(p.domain) + ") ends with contact " +
                 std::to_string(c + 1) + (letter == 0 ? "'s stick force reaching its limit" : " reaching its belt's speed") +
                 " at a rate " + number_text(rate, 3) + " of its terms' size (within " + number_text(kTransversal, 1) +
                 "): no saltation, no multipliers";
    }
    if (!r.transversal) continue;
    Eigen::MatrixXd Phi = E.topLeftCorner(m, m);
    for (std::size_t i = 0; i < s.contacts.size(); ++i)
      if (p.domain[i] == 0) Phi.col(n + s.contacts[i].dof).setZero();
    const LinearDomainFlow& g = eq.flow(next);
    g.augment(f.x(ue), f.v(ue), eq.end_phase(z, j), up);
    const Eigen::VectorXd fm = (f.generator() * ue).head(m), fp = (g.generator() * up).head(m);
    const Eigen::MatrixXd Sal = Eigen::MatrixXd::Identity(m, m) + (fp - fm) * h.c.head(m) / h.rate(ue);
    Mo = Sal * Phi * Mo;
  }
  if (r.transversal) r.monodromy = Mo;
}

// The event functions of a joint domain, positive inside it (as the simulator's): σ w of each
// slipping contact, s − F₁ and F₂ + s of each stuck one; with their names.
struct DomainEvent {
  LinearFunctional g;
  double offset;
  std::string name;
};
std::vector<DomainEvent> domain_events(const LinearSystem& s, const LinearDomainFlow& f) {
  std::vector<DomainEvent> out;
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    const std::string c = "contact " + std::to_string(i + 1);
    const double si = s.contacts[i].s;
    auto neg = [](LinearFunctional g) {
      g.c = -g.c;
      g.c1 = -g.c1;
      g.c2 = -g.c2;
      return g;
    };
    if (f.domain()[i] == 1) out.push_back({f.relative_velocity(i), 0.0, c + "'s w > 0"});
    else if (f.domain()[i] == 2) out.push_back({neg(f.relative_velocity(i)), 0.0, c + "'s w < 0"});
    else {
      out.push_back({neg(f.stick_force(i, 1)), si, c + "'s stick force below +s"});
      out.push_back({f.stick_force(i, 2), si, c + "'s stick force above -s"});
    }
  }
  return out;
}

void add(SystemOrbit& r, int seg, std::string cond, std::string detail, double margin, double tol) {
  r.checks.push_back({seg, std::move(cond), std::move(detail), margin, margin >= -tol});
}

// Each segment stays in its domain: every event function positive inside (0, T), on the closed
// form at steps of the flow's step length and at each interior minimum (Brent), as the simulator
// locates events; and the switching rules at each point (the one-mass force criteria).
// Each margin's tolerance is kAdmissible of its own quantity's size, the sum of the magnitudes of
// its terms (a velocity's for w, a force's for a stick force, with s), at the segment's ends:
// one absolute number would be loose for a system of small forces and tight for large ones.
constexpr double kAdmissible = 1e-9;

double terms(const LinearFunctional& g, const Eigen::VectorXd& u) { return g.c.cwiseAbs().dot(u.cwiseAbs()); }

void admissibility(const LinearSystem& s, const OrbitEquations& eq, const Eigen::VectorXd& z, SystemOrbit& r) {
  Eigen::VectorXd u0, ue, tmp;
  for (int j = 0; j < eq.segments(); ++j) {
    const LinearDomainFlow& f = eq.flow(j);
    const SystemSwitchingPoint p = eq.point(z, j);
    const double T = (eq.end_phase(z, j) - p.phase) / s.omega;
    add(r, j, "duration", "segment " + joint_domain_text(p.domain) + " lasts " + number_text(T * s.omega, 6) + " in phase", T, 0.0);
    if (!(T > 0.0)) continue;
    f.augment(p.x, p.v, p.phase, u0);
    f.advance(u0, T, ue);
    // At the ends (by 1e-7 of the segment, where a switching's own zero lies) only the sign
    // counts; the margin is the least value at the interior steps and minima. The states at the
    // steps come from one exponential of the step, shared by every event function.
    const double edge = 1e-7 * T, h = f.step_length();
    const int steps = std::max(2, static_cast<int>(std::ceil(T / h)));
    const double dt = (T - 2 * edge) / steps;
    std::vector<Eigen::VectorXd> us(steps + 1);
    f.advance(u0, edge, us[0]);
    const Eigen::MatrixXd Ed = f.exponential(dt);
    for (int k = 1; k <= steps; ++k) us[k].noalias() = Ed * us[k - 1];
    for (const DomainEvent& e : domain_events(s, f)) {
      const double tol = kAdmissible * (std::max(terms(e.g, u0), terms(e.g, ue)) + std::abs(e.offset));
      auto G = [&](double t) {
        f.advance(u0, t, tmp);
        return e.g.value(tmp) + e.offset;
      };
      const double g0 = e.g.value(us[0]) + e.offset, gT = e.g.value(us[steps]) + e.offset;
      double worst = INFINITY, at = 0.0;
      for (int k = 1; k <= steps; ++k) {
        const double ta = edge + dt * (k - 1), tb = edge + dt * k;
        if (k < steps) {
          if (const double gb = e.g.value(us[k]) + e.offset; gb < worst) worst = gb, at = tb;
        }
        if (e.g.rate(us[k - 1]) < 0.0 && e.g.rate(us[k]) > 0.0) {
          const auto mn = boost::math::tools::brent_find_minima(G, ta, tb, 40);
          if (mn.second < worst) worst = mn.second, at = mn.first;
        }
      }
      if (g0 < std::min(-tol, worst)) worst = g0, at = edge;
      if (gT < std::min(-tol, worst)) worst = gT, at = T - edge;
      add(r, j, "stays in its domain",
          "segment " + joint_domain_text(p.domain) + ": " + e.name + " (least " + number_text(worst, 4) + " at phase " +
              number_text(std::fmod(p.phase + s.omega * at, kTwoPi), 6) + ")",
          worst, tol);
    }
    // The switching rule at point j: contact c from prev's letter to this one's.
    const int c = eq.switching(j), M = eq.segments();
    const int from = eq.flow((j + M - 1) % M).domain()[c], to = p.domain[c];
    if (from == 0) continue;  // a stick's end: its force reached ±s (an equation), the slip checked above
    JointDomain held = p.domain;
    held[c] = 0;
    const LinearDomainFlow& hf = eq.flow(held);
    hf.augment(p.x, p.v, p.phase, tmp);
    const double F1 = hf.stick_force(c, 1).value(tmp), F2 = hf.stick_force(c, 2).value(tmp), si = s.contacts[c].s;
    const std::string at_point = "contact " + std::to_string(c + 1) + " at point " + std::to_string(j + 1);
    const double ftol = kAdmissible * (std::max(terms(hf.stick_force(c, 1), tmp), terms(hf.stick_force(c, 2), tmp)) + si);
    if (to != 0) {
      const double margin = from == 1 ? -si - F2 : F1 - si;
      add(r, j, "crossing force", at_point + " crosses: holding it needs " + number_text(from == 1 ? F2 : F1, 6) + ", beyond " +
          (from == 1 ? "-s" : "+s") + " = " + number_text(from == 1 ? -si : si, 6), margin, ftol);
    } else {
      add(r, j, "stick force", at_point + " sticks: holding it needs F1 = " + number_text(F1, 6) + " ≤ s = " + number_text(si, 6), si - F1, ftol);
      add(r, j, "stick force", at_point + " sticks: holding it needs F2 = " + number_text(F2, 6) + " ≥ -s = " + number_text(-si, 6), F2 + si, ftol);
    }
  }
}

}  // namespace

const SystemOrbitCheck* SystemOrbit::first_failure() const {
  for (const SystemOrbitCheck& c : checks)
    if (!c.ok) return &c;
  return nullptr;
}

const SystemOrbitCheck* SystemOrbit::tightest() const {
  const SystemOrbitCheck* t = nullptr;
  for (const SystemOrbitCheck& c : checks)
    if (c.condition != "duration" && (!t || c.margin < t->margin)) t = &c;
  return t;
}

namespace {

// The orbit's points, stability and admissibility at z (a root).
void describe(const OrbitEquations& eq, const Eigen::VectorXd& z, SystemOrbit& r) {
  const LinearSystem& s = eq.system();
  r.points.clear();
  for (int j = 0; j < eq.segments(); ++j) {
    r.points.push_back(eq.point(z, j));
    r.points.back().duration = eq.end_phase(z, j) - r.points.back().phase;
  }
  monodromy(s, eq, z, r);
  if (r.transversal) {
    const Eigen::VectorXcd ev = r.monodromy.eigenvalues();
    r.eigenvalues.assign(ev.data(), ev.data() + ev.size());
    std::stable_sort(r.eigenvalues.begin(), r.eigenvalues.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    r.spectral_radius = r.eigenvalues.empty() ? 0.0 : std::abs(r.eigenvalues.front());
    r.stable = r.spectral_radius < 1.0;
  }
  admissibility(s, eq, z, r);
  const SystemOrbitCheck* bad = r.first_failure();
  r.admissible = !bad;
  if (bad)
    r.reason = "not admissible: " + bad->condition + " at segment " + std::to_string(bad->segment + 1) + ": " + bad->detail +
               (r.transversal ? "" : "; " + r.reason);
}

}  // namespace

SystemOrbit system_orbit_at(const SystemOrbitEquations& eq, const Eigen::VectorXd& z) {
  SystemOrbit r;
  r.word = eq.word();
  r.periods = eq.periods();
  r.converged = true;
  describe(eq, z, r);
  return r;
}

SystemOrbit solve_system_orbit(const LinearSystem& s, const std::vector<JointDomain>& word, int periods,
                               const std::vector<SystemSwitchingPoint>& seed, const SystemOrbitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  s.validate();
  if (s.forcing.isZero()) throw InputError("solve: the system is unforced (forcing = 0); solve takes forced systems of several masses yet");
  if (word.empty()) throw InputError("solve: the word is empty");
  if (periods < 1) throw InputError("solve: N = " + std::to_string(periods) + " must be at least 1");
  if (seed.size() != word.size())
    throw InputError("solve: the seed has " + std::to_string(seed.size()) + " points, the word " + std::to_string(word.size()) + " letters");
  SystemOrbit r = solve_system_orbit(OrbitEquations(s, word, periods), seed, options);
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

SystemOrbit solve_system_orbit(const SystemOrbitEquations& eq, const std::vector<SystemSwitchingPoint>& seed,
                               const SystemOrbitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  eq.system().validate();  // a continuation's trial beyond b ≤ s is refused here, as by the other overload
  if (eq.system().forcing.isZero()) throw InputError("solve: the system is unforced (forcing = 0); solve takes forced systems of several masses yet");
  if (seed.size() != eq.word().size())
    throw InputError("solve: the seed has " + std::to_string(seed.size()) + " points, the word " + std::to_string(eq.word().size()) + " letters");
  SystemOrbit r;
  r.word = eq.word();
  r.periods = eq.periods();
  // The forcing is 2π-periodic in phase: the seed's phases (a simulated run's, after many periods)
  // are shifted by whole turns to start in [0, 2π), where cos and sin keep their digits and the
  // residual's scale 1 + |phase| is that of one period.
  std::vector<SystemSwitchingPoint> start = seed;
  const double turns = std::floor(seed.front().phase / kTwoPi) * kTwoPi;
  for (SystemSwitchingPoint& q : start) q.phase -= turns;
  Eigen::VectorXd z = eq.unknowns(start);
  newton(eq, z, options, r);
  if (r.converged) describe(eq, z, r);
  else
    for (int j = 0; j < eq.segments(); ++j) {
      r.points.push_back(eq.point(z, j));
      r.points.back().duration = eq.end_phase(z, j) - r.points.back().phase;
    }
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

SystemSeed seed_by_simulation(const LinearSystem& s, const SystemState& initial, const std::vector<JointDomain>& word,
                              int periods, const SimulateOptions& options) {
  SystemSeed out;
  const SystemSimulation sim = simulate(s, initial, options);
  const SystemSteadyState& st = sim.steady;
  const bool periodic = st.kind == SteadyKind::periodic;
  const std::string seen = periodic ? "the simulated steady state is " + joint_describe(st.maps, st.periods)
                                    : "the simulation settles on no periodic orbit (" + st.reason + ")";
  std::vector<JointDomain> target = word;
  int N = periods;
  if (target.empty()) {
    if (!periodic) {
      out.why = seen;
      return out;
    }
    target = joint_parse(joint_word(st.maps), static_cast<int>(s.contacts.size()));
    N = st.periods;
  }
  out.word = target;
  out.periods = N;
  const std::size_t M = target.size();
  // The steady state first (in the word's rotation), else the last stretch of the run.
  if (periodic && st.periods == N && st.points.size() == M) {
    for (std::size_t off = 0; off < M; ++off) {
      bool same = true;
      for (std::size_t k = 0; k < M && same; ++k) same = st.points[(off + k) % M].domain == target[k];
      if (!same) continue;
      for (std::size_t k = 0; k < M; ++k) out.points.push_back(st.points[(off + k) % M]);
      for (std::size_t k = 1; k < M; ++k)  // unwrap: increasing phases within one orbit
        while (out.points[k].phase < out.points[k - 1].phase) out.points[k].phase += kTwoPi * N;
      out.detail = "the simulated steady state, closure " + number_text(st.closure, 2);
      return out;
    }
  }
  const std::vector<SystemSwitchingPoint>& pts = sim.points;
  for (std::size_t e = pts.size(); e-- > M;) {
    const std::size_t b = e - M;  // window [b, e): its end point e starts the next repeat
    bool same = true;
    for (std::size_t k = 0; k < M && same; ++k) same = pts[b + k].domain == target[k];
    if (!same || pts[e].domain != target[0]) continue;
    const double advance = pts[e].phase - pts[b].phase;
    if (std::abs(advance - kTwoPi * N) > 0.5 * kTwoPi) continue;
    out.points.assign(pts.begin() + static_cast<long>(b), pts.begin() + static_cast<long>(e));
    out.detail = "a stretch of the simulated run at phase " + number_text(pts[b].phase, 6);
    return out;
  }
  out.why = "the simulation from the scene's initial state never follows " + joint_describe(target, N) + "; " + seen;
  return out;
}

}  // namespace stickslip
