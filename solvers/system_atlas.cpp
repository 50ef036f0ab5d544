#include "stickslip/system_atlas.hpp"

#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"

namespace stickslip {

namespace {

const SystemBranchEnd* end_of(const SystemBranch& b, Direction d) {
  for (const SystemBranchEnd& e : b.ends)
    if (e.direction == d) return &e;
  return nullptr;
}

// The admissible orbit at `q` of `word` (empty: the simulated steady state's), or why there is none.
std::optional<SystemOrbit> seeded_orbit(const LinearSystem& q, const SystemState& init, const std::vector<JointDomain>& word, int periods,
                                        const SimulateOptions& so, std::string& why) {
  const SystemSeed seed = seed_by_simulation(q, init, word, periods, so);
  if (seed.points.empty()) {
    why = seed.why;
    return std::nullopt;
  }
  SystemOrbit o = solve_system_orbit(q, seed.word, seed.periods, seed.points);
  if (!o.converged || !o.admissible) {
    why = joint_describe(o.word, o.periods) + (o.converged ? " is not admissible: " : " does not converge: ") + o.reason;
    return std::nullopt;
  }
  return o;
}

}  // namespace

std::optional<std::pair<std::vector<JointDomain>, int>> named_beyond(const SystemBranchEnd& end, int contacts) {
  const std::string& b = end.beyond;
  const std::size_t n = b.find(", N = ");
  if (b.empty() || b.rfind("not named", 0) == 0 || n == std::string::npos) return std::nullopt;
  try {
    return std::make_pair(joint_parse(b.substr(0, n), contacts), std::stoi(b.substr(n + 6)));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

SystemAtlas atlas_system(const LinearSystem& s, const SystemParameter& p, std::pair<double, double> range, const SystemStart& start,
                         const SystemAtlasOptions& o) {
  const auto [a, b] = range;
  check_forced_range("atlas", s, p, a, b);
  if (!(o.step_past > 0.0 && o.step_past < 0.5)) throw InputError("atlas: the step past an end must be in (0, 0.5) of the range");
  SystemAtlas atlas{range, {}, a, {}};
  double v = a;
  std::vector<JointDomain> word;  // empty: the simulated steady state's
  int periods = 1;
  while (static_cast<int>(atlas.branches.size()) < o.max_branches) {
    LinearSystem q = s;
    p.set(q, v);
    std::string why;
    std::optional<SystemOrbit> orbit = seeded_orbit(q, start(q), word, periods, o.simulation, why);
    std::string seeded = word.empty() ? "the simulated steady state" : "the word named beyond the last end";
    if (!orbit && !word.empty()) {  // the named word not found there: what the simulator settles on
      const std::string named = why;
      orbit = seeded_orbit(q, start(q), {}, 1, o.simulation, why);
      seeded = "the simulated steady state (the word named beyond the last end: " + named + ")";
    }
    if (!orbit) {
      atlas.stopped = "no orbit at " + parameter_value_text(p, v) + ": " + why;
      return atlas;
    }
    SystemContinuationOptions co = o.continuation;
    co.direction = Direction::both;
    co.lower_bound = a;
    co.upper_bound = b;
    SystemBranch br = continue_system_orbit(q, *orbit, p, co);
    if (!br.ok()) {
      atlas.stopped = "the branch at " + parameter_value_text(p, v) + " was not continued: " + br.reason;
      return atlas;
    }
    const SystemBranchEnd *up = end_of(br, Direction::up), *down = end_of(br, Direction::down);
    if (!atlas.branches.empty() && down) {
      const SystemBranchEnd* last = end_of(atlas.branches.back().branch, Direction::up);
      if (down->value - last->value > down->bracket + last->bracket) atlas.gaps.emplace_back(last->value, down->value);
    }
    atlas.branches.push_back({br, v, seeded});
    if (!up || up->value <= atlas.covered) {
      atlas.stopped = "the branch at " + parameter_value_text(p, v) + " does not go up (" + (up ? up->event + " at " + parameter_value_text(p, up->value) : "no up end") + ")";
      return atlas;
    }
    atlas.covered = up->value;
    if (up->event == "range-end") return atlas;
    v = up->value + o.step_past * (b - a);
    if (v >= b) {
      atlas.stopped = "the last end (" + up->event + " at " + parameter_value_text(p, up->value) + ") lies within the step past it of the range's end";
      return atlas;
    }
    const auto next = named_beyond(*up, static_cast<int>(s.contacts.size()));
    word = next ? next->first : std::vector<JointDomain>{};
    periods = next ? next->second : 1;
  }
  atlas.stopped = "stopped after " + std::to_string(o.max_branches) + " branches";
  return atlas;
}

}  // namespace stickslip
