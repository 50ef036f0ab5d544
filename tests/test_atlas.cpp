// The atlas against the paper's Table 1 and against brute force: on the default scene over
// (0.536, 90.33) it finds every structure of Table 1, on intervals that agree with the paper's
// within its printed precision except where the paper is shown off by the simulator, with events
// of the paper's kinds; a 2000-value sweep agrees with it at >= 99% of the values.
#define BOOST_TEST_MODULE atlas
#include <boost/test/unit_test.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "reference_tables.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/sweep.hpp"
#include "stickslip/admissibility.hpp"
#include "stickslip/simulator.hpp"

using namespace stickslip;

namespace {

const Atlas& default_atlas() {
  static const Atlas a = map_range(Parameters::paper(), {0.536, 90.33});
  return a;
}

std::optional<Structure> simulated_at(double omega) {
  Parameters p = Parameters::paper();
  p.omega = omega;
  SimulateOptions o;
  o.periods = 800;
  o.stop_when_settled = true;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  if (r.steady.kind != SteadyKind::periodic) return std::nullopt;
  return Structure::from_maps(r.steady.maps, r.steady.periods);
}

// The atlas's stable branches at v.
std::vector<Structure> stable_at(const Atlas& a, double v) {
  std::vector<Structure> out;
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    if (v < br.low() - 1e-9 || v > br.high() + 1e-9) continue;
    bool stable = true;
    for (const auto& [lo, hi] : br.unstable) stable = stable && (v < lo || v > hi);
    if (stable) out.push_back(br.structure);
  }
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_structure_of_table1_on_the_papers_intervals) {
  const Atlas& a = default_atlas();
  BOOST_TEST_MESSAGE("atlas: " << a.branches.size() << " branches in " << a.time_ms << " ms");
  // The endpoints that differ from the paper's by more than its printed 1e-3, each shown off by
  // the simulator between the two values (below): the paper's scan missed sticks and flights of
  // phase length below ~1e-4 near these events.
  const std::set<std::string> known = {"20 low", "201 low", "201 high", "21 high", "0201 low", "0201 high", "(02)^2 01 low"};
  std::set<std::string> differing;
  for (const auto& row : reference::read_rows("table1.csv")) {
    if (row[0].find('k') != std::string::npos) continue;  // (20)^k lies below the range
    const Structure s = Structure::parse(row[0]);
    const double lo = std::stod(row[1]), hi = std::stod(row[2]);
    const Branch* found = nullptr;
    for (const AtlasBranch& b : a.branches)
      if (b.branch.structure == s && b.branch.high() > lo && b.branch.low() < hi) found = &b.branch;
    BOOST_REQUIRE_MESSAGE(found, row[0] << " on (" << lo << ", " << hi << ") not found");
    for (const auto& [paper, ours, end] : {std::tuple{lo, found->low(), "low"}, std::tuple{hi, found->high(), "high"}}) {
      if (std::abs(paper - ours) <= 1e-3 + 1e-12) continue;
      differing.insert(s.str() + " " + end);
      // Between the paper's endpoint and ours the simulator shows what the atlas says is there.
      const double mid = 0.5 * (paper + ours);
      const auto seen = simulated_at(mid);
      BOOST_REQUIRE(seen);
      const auto there = stable_at(a, mid);
      BOOST_TEST(std::any_of(there.begin(), there.end(), [&](const Structure& t) { return t == *seen; }),
                 s.str() << " " << end << ": at " << mid << " the simulator shows " << seen->str());
      BOOST_TEST_MESSAGE(s.str() << " " << end << ": paper " << paper << ", ours " << ours << "; at " << mid
                                 << " the simulator shows " << seen->str());
    }
  }
  BOOST_TEST((differing == known));
}

