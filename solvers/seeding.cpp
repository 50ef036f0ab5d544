#include "stickslip/seeding.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <numbers>
#include <sstream>

#include "stickslip/force_criteria.hpp"
#include "stickslip/shooting.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A simulation that is converging onto the structure but has not settled is run this long.
constexpr double kLongerSimulation = 20000.0;
// Words up to this long get all the search's evaluations.
constexpr std::size_t kSearchMaps = 512;

// The unknowns of a shot's n points; for an autonomous system followed by Θ, the phase length of
// the shot (its points are rebased by rotate_unknowns).
Eigen::VectorXd unknowns_from_shot(const Shot& shot, std::size_t n, bool autonomous) {
  Eigen::VectorXd u(static_cast<Eigen::Index>(2 * n + (autonomous ? 1 : 0)));
  for (std::size_t k = 0; k < n; ++k) {
    u[2 * k] = shot.x[k];
    u[2 * k + 1] = shot.phase[k];
  }
  if (autonomous) u[static_cast<Eigen::Index>(2 * n)] = shot.phase[n] - shot.phase[0];
  return u;
}
}  // namespace

std::string seed_kind_name(SeedKind k) {
  switch (k) {
    case SeedKind::guess: return "guess";
    case SeedKind::simulation: return "simulation";
    case SeedKind::search: return "search";
  }
  return "?";
}

Eigen::VectorXd rotate_unknowns(const Eigen::VectorXd& u, std::size_t offset, int periods, bool autonomous) {
  const std::size_t n = u.size() / 2;
  // A point past the last one is an earlier one advanced by the period: 2πN, or Θ.
  const double closing = autonomous ? u[static_cast<Eigen::Index>(2 * n)] : kTwoPi * periods;
  Eigen::VectorXd v(u.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = (k + offset) % n;
    v[2 * k] = u[2 * j];
    v[2 * k + 1] = u[2 * j + 1] + (k + offset >= n ? closing : 0.0);
  }
  // Forced: φ_0 reduced to [0, 2π); autonomous: the time origin at point 0 (its pinned φ_0 = 0).
  const double shift = autonomous ? v[1] : kTwoPi * std::floor(v[1] / kTwoPi);
  for (std::size_t k = 0; k < n; ++k) v[2 * k + 1] -= shift;
  if (autonomous) v[static_cast<Eigen::Index>(2 * n)] = closing;
  return v;
}

Eigen::VectorXd unknowns_of(const SteadyState& st, std::size_t offset, bool autonomous) {
  const std::size_t n = st.points.size();
  Eigen::VectorXd u(static_cast<Eigen::Index>(2 * n + (autonomous ? 1 : 0)));
  double closing = 0.0;  // the phase length of one period
  for (std::size_t k = 0; k < n; ++k) {
    u[2 * k] = st.points[k].x;
    u[2 * k + 1] = st.points[k].phase;
    closing += st.points[k].duration;
  }
  if (autonomous) u[static_cast<Eigen::Index>(2 * n)] = closing;
  return rotate_unknowns(u, offset, st.periods, autonomous);
}

std::optional<Seed> seed_from_point(const EquationSystem& sys, double x0, double phase0, std::string* why) {
  const Shooter shoot(sys.structure(), sys.parameters());
  const Shot shot = shoot(x0, phase0);
  if (!shot.complete) {
    if (why) *why = shot.failure;
    return std::nullopt;
  }
  Seed s;
  s.kind = SeedKind::guess;
  s.unknowns = unknowns_from_shot(shot, sys.maps(), sys.autonomous());
  if (sys.autonomous()) s.unknowns = rotate_unknowns(s.unknowns, 0, 1, true);
  s.detail = "the guess shot along the structure";
  return s;
}

namespace {

// The steady state repeated k times (its maps, and its points with phases advanced by 2πN each
// time): the k-th power of an orbit is an orbit of the power of its structure.
SteadyState power(const SteadyState& st, std::size_t k, bool autonomous) {
  double period = 0.0;  // the phase length of one repeat: 2πN, or its durations' sum (autonomous)
  for (const SwitchingPoint& q : st.points) period += q.duration;
  if (!autonomous) period = kTwoPi * st.periods;
  SteadyState out = st;
  out.periods = st.periods * static_cast<int>(k);
  out.maps.clear();
  out.points.clear();
  for (std::size_t j = 0; j < k; ++j)
    for (std::size_t i = 0; i < st.points.size(); ++i) {
      out.maps.push_back(st.maps[i]);
      SwitchingPoint q = st.points[i];
      q.phase += period * static_cast<double>(j);
      out.points.push_back(q);
    }
  return out;
}

// The last maps of a simulation that has not settled, as a seed when they are the structure's
// (its maps in some rotation, over 2πN in phase): the solve's Newton then finishes what the
// simulation's slow convergence (near a fold) had not.
std::optional<Seed> seed_from_tail(const EquationSystem& sys, const std::vector<SwitchingPoint>& pts, double periods,
                                   std::string* seen) {
  const Structure& want = sys.structure();
  const std::size_t n = want.size(), J = pts.size();
  if (sys.autonomous() || J < 2 * n + 1) return std::nullopt;
  SteadyState tail;
  tail.periods = want.periods();
  tail.points.assign(pts.end() - static_cast<long>(n) - 1, pts.end() - 1);  // the last point's map may not have ended
  for (const SwitchingPoint& q : tail.points) tail.maps.push_back(q.map);
  const double span = pts[J - 1].phase - tail.points.front().phase;
  if (std::abs(span - kTwoPi * want.periods()) > 1e-2 * kTwoPi * want.periods()) return std::nullopt;
  if (!(Structure::from_maps(tail.maps, want.periods()) == want)) return std::nullopt;
  for (std::size_t r0 = 0; r0 < n; ++r0) {
    bool match = true;
    for (std::size_t j = 0; j < n && match; ++j) match = tail.maps[(j + r0) % n] == want.maps()[j];
    if (!match) continue;
    Seed s;
    s.kind = SeedKind::simulation;
    s.unknowns = unknowns_of(tail, r0, false);
    std::ostringstream os;
    os << "the last " << n << " maps of a simulation of " << periods << " periods that had not settled";
    s.detail = os.str();
    if (seen) *seen += "; its last maps, taken as a seed";
    return s;
  }
  return std::nullopt;
}

}  // namespace

