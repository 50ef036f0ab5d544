#include "stickslip/basins.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/no_contact.hpp"
#include "stickslip/seeding.hpp"
#include "stickslip/structure.hpp"
#include "stickslip/workers.hpp"

namespace stickslip {

std::string initial_coordinate_name(InitialCoordinate c) {
  switch (c) {
    case InitialCoordinate::x0: return "x0";
    case InitialCoordinate::y0: return "y0";
    case InitialCoordinate::phase0: return "phase0";
  }
  return "?";
}

InitialCoordinate parse_initial_coordinate(const std::string& name) {
  for (InitialCoordinate c : {InitialCoordinate::x0, InitialCoordinate::y0, InitialCoordinate::phase0})
    if (initial_coordinate_name(c) == name) return c;
  throw InputError("basins: unknown initial coordinate \"" + name + "\"; the coordinates are x0, y0, phase0");
}

namespace {

bool axis_valid(const BasinAxis& a, const char* which, std::string* why) {
  const std::string n = std::string(which) + " (" + initial_coordinate_name(a.coordinate) + ")";
  std::ostringstream os;
  os.precision(10);
  if (a.cells < 1 || a.cells > 2000) os << "basins: " << n << " has " << a.cells << " cells; 1 to 2000 are allowed";
  else if (!(std::isfinite(a.from) && std::isfinite(a.to) && a.from < a.to))
    os << "basins: the range of " << n << " [" << a.from << ", " << a.to << "] must be finite with its first end below the second";
  else return true;
  if (why) *why = os.str();
  return false;
}

double& coordinate(State& s, InitialCoordinate c) {
  return c == InitialCoordinate::x0 ? s.x : c == InitialCoordinate::y0 ? s.y : s.phase;
}

// The phase difference reduced to [-π, π].
double phase_gap(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

bool points_agree(const SwitchingPoint& a, const SwitchingPoint& b, double tol) {
  return a.map == b.map && std::abs(a.x - b.x) <= tol * (1.0 + std::abs(a.x)) &&
         std::abs(phase_gap(a.phase, b.phase)) <= tol * 2.0 * std::numbers::pi;
}

std::string structure_of(const SteadyState& s) { return Structure::from_maps(s.maps, s.periods).str(); }

// Whether a steady state is the attractor's: the same kind, and for a periodic one the same
// structure and N with its first switching point on the attractor's orbit (mod 2π).
bool reaches(const SteadyState& s, const Attractor& a, double tol) {
  if (s.kind != a.steady.kind) return false;
  if (s.kind != SteadyKind::periodic) return true;
  if (s.periods != a.steady.periods || s.points.empty() || structure_of(s) != a.structure) return false;
  for (const SwitchingPoint& q : a.steady.points)
    if (points_agree(s.points.front(), q, tol)) return true;
  return false;
}

Attractor new_attractor(const SteadyState& s) {
  Attractor a;
  a.steady = s;
  if (s.kind == SteadyKind::periodic) {
    a.structure = structure_of(s);
    a.name = Structure::from_maps(s.maps, s.periods).describe();
  } else {
    a.name = s.kind == SteadyKind::no_contact ? "NM" : "stuck";
  }
  return a;
}

// NM: the orbit of the domain's flow that never reaches y = V (no_contact.hpp), found and stable.
void confirm_no_contact(Attractor& a, const Parameters& p) {
  NoContactOrbit o;
  try {
    o = solve_no_contact(p);
  } catch (const std::exception& e) {
    a.confirmation = std::string("solve refused NM: ") + e.what();
    return;
  }
  a.confirmed = o.status == NoContactStatus::found && o.stability.stable && !o.neutral;
  std::ostringstream os;
  os.precision(10);
  if (a.confirmed) os << "solved NM: stable, (x, x') = (" << o.start[0] << ", " << o.start[1] << ") at phase 0";
  else if (o.status == NoContactStatus::found && o.neutral) os << "solve's NM orbit is neutral (an undamped domain): a family of orbits, no attractor";
  else if (o.status == NoContactStatus::found) os << "solve's NM orbit is unstable";
  else os << "solve found no NM orbit: " << (o.reason.empty() ? no_contact_status_name(o.status) : o.reason);
  a.confirmation = os.str();
}

// Solves the attractor's structure from its simulated switching points: confirmed when the root
// is admissible, stable and the simulated orbit.
void confirm(Attractor& a, const Parameters& p, double tol) {
  if (a.steady.kind == SteadyKind::no_contact) return confirm_no_contact(a, p);
  if (a.steady.kind != SteadyKind::periodic) {
    a.confirmation = "solve does not apply to a permanent stick (not confirmed)";
    return;
  }
  SolveOptions so;
  so.unknowns = unknowns_of(a.steady);
  so.use_simulation = false;
  so.use_search = false;
  try {
    a.orbit = solve(Structure::from_maps(a.steady.maps, a.steady.periods), p, so);
  } catch (const std::exception& e) {
    a.confirmation = std::string("solve refused it: ") + e.what();
    return;
  }
  const Orbit& o = a.orbit;
  if (!o.ok()) {
    a.confirmation = "solve found no admissible orbit: " + o.reason;
  } else if (!o.stability.stable) {
    a.confirmation = "solve's orbit is unstable";
  } else if (o.points.empty() || !points_agree(SwitchingPoint{o.points[0].map, o.points[0].x, o.points[0].phase}, a.steady.points.front(), tol)) {
    a.confirmation = "solve converged to another orbit of the structure";
  } else {
    a.confirmed = true;
    std::ostringstream os;
    os.precision(3);
    os << "solved: admissible, stable (|mu|max = " << o.stability.spectral_radius << ")";
    a.confirmation = os.str();
  }
}

// Labels every simulated start by its attractor (found in the order of the starts), then orders
// the attractors: confirmed before unconfirmed, each by count.
void classify(BasinMap& m, const std::vector<SteadyState>& steady, const std::vector<char>& done, const Parameters& p,
              double tol) {
  std::vector<Attractor> found;
  for (std::size_t k = 0; k < steady.size(); ++k) {
    if (!done[k]) { m.labels[k] = kNotReachedLabel; continue; }
    const SteadyState& s = steady[k];
    if (s.kind == SteadyKind::unsettled) { m.labels[k] = kUnsettledLabel; ++m.unsettled; continue; }
    auto it = std::find_if(found.begin(), found.end(), [&](const Attractor& a) { return reaches(s, a, tol); });
    if (it == found.end()) { found.push_back(new_attractor(s)); it = found.end() - 1; }
    ++it->count;
    m.labels[k] = int(it - found.begin());
  }
  for (Attractor& a : found) confirm(a, p, tol);
  std::vector<int> order(found.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return found[a].confirmed != found[b].confirmed ? found[a].confirmed : found[a].count > found[b].count;
  });
  std::vector<int> rank(found.size());
  const double n = double(m.labels.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = int(r);
    m.attractors.push_back(found[order[r]]);
    m.attractors.back().fraction = m.attractors.back().count / n;
  }
  for (int& l : m.labels)
    if (l >= 0) l = rank[l];
  m.unsettled_fraction = m.unsettled / n;
}

// The seeds: every second cell or more along each axis, at most about 16 a side, whose attractors the other
// starts may be captured by.
std::vector<char> seed_cells(const BasinsOptions& o) {
  const int sx = std::max(2, o.x.cells / 16), sy = std::max(2, o.y.cells / 16);
  std::vector<char> seed(std::size_t(o.x.cells) * o.y.cells, 0);
  for (int j = 0; j < o.y.cells; j += sy)
    for (int i = 0; i < o.x.cells; i += sx) seed[std::size_t(j) * o.x.cells + i] = 1;
  return seed;
}

// The periodic attractors the seeds reached that solve confirms, each with its capture tolerance.
struct Capture {
  SteadyState steady;
  double tol;
};
std::vector<Capture> captures(const std::vector<SteadyState>& steady, const std::vector<char>& seed, const Parameters& p,
                              const BasinsOptions& o) {
  std::vector<Attractor> found;
  for (std::size_t k = 0; k < steady.size(); ++k) {
    if (!seed[k] || steady[k].kind != SteadyKind::periodic) continue;
    if (std::none_of(found.begin(), found.end(), [&](const Attractor& a) { return reaches(steady[k], a, o.match); }))
      found.push_back(new_attractor(steady[k]));
  }
  std::vector<Capture> out;
  for (Attractor& a : found) {
    confirm(a, p, o.match);
    if (!a.confirmed || a.steady.degenerate) continue;
    double shortest = INFINITY;  // a capture must not reach across a map's end
    for (const SwitchingPoint& q : a.steady.points) shortest = std::min(shortest, q.duration);
    out.push_back(Capture{a.steady, std::min(o.capture, 0.1 * shortest / (2.0 * std::numbers::pi))});
  }
  return out;
}

// Whether the run's last two words of switching points follow the orbit's, point by point.
bool follows(const std::vector<SwitchingPoint>& run, const std::vector<SwitchingPoint>& orbit, double tol) {
  const std::size_t n = orbit.size(), J = run.size();
  if (n == 0 || J < 2 * n) return false;
  for (std::size_t at = 0; at < n; ++at) {
    bool all = true;
    for (std::size_t k = 0; k < 2 * n && all; ++k) all = points_agree(run[J - 1 - k], orbit[(at + 2 * n - k) % n], tol);
    if (all) return true;
  }
  return false;
}

}  // namespace

bool BasinsOptions::is_valid(std::string* why) const {
  if (!axis_valid(x, "--x", why) || !axis_valid(y, "--y", why)) return false;
  auto fail = [&](const std::string& m) {
    if (why) *why = "basins: " + m;
    return false;
  };
  if (x.coordinate == y.coordinate)
    return fail("--x and --y are both " + initial_coordinate_name(x.coordinate) + "; two different coordinates of x0, y0, phase0 are required");
  if (long(x.cells) * y.cells > kMaxBasinStarts) return fail("the grid has more than 4e6 starts");
  if (threads < 0 || threads > 1024) return fail("threads = " + std::to_string(threads) + " must be in [0, 1024]");
  if (!(periods > 0.0 && periods <= 1e6)) return fail("the simulated periods must be in (0, 1e6]");
  if (!(match > 0.0 && match < 1e-2)) return fail("the attractors' match tolerance must be in (0, 1e-2)");
  if (!(capture >= 0.0 && capture <= 1e-2)) return fail("the capture tolerance must be in [0, 1e-2]");
  return true;
}

BasinMap basins(const Parameters& p, const BasinsOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  p.validate();
  if (p.A0 == 0.0) throw InputError("basins: the scene is unforced (A0 = 0): the phase of a start means nothing; a basin map needs forcing");
  for (double fx : {o.x.from, o.x.to})
    for (double fy : {o.y.from, o.y.to}) {
      State s = o.base;
      coordinate(s, o.x.coordinate) = fx;
      coordinate(s, o.y.coordinate) = fy;
      if (!magnitudes_in_range(p, &s, &why)) throw InputError("basins: at a corner of the grid: " + why);
    }
  const auto t0 = std::chrono::steady_clock::now();
  BasinMap m;
  m.x = o.x;
  m.y = o.y;
  const int n = o.x.cells * o.y.cells;
  std::vector<SteadyState> steady(static_cast<std::size_t>(n));
  std::vector<char> done(std::size_t(n), 0);
  std::vector<double> periods(std::size_t(n), 0.0);
  std::vector<Capture> known;  // fixed by the seeds before the other starts
  std::vector<char> captured(std::size_t(n), 0);
  auto simulate_one = [&](int k, const std::atomic<bool>& stop) {
    SimulateOptions so = o.simulation;
    so.periods = o.periods;
    so.stop_when_settled = true;
    so.progress = [&](const Progress&) { return stop ? Control::stop : Control::go; };
    if (!known.empty()) so.recognise = [&](const std::vector<SwitchingPoint>& points, SteadyState& out) {
      for (const Capture& c : known)
        if (follows(points, c.steady.points, c.tol)) return out = c.steady, captured[k] = 1, true;
      return false;
    };
    State s = o.base;
    coordinate(s, o.x.coordinate) = o.x.value(k % o.x.cells);
    coordinate(s, o.y.coordinate) = o.y.value(k / o.x.cells);
    SimulationResult r = simulate(p, s, so);
    if (r.stop == SimulationStop::observer) return false;
    steady[k] = std::move(r.steady);
    periods[k] = r.simulated_periods;
    done[k] = 1;
    return true;
  };
  // The seeds, then the rest, once the seeds' attractors are known.
  const std::vector<char> seed = seed_cells(o);
  int simulated = 0;
  auto pass = [&](bool seeds) {
    std::vector<int> cells;
    for (int k = 0; k < n; ++k)
      if (bool(seed[k]) == seeds) cells.push_back(k);
    const int before = simulated;
    simulated += run_workers(int(cells.size()), o.threads, [&](int i, const std::atomic<bool>& stop) { return simulate_one(cells[i], stop); },
                             [&](int d) {
                               const int all = before + d;
                               return !stop_requested(o.progress, double(all) / n, std::to_string(all) + " of " + std::to_string(n) + " starts");
                             });
    return simulated == before + int(cells.size());
  };
  if (pass(true)) {
    if (o.capture > 0.0) known = captures(steady, seed, p, o);
    pass(false);
  }
  m.stopped = simulated < n;
  m.labels.assign(std::size_t(n), kNotReachedLabel);
  classify(m, steady, done, p, o.match);
  for (int k = 0; k < n; ++k) m.simulated_periods += periods[k];
  m.captured = int(std::count(captured.begin(), captured.end(), 1));
  m.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

}  // namespace stickslip