BOOST_AUTO_TEST_CASE(the_events_are_of_the_papers_kinds) {
  const Atlas& a = default_atlas();
  int matched = 0;
  for (const auto& row : reference::read_rows("table1-events.csv")) {
    const double lo = std::stod(row[1]), hi = std::stod(row[2]), mid = 0.5 * (lo + hi);
    if (mid <= a.from || mid >= a.to) continue;  // the range's own ends: 0.535-0.536 and 90.330 (below)
    const Event* best = nullptr;
    for (const Event& e : a.events)
      if (!best || std::abs(e.value - mid) < std::abs(best->value - mid)) best = &e;
    BOOST_REQUIRE(best);
    BOOST_TEST(std::abs(best->value - mid) < 5e-3, row[1] << "-" << row[2] << ": nearest event at " << best->value);
    // The kind as either branch meeting there sees it: a grazing from one side is the vanishing
    // of the new stick from the other.
    const bool structural = best->kind == EventKind::stick_onset || best->kind == EventKind::stick_vanishing ||
                            best->kind == EventKind::flight_vanishing || best->kind == EventKind::grazing ||
                            best->kind == EventKind::inadmissible;
    BOOST_TEST(structural, row[1] << "-" << row[2] << ": the nearest event is a " << event_kind_name(best->kind));
    std::string kind;  // GB if either side sees a grazing, else what the ends say
    for (const AtlasBranch& b : a.branches)
      for (const BranchEnd& e : b.branch.ends) {
        if (std::abs(e.event.value - best->value) >= 1e-7) continue;
        const std::string k = sliding_or_grazing(b.branch.structure, e.event);
        if (k == "GB" || kind.empty()) kind = k;
      }
    BOOST_TEST(kind == row[0], row[1] << "-" << row[2] << " (" << row[3] << "): ours " << kind);
    ++matched;
  }
  BOOST_TEST(matched >= 14);
  // The paper's GB at 90.330, at the end of the range: P20's stick vanishes there, leaving a lone
  // flight that touches y = V (GB); it is at 90.33211, where the simulator still shows 20 at 90.331.
  ContinuationOptions o;
  o.direction = Direction::up;
  Parameters p = Parameters::paper();
  p.omega = 90.0;
  const Branch b = continue_branch(Structure::parse("20"), p, o);
  BOOST_REQUIRE(b.ok());
  BOOST_TEST(sliding_or_grazing(b.structure, b.ends[0].event) == "GB");
  BOOST_TEST(std::abs(b.ends[0].event.value - 90.3321078266) < 1e-8);
  const auto seen = simulated_at(90.331);
  BOOST_TEST((seen && seen->str() == "20"));
}

BOOST_AUTO_TEST_CASE(a_2000_value_sweep_agrees_with_the_atlas) {
  const Atlas& a = default_atlas();
  SweepOptions o;
  o.points = 2000;
  const auto samples = sweep(Parameters::paper(), {0.536, 90.33}, o).samples;
  int agree = 0, unsettled = 0, other = 0;
  for (const SweepSample& s : samples) {
    if (s.steady.kind != SteadyKind::periodic) {
      ++unsettled;  // a transient that did not settle: explained, not a disagreement of structure
      BOOST_TEST_MESSAGE("at " << s.value << " the simulation did not settle: " << s.steady.reason);
      continue;
    }
    const Structure seen = Structure::from_maps(s.steady.maps, s.steady.periods);
    const auto there = stable_at(a, s.value);
    if (std::any_of(there.begin(), there.end(), [&](const Structure& t) { return t == seen; })) {
      ++agree;
    } else {
      ++other;  // an atlas gap or a missed coexisting attractor: a bug
      BOOST_ERROR("at " << s.value << " the sweep sees " << seen.str() << ", which the atlas has no stable branch of");
    }
  }
  BOOST_TEST_MESSAGE("sweep: " << agree << " agree, " << unsettled << " unsettled, " << other << " disagree");
  BOOST_TEST(agree >= 0.99 * samples.size());
  BOOST_TEST(other == 0);
}