std::optional<Seed> seed_from_simulation(const EquationSystem& sys, double periods, std::string* seen,
                                         const ProgressObserver& progress) {
  const Parameters& p = sys.parameters();
  SimulateOptions o;
  o.periods = periods;
  o.progress = progress;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  const SteadyState& st = r.steady;
  if (st.kind != SteadyKind::periodic) {
    if (seen) *seen = st.kind == SteadyKind::no_contact ? "never reaches y = V" : "settles on no periodic motion (" + st.reason + ")";
    // Still converging (slowly, near a fold, where a multiplier is near 1): when its last maps
    // are already the structure's, a longer simulation is cheap (20000 periods of 20 took 0.9 s),
    // and else they are the seed.
    if (st.kind != SteadyKind::unsettled) return std::nullopt;
    std::optional<Seed> tail = seed_from_tail(sys, r.points, periods, seen);
    if (tail && periods < kLongerSimulation) {
      std::string longer;
      if (auto s = seed_from_simulation(sys, kLongerSimulation, &longer, progress)) return s;
    }
    return tail;
  }
  const Structure found = Structure::from_maps(st.maps, st.periods);
  if (seen) *seen = "settles on " + found.describe();
  const Structure& want = sys.structure();
  // The structure itself, or a power of it: (21)^400 with N = 400 is 21 with N = 1 taken 400 times.
  const std::size_t k = want.size() % found.size() == 0 ? want.size() / found.size() : 0;
  if (k == 0) return std::nullopt;
  const SteadyState rep = k == 1 ? st : power(st, k, sys.autonomous());
  if (!(Structure::from_maps(rep.maps, want.periods()) == want)) return std::nullopt;
  if (rep.periods != want.periods()) {
    // The word asked for, over another number of periods: a different orbit, which is named.
    if (seen)
      *seen += ": " + want.str() + " with N = " + std::to_string(rep.periods) + ", not N = " + std::to_string(want.periods()) +
               " (solve it with --periods " + std::to_string(rep.periods) + ")";
    return std::nullopt;
  }
  const std::size_t n = want.size();
  for (std::size_t r0 = 0; r0 < n; ++r0) {
    bool match = true;
    for (std::size_t j = 0; j < n && match; ++j) match = rep.maps[(j + r0) % n] == want.maps()[j];
    if (!match) continue;
    Seed s;
    s.kind = SeedKind::simulation;
    s.unknowns = unknowns_of(rep, r0, sys.autonomous());
    std::ostringstream os;
    os << "the simulated steady state after " << periods << " periods (closure " << st.closure << ")";
    if (k > 1) os << ", " << found.describe() << " taken " << k << " times";
    s.detail = os.str();
    return s;
  }
  return std::nullopt;
}

namespace {

// The start of the search's word: where the switching set is two-dimensional, at a stick's start
// if there is one, else at a crossing. (A stick's end is a curve, F_α = 0.)
std::size_t search_offset(const Structure& s) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.map(k) == 0) return k;
  return 0;
}

// The search's two coordinates (t, φ) in [0, 1] x [0, 2π) as a first switching point's x on
// y = V: between the zeros of F1 and F2 for a stick, beyond them for a crossing.
struct StartLine {
  DomainModel<double> model[2];
  int first;   // the first map of the rotated word
  double xr;   // the reach of a crossing's start beyond its force's zero

  double edge(int a, double phase) const { return model[a - 1].static_zero(phase); }
  double operator()(double t, double phase) const {
    const double lo = edge(1, phase), hi = edge(2, phase);  // F1 < 0 for x > lo, F2 > 0 for x < hi
    if (first == 0) return lo + t * (hi - lo);
    if (first == 1) return lo - t * xr;                     // a 2 -> 1 crossing needs F1 > 0
    return hi + t * xr;                                     // a 1 -> 2 crossing needs F2 < 0
  }
};

struct Candidate {
  double mismatch, t, phase;
  Shot shot;
};

// The best `size` shots in distinct basins, best first.
struct CandidatePool {
  std::size_t size;
  std::vector<Candidate> pool;

  void consider(Candidate c) {
    for (Candidate& q : pool) {
      if (std::abs(q.t - c.t) < 0.02 && std::abs(q.phase - c.phase) < 0.02 * kTwoPi) {  // the same basin
        if (c.mismatch < q.mismatch) q = std::move(c);
        return;
      }
    }
    pool.push_back(std::move(c));
    std::sort(pool.begin(), pool.end(), [](const Candidate& a, const Candidate& b) { return a.mismatch < b.mismatch; });
    if (pool.size() > size) pool.pop_back();
  }
};

// NLopt's DIRECT-L over (t, φ) with `evaluations` calls of `objective`.
template <class Objective>
void run_direct_l(Objective& objective, int evaluations) {
  nlopt::opt opt(nlopt::GN_DIRECT_L, 2);
  opt.set_lower_bounds({1e-6, 0.0});
  opt.set_upper_bounds({1.0 - 1e-6, kTwoPi});
  opt.set_maxeval(evaluations);
  opt.set_min_objective(
      [](const std::vector<double>& v, std::vector<double>&, void* data) { return (*static_cast<Objective*>(data))(v); },
      &objective);
  std::vector<double> v = {0.5, std::numbers::pi};
  double best = 0.0;
  try {
    opt.optimize(v, best);
  } catch (const std::exception&) {
    // NLopt reports "roundoff limited", a forced stop and the like as exceptions; the pool holds
    // what was found.
  }
}

// The pool's shots as seeds of the unrotated word.
std::vector<Seed> seeds_of(const std::vector<Candidate>& pool, const EquationSystem& sys, std::size_t offset,
                           int evaluations, int asked) {
  const Structure& s = sys.structure();
  const std::size_t n = s.size();
  std::vector<Seed> out;
  for (const Candidate& c : pool) {
    Seed seed;
    seed.kind = SeedKind::search;
    seed.mismatch = c.mismatch;
    seed.unknowns = rotate_unknowns(unknowns_from_shot(c.shot, n, sys.autonomous()), (n - offset) % n, s.periods(),
                                    sys.autonomous());
    std::ostringstream os;
    os.precision(3);
    os << "NLopt DIRECT-L over the first switching point (" << evaluations << " evaluations";
    if (evaluations < asked) os << " of " << asked << ", fewer for a word of " << n << " maps";
    os << "), mismatch " << c.mismatch;
    seed.detail = os.str();
    out.push_back(std::move(seed));
  }
  return out;
}

}  // namespace

std::vector<Seed> seeds_from_search(const EquationSystem& sys, int evaluations, int candidates,
                                    const ProgressObserver& progress) {
  const Structure& s = sys.structure();
  const Parameters& p = sys.parameters();
  const std::size_t n = s.size();
  // The shots' work is bounded: a word longer than kSearchMaps maps gets proportionally fewer
  // evaluations (a shot along thousands of maps amplifies its start so much that the search's
  // landscape is noise anyway; (21)^2048 took 40 s with all of them).
  const int asked = evaluations;
  if (n > kSearchMaps) evaluations = std::max(100, static_cast<int>(evaluations * double(kSearchMaps) / double(n)));
  const std::size_t offset = search_offset(s);
  const Structure rs = s.rotated(offset);
  const int first = rs.map(0), before = rs.map(n - 1);
  if (first != 0 && before == first) return {};  // a grazing start: no open set to search
  const Shooter shoot(rs, p);
  const double xs = sys.displacement_scale();
  const StartLine start_x{{p.domain_model(1), p.domain_model(2)}, first,
                          2.0 * xs + std::abs(p.V) * kTwoPi * s.periods() / p.omega};
  CandidatePool pool{static_cast<std::size_t>(candidates), {}};
  int done = 0;
  auto last_call = std::chrono::steady_clock::now();
  auto objective = [&](const std::vector<double>& v) {
    // The observer, at most every 50 ms: a shot along a long word takes a while.
    if (progress && ++done % 8 == 0 && std::chrono::steady_clock::now() - last_call > std::chrono::milliseconds(50)) {
      last_call = std::chrono::steady_clock::now();
      if (stop_requested(progress, double(done) / evaluations, "searching for a first switching point")) throw nlopt::forced_stop();
    }
    const double x0 = start_x(v[0], v[1]);
    Shot shot = shoot(x0, v[1]);
    if (!shot.complete) return 10.0 + double(n - shot.failed_map);
    const double dx = (shot.x[n] - x0) / xs;
    // Without forcing the period is free: only the displacement must close.
    const double dphi = sys.autonomous() ? 0.0 : (shot.phase[n] - v[1] - kTwoPi * s.periods()) / kTwoPi;
    const double mismatch = std::hypot(dx, dphi);
    pool.consider(Candidate{mismatch, v[0], v[1], std::move(shot)});
    return mismatch;
  };
  run_direct_l(objective, evaluations);
  return seeds_of(pool.pool, sys, offset, evaluations, asked);
}

}  // namespace stickslip