BOOST_AUTO_TEST_CASE(the_b3_scenes_run_end_to_end) {
  // Table 2's b = 3 rows: A0 = 15 (Fig. 20, 2(01)^2 at 2.74) and A0 = 23.25 (Fig. 21, 2(01)^2 at 2.58).
  for (const auto& [A0, omega] : {std::pair{15.0, 2.74}, std::pair{23.25, 2.58}}) {
    Parameters p = Parameters::paper();
    p.set(Param::b, 3.0);
    p.A0 = A0;
    const Atlas a = map_range(p, {1.0, 10.0});
    BOOST_TEST(a.branches.size() >= 5u);
    bool found = false;
    for (const AtlasBranch& b : a.branches)
      found = found || (b.branch.structure.str() == "2(01)^2" && b.branch.low() < omega && b.branch.high() > omega);
    BOOST_TEST(found, "A0 = " << A0 << ": 2(01)^2 at " << omega);
    // Every value of the range is covered by a branch, or is a stretch without contact.
    double covered = 0.0;
    for (const AtlasBranch& b : a.branches) covered = std::max(covered, b.branch.high());
    BOOST_TEST(covered >= 10.0 - 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(families_stop_at_the_maximum_word_length) {
  AtlasOptions o;
  o.max_word = 4;  // (20)^2 is the longest followed; (20)^3 is left unresolved
  const Atlas a = map_range(Parameters::paper(), {0.49, 0.545}, o);
  BOOST_REQUIRE(!a.unresolved.empty());
  BOOST_TEST(a.unresolved.front().what == "(20)^k, k >= 3");
  BOOST_TEST(a.unresolved.front().evidence.find("(20)^3") != std::string::npos);
  for (const AtlasBranch& b : a.branches) BOOST_TEST(b.branch.structure.size() <= 4u);
}

namespace {
// The atlas in d2 at Ω = 3 over (-1.45, -1.0), where 201 doubles (the two period-doubling tests).
Atlas doubling_atlas() {
  Parameters p = Parameters::paper();
  p.omega = 3.0;
  AtlasOptions o;
  o.param = Param::d2;
  return map_range(p, {-1.45, -1.0}, o);
}
}  // namespace

// Beyond a doubling whose doubled orbit is longer than max_word no simulation is run (its result
// could only be set aside), and the orbit is still reported: with the long words, as not sought.
BOOST_AUTO_TEST_CASE(no_simulation_seeks_a_doubled_orbit_longer_than_the_maximum_word) {
  Parameters p = Parameters::paper();
  p.omega = 3.0;
  AtlasOptions o;
  o.param = Param::d2;
  o.max_word = 5;  // 201 is followed; its doubled orbit (201)^2 has 6 maps
  const Atlas a = map_range(p, {-1.45, -1.0}, o);
  const AtlasBranch* single = nullptr;
  for (const AtlasBranch& b : a.branches) {
    BOOST_TEST(b.branch.structure.size() <= 5u);
    if (b.branch.structure == Structure::parse("201")) single = &b;
  }
  BOOST_REQUIRE(single);
  const Event* pd = nullptr;
  for (const Event& e : single->branch.events)
    if (e.kind == EventKind::period_doubling) pd = &e;
  BOOST_REQUIRE(pd);
  const auto u = std::find_if(a.unresolved.begin(), a.unresolved.end(), [](const Unresolved& x) { return x.kind == UnresolvedKind::long_words; });
  BOOST_REQUIRE(u != a.unresolved.end());
  BOOST_TEST(u->evidence.find("(201)^2 (beyond the period doubling of 201 at") != std::string::npos, u->evidence);
  BOOST_TEST(u->evidence.find(", not sought)") != std::string::npos, u->evidence);
  // Sought, the doubled orbit settles from a simulation beyond the doubling: one more.
  o.max_word = 6;
  const Atlas sought = map_range(p, {-1.45, -1.0}, o);
  BOOST_TEST(a.simulations < sought.simulations);
}

BOOST_AUTO_TEST_CASE(the_doubled_orbit_is_followed_at_a_period_doubling) {
  // 201 at Ω = 3 in d2: period doubling at d2 = -1.3878, beyond which (201)^2 (N = 2) is stable.
  const Atlas a = doubling_atlas();
  bool single = false, doubled = false;
  for (const AtlasBranch& b : a.branches) {
    single = single || b.branch.structure.describe() == "201, N = 1";
    doubled = doubled || (b.branch.structure.describe() == "(201)^2, N = 2" &&
                          std::abs(b.branch.high() - (-1.38777689647)) < 1e-6);
  }
  BOOST_TEST(single);
  BOOST_TEST(doubled);
}

// At A0 = 46.052 the simulations from rest at both ends of (0.5, 100) never return to y = V (at
// Ω = 0.5 the undamped flight's near-grazing returns drift apart until one does not come back
// within the simulated time): two such samples must not stand for the whole range between them.
// The simulator confirms contact inside it, and the atlas must find the branches there.
BOOST_AUTO_TEST_CASE(no_contact_at_both_ends_does_not_hide_the_range_between) {
  Parameters p = Parameters::paper();
  p.A0 = 46.052;
  for (double w : {0.5, 99.999}) {
    p.omega = w;
    SimulateOptions so;
    so.periods = 400;
    so.stop_when_settled = true;
    BOOST_TEST((simulate(p, State{0.0, p.V, 0.0}, so).steady.kind == SteadyKind::no_contact), "at " << w);
  }
  const Atlas a = map_range(p, {0.5, 100.0});
  BOOST_TEST(a.branches.size() >= 10u);
  double low = INFINITY, high = -INFINITY;
  for (const AtlasBranch& b : a.branches) low = std::min(low, b.branch.low()), high = std::max(high, b.branch.high());
  BOOST_TEST(low < 0.7);
  BOOST_TEST(high > 40.0);
  p.omega = 10.0;
  SimulateOptions so;
  so.periods = 800;
  so.stop_when_settled = true;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, so);
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  const Structure s = Structure::from_maps(r.steady.maps, r.steady.periods);
  BOOST_TEST(std::any_of(a.branches.begin(), a.branches.end(), [&](const AtlasBranch& b) {
    return b.branch.structure == s && b.branch.low() <= 10.0 && b.branch.high() >= 10.0;
  }), "the simulated " << s.str() << " at 10 is on a branch");
}

// Below the paper's range 20 and (20)^2 alternate, each 20 ending where its flight P2 touches
// y = V inside (grazing) and the (20)^2 beyond starting there. A step that lands just past such a
// tangency can see the flight's early return before the clearance function's sign change; that
// is the same grazing, and the branches on either side must meet at it.
BOOST_AUTO_TEST_CASE(early_returns_below_the_papers_range_are_the_grazings) {
  const Atlas a = map_range(Parameters::paper(), {0.334, 0.536});
  int grazings = 0;
  for (const AtlasBranch& b : a.branches) {
    if (b.branch.structure != Structure::parse("20")) continue;
    for (const BranchEnd& e : b.branch.ends) {
      if (e.event.kind == EventKind::range_end || e.event.value < b.branch.high() - 1e-12) continue;
      BOOST_TEST((e.event.kind == EventKind::grazing), "20 ends at " << e.event.value << " by " << event_kind_name(e.event.kind));
      if (e.event.kind != EventKind::grazing) continue;
      ++grazings;
      BOOST_REQUIRE(e.event.next);
      BOOST_TEST(e.event.next->str() == "(20)^2");
      // The (20)^2 branch beyond starts there.
      const bool met = std::any_of(a.branches.begin(), a.branches.end(), [&](const AtlasBranch& c) {
        return c.branch.structure == *e.event.next && std::abs(c.branch.low() - e.event.value) <= 1e-10;
      });
      BOOST_TEST(met, "no (20)^2 branch starts at " << e.event.value);
    }
  }
  BOOST_TEST(grazings >= 5);
}

// ---- What lies between the branches is claimed only where it was seen (issue 12, items 1, 14, 16) ----

// Below the paper's range the atlas used to call (0.3, 0.34117) "no motion reaches y = V", while
// its own simulation at the low end kept touching y = V, and (20)^2 is the stable motion at 0.338
// and 0.34. Now the stretches between branches are sampled; NM is claimed only between samples
// that stay off y = V, the rest is unresolved with the reason.
BOOST_AUTO_TEST_CASE(no_motion_is_claimed_only_where_it_was_seen, *boost::unit_test::label("slow")) {
  const Atlas a = map_range(Parameters::paper(), {0.3, 0.536});
  for (double w : {0.338, 0.34}) {
    const auto seen = simulated_at(w);
    BOOST_REQUIRE(seen);
    BOOST_TEST(seen->str() == "(20)^2");
    for (const auto& [lo, hi] : a.no_contact) BOOST_TEST(!(w > lo && w < hi), w << " is claimed NM in (" << lo << ", " << hi << ")");
    const auto there = stable_at(a, w);
    BOOST_TEST(std::any_of(there.begin(), there.end(), [&](const Structure& t) { return t == *seen; }), "no (20)^2 branch at " << w);
  }
  // Every NM stretch lies below where Ω2's forced response first reaches the belt speed:
  // Ω A0/(c2 - Ω²) = V, the root of Ω² + 90 Ω - 30 = 0 (V = 1, A0 = 90, c2 = 30). The branch of 20
  // starts exactly there (its stick vanishing as the forced response grazes y = V).
  // Between the atlas's samples the simulator, by the atlas's own rule (a run that does not settle
  // is repeated 4 times longer), sees no structure anywhere, and no contact at most points: in the
  // undamped Ω2 the motion from rest can still touch y = V after hundreds of periods, so a few
  // probes end "not settled" (2 of 31 on a grid of this stretch); none may be periodic, which
  // would be a missed branch.
  const double graze = 0.5 * (-90.0 + std::sqrt(8100.0 + 120.0));
  BOOST_REQUIRE(!a.no_contact.empty());
  int probes = 0, quiet = 0;
  for (const auto& [lo, hi] : a.no_contact) {
    BOOST_TEST(hi <= graze + 1e-9);
    for (int i = 0; i <= 10 && hi / lo > 1.001; ++i) {
      Parameters p = Parameters::paper();
      p.omega = lo * std::pow(hi / lo, 0.02 + 0.96 * i / 10.0);
      SimulateOptions so;
      so.stop_when_settled = true;
      SimulationResult r;
      for (so.periods = 400; so.periods <= 1600; so.periods *= 4) {
        r = simulate(p, State{0.0, p.V, 0.0}, so);
        if (r.steady.kind != SteadyKind::unsettled) break;
      }
      BOOST_TEST((r.steady.kind != SteadyKind::periodic), "at " << p.omega << " the simulator settles on a periodic motion");
      BOOST_TEST_MESSAGE("probe at " << p.omega << ": " << r.steady.reason);
      ++probes;
      quiet += r.steady.kind == SteadyKind::no_contact;
    }
  }
  BOOST_TEST(probes >= 11);
  BOOST_TEST(quiet >= 0.8 * probes, quiet << " of " << probes << " probes without contact");
  const bool starts_there = std::any_of(a.branches.begin(), a.branches.end(), [&](const AtlasBranch& b) {
    return b.branch.structure.str() == "20" && std::abs(b.branch.low() - graze) < 1e-9;
  });
  BOOST_TEST(starts_there, "no branch of 20 starts at " << graze);
  // The low end, where the simulation does not settle even 4 times longer, is unresolved.
  BOOST_REQUIRE(!a.unresolved.empty());
  const Unresolved& u = a.unresolved.front();
  BOOST_TEST(u.low == 0.3);
  BOOST_TEST((u.kind == UnresolvedKind::unsettled));
  BOOST_TEST(u.evidence.find("without settling") != std::string::npos, u.evidence);
  // The range is accounted for: branches, NM and unresolved stretches leave nothing out.
  std::vector<std::pair<double, double>> parts = a.no_contact;
  for (const AtlasBranch& b : a.branches) parts.emplace_back(b.branch.low(), b.branch.high());
  for (const Unresolved& r : a.unresolved) parts.emplace_back(r.low, r.high);
  std::sort(parts.begin(), parts.end());
  double reached = a.from;
  for (const auto& [lo, hi] : parts) {
    BOOST_TEST(lo <= reached + 1e-9, "nothing said of (" << reached << ", " << lo << ")");
    reached = std::max(reached, hi);
  }
  BOOST_TEST(reached >= a.to - 1e-12);
}

BOOST_AUTO_TEST_CASE(an_atlas_that_maps_nothing_says_why) {
  // A0 = 0: no forcing; the motion from rest sticks and leaves tangentially, touching y = V without
  // ever settling. It used to print "0 branches, 0 events" and nothing else.
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  AtlasOptions o;
  o.resolution = 0.25;  // a coarse look suffices
  const Atlas a = map_range(p, {1.0, 2.0}, o);
  BOOST_TEST(a.empty());
  BOOST_REQUIRE(!a.unresolved.empty());
  BOOST_TEST(a.unresolved.front().low == 1.0);
  BOOST_TEST(a.unresolved.back().high == 2.0);
  BOOST_TEST(!a.unresolved.front().evidence.empty());
  // Inputs it cannot map are refused: a start longer than the longest word followed, and
  // magnitudes that overflow.
  BOOST_CHECK_THROW(map_range(Parameters::paper(), {1.0, 2.0}, AtlasOptions{}, Structure::parse("(21)^300")), InputError);
  p.A0 = 1e200;
  BOOST_CHECK_THROW(map_range(p, {1.0, 2.0}), InputError);
}

BOOST_AUTO_TEST_CASE(an_atlas_stops_when_its_observer_asks) {
  // The observer is passed on to the simulations and continuations; stopping on its fifth call
  // ends the atlas early, saying so, with what it found.
  AtlasOptions o;
  int calls = 0;
  o.progress = [&](const Progress& pr) {
    BOOST_TEST((pr.fraction >= 0.0 && pr.fraction <= 1.0));
    return ++calls >= 5 ? Control::stop : Control::go;
  };
  const Atlas a = map_range(Parameters::paper(), {0.001, 0.01}, o);
  BOOST_TEST((a.end == AtlasEnd::stopped));
  BOOST_TEST(calls == 5);
  // Stopped inside its first simulation (12 s of work at 0.001), which is not taken as seen: the
  // range is left unresolved, not sampled, and nothing is claimed NM.
  BOOST_TEST(a.simulations == 1);
  BOOST_TEST(a.simulated_periods < 400.0);
  BOOST_TEST(a.no_contact.empty());
  BOOST_REQUIRE(!a.unresolved.empty());
  BOOST_TEST((a.unresolved.front().kind == UnresolvedKind::unsampled));
}

namespace {

// The paper's scene with static friction far above kinetic (s = 40): at 2->1 crossings near
// Ω = 76.2 families of long words are born and die within 1e-2 (issue 26, items 5 and 6).
const Atlas& static_friction_atlas() {
  static const Atlas a = [] {
    Parameters p = Parameters::paper();
    p.set(Param::s, 40.0);  // s1 = 40, s2 = -40
    return map_range(p, {0.5, 90.0});
  }();
  return a;
}

Parameters at_value(const Branch& b, double v) {
  Parameters q = b.params;
  q.set(b.param, v);
  return q;
}

// The maps the simulator applies (its own force criteria, never the equation system) from the
// orbit's stick start k over the orbit's N periods, in application order from map k.
std::vector<int> simulated_maps(const Branch& b, const BranchPoint& pt, std::size_t k) {
  const Parameters q = at_value(b, pt.value);
  SimulateOptions o;
  o.periods = b.structure.periods();
  const SimulationResult r = simulate(q, State{pt.unknowns[2 * k], q.V, pt.unknowns[2 * k + 1]}, o);
  std::vector<int> maps;
  for (const SwitchingPoint& sp : r.points)
    if (maps.size() < b.structure.size()) maps.push_back(sp.map);
  return maps;
}

// Every point of every branch between its ends passes solve's admissibility check (a bifurcation
// passed, located on the branch, to rounding). Where such a point is not within 1e-7 of a
// boundary, the simulator started at its stick applies the structure's maps.
void every_point_admissible(const Atlas& a) {
  int simulated = 0;
  for (const AtlasBranch& ab : a.branches) {
    const Branch& b = ab.branch;
    const std::size_t n = b.structure.size();
    const std::size_t k = b.structure.has_stick() ? std::size_t(std::find(b.structure.maps().begin(), b.structure.maps().end(), 0) - b.structure.maps().begin()) : 0;
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      const BranchPoint& pt = b.points[i];
      const Admissibility adm = check_admissibility(EquationSystem(b.structure, at_value(b, pt.value)), pt.unknowns);
      // The ends are events: the orbit there holds a segment of zero length or a tangency, on
      // the boundary of the criteria.
      if (i == 0 || i + 1 == b.points.size()) continue;
      const double margin = adm.tightest() ? adm.tightest()->margin : 1.0;
      BOOST_TEST((adm.ok || (pt.bifurcation && margin > -1e-9)), b.structure.describe() << " (" << ab.origin << ") point " << i << " of "
                                                          << b.points.size() << " at " << pt.value << " (from " << b.points.front().value << " to " << b.points.back().value << ", start " << b.start << "): " << adm.reason() << " tightest " << margin);
      if (pt.bifurcation || std::abs(margin) < 1e-7 || !b.structure.has_stick()) continue;
      std::vector<int> want(n);
      for (std::size_t j = 0; j < n; ++j) want[j] = b.structure.map(k + j);
      BOOST_TEST((simulated_maps(b, pt, k) == want), b.structure.describe() << " at " << pt.value << ": the simulator applies other maps");
      ++simulated;
    }
  }
  BOOST_TEST(simulated > 0);
}

}  // namespace

// Issue 26, item 5: a branch continued from a point already past one of its events (the probe's
// end, on the boundary of the criteria) ran on through inadmissible orbits (24 of 90 branches at
// s = 40, e.g. (20)^4 1201, N = 5 on (76.1965, 76.1979), S1 -0.0011 at a 2->1 crossing).
BOOST_AUTO_TEST_CASE(every_listed_point_is_admissible, *boost::unit_test::label("slow")) {
  every_point_admissible(static_friction_atlas());
  every_point_admissible(default_atlas());
}

// Issue 26, item 6: (201)^k, N = k were listed beside 201, N = 1 on the same interval: one orbit
// traversed k times. No branch's orbit repeats after a shorter block, and no two branches are the
// same orbit (same interval, same first switching point).
BOOST_AUTO_TEST_CASE(one_orbit_is_one_branch) {
  const Atlas& a = static_friction_atlas();
  for (const AtlasBranch& ab : a.branches) {
    const Branch& b = ab.branch;
    const BranchPoint& mid = b.points[b.points.size() / 2];
    BOOST_TEST(!reduced_orbit(EquationSystem(b.structure, at_value(b, mid.value)), mid.unknowns),
               b.structure.describe() << " (" << ab.origin << ") is a shorter orbit traversed several times");
    for (const AtlasBranch& other : a.branches) {
      const Branch& c = other.branch;
      if (&other == &ab || c.structure.size() <= b.structure.size()) continue;
      const bool same_interval = std::abs(c.low() - b.low()) < 1e-7 && std::abs(c.high() - b.high()) < 1e-7;
      const std::size_t k = c.structure.size() / b.structure.size();
      const auto powers = structure_powers(c.structure);
      const bool power = c.structure.size() % b.structure.size() == 0 &&
                         std::find(powers.begin(), powers.end(), k) != powers.end() && structure_root(c.structure, k) == b.structure;
      BOOST_TEST(!(same_interval && power), c.structure.describe() << " repeats " << b.structure.describe() << " on the same interval");
    }
  }
}

// Issue 26, item 10: the doubled orbit's branch turns back at the period doubling of the orbit
// it doubles; that point is the period doubling (it was "fold"), at the value the single
// branch locates its own period doubling.
BOOST_AUTO_TEST_CASE(a_doubled_branch_names_its_birth_the_period_doubling) {
  const Atlas a = doubling_atlas();
  std::optional<double> single_pd;
  for (const AtlasBranch& b : a.branches)
    if (b.branch.structure.describe() == "201, N = 1")
      for (const Event& e : b.branch.events)
        if (e.kind == EventKind::period_doubling) single_pd = e.value;
  BOOST_REQUIRE(single_pd);
  bool named = false;
  for (const AtlasBranch& b : a.branches) {
    if (b.branch.structure.describe() != "(201)^2, N = 2") continue;
    for (const Event& e : b.branch.events) {
      BOOST_TEST((e.kind != EventKind::fold), "a fold of (201)^2 at " << e.value);
      named = named || (e.kind == EventKind::period_doubling && std::abs(e.value - *single_pd) < 1e-8);
    }
  }
  BOOST_TEST(named);
}

// Issue 23: the period-doubling cascade of 21201 (N = 2) in d2 at Ω = 3 over (-1.75, -1.5): its
// doublings located on the branches 21201, (21201)^2 and (21201)^4, the Feigenbaum ratio of the
// three, and where it was left: (21201)^8 has 40 maps, beyond the longest followed (24). The
// ratios are checked against the doublings re-located by a continuation of each member's branch
// of its own (from the branch's middle, so another path of steps), within both error bounds.
BOOST_AUTO_TEST_CASE(a_cascade_reports_the_feigenbaum_ratios_of_its_located_doublings) {
  Parameters p = Parameters::paper();
  p.omega = 3.0;
  AtlasOptions o;
  o.param = Param::d2;
  const Atlas a = map_range(p, {-1.75, -1.5}, o);
  const Cascade* c = nullptr;
  for (const Cascade& x : a.cascades)
    if (x.first == Structure::parse("21201", 2) && (!c || x.doublings.size() > c->doublings.size())) c = &x;
  BOOST_REQUIRE(c);
  BOOST_REQUIRE(c->doublings.size() >= 3);
  BOOST_REQUIRE(c->ratios.size() == c->doublings.size() - 2);
  // Each doubling re-located on its member's own branch.
  std::vector<double> v, err;
  for (const Doubling& d : c->doublings) {
    const AtlasBranch* own = nullptr;
    for (const AtlasBranch& b : a.branches)
      if (b.branch.structure == d.structure && b.branch.low() <= d.value + 1e-9 && d.value <= b.branch.high() + 1e-9) own = &b;
    BOOST_REQUIRE_MESSAGE(own, "no branch of " << d.structure.describe() << " at " << d.value);
    const BranchPoint& mid = own->branch.points[own->branch.points.size() / 2];
    Parameters q = p;
    q.set(Param::d2, mid.value);
    ContinuationOptions co = o.continuation;
    co.param = Param::d2;
    co.lower_bound = -1.75;
    co.upper_bound = -1.5;
    const Branch again = continue_from(EquationSystem(d.structure, q), mid.unknowns, co);
    std::optional<double> found, bracket;
    for (const Event& e : again.events)
      if (e.kind == EventKind::period_doubling && std::abs(e.value - d.value) < 1e-6) found = e.value, bracket = e.bracket;
    BOOST_REQUIRE_MESSAGE(found, d.structure.describe() << ": no period doubling re-located near " << d.value);
    v.push_back(*found);
    err.push_back(*bracket);
  }
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    const double again = (v[k] - v[k - 1]) / (v[k + 1] - v[k]);
    const double bound = std::abs(again) * ((err[k] + err[k - 1]) / std::abs(v[k] - v[k - 1]) + (err[k + 1] + err[k]) / std::abs(v[k + 1] - v[k]));
    BOOST_TEST(std::abs(again - c->ratios[k - 1]) <= bound + c->ratio_errors[k - 1],
               "delta_" << k << ": atlas " << c->ratios[k - 1] << " +- " << c->ratio_errors[k - 1] << ", re-located " << again << " +- " << bound);
  }
  // Where it was left, and why: the next member's word is longer than max_word.
  const Structure last = c->doublings.back().structure;
  BOOST_TEST(2 * last.size() > o.max_word);
  BOOST_TEST((c->end == CascadeEnd::depth_limit));
  BOOST_TEST(c->left == "(21201)^(2^k), k >= " + std::to_string(c->doublings.size()) + ", unresolved");
  BOOST_TEST(c->why.find("depth limit") == 0, c->why);
  BOOST_TEST(c->why.find("max word = 24") != std::string::npos, c->why);
}
