// The I/O layer: scene files round-trip through write and read to the same doubles; provenance
// names the version, commit, parameters and options; a branch's JSON and CSV agree with the
// branch and with identities they must satisfy. This file compiles with -Wextra -Werror and uses
// designated initialisers of every options struct, so a member without a default initialiser
// fails the build.
#define BOOST_TEST_MODULE io
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <cstring>
#include <unistd.h>

#include <stickslip/stickslip.hpp>  // the umbrella header: the whole library

using namespace stickslip;

namespace {

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }  // bit for bit

void require_same_scene(const Scene& a, const Scene& b) {
  BOOST_TEST(a.name == b.name);
  for (Param q : all_params()) BOOST_TEST(same(a.params.get(q), b.params.get(q)), param_name(q) << ": " << a.params.get(q) << " vs " << b.params.get(q));
  for (int k = 0; k < 2; ++k) BOOST_TEST(a.params.domain[k].s.has_value() == b.params.domain[k].s.has_value());
  BOOST_TEST((a.params.friction == b.params.friction));
  BOOST_TEST((a.params.flow.kind == b.params.flow.kind));
  BOOST_TEST(same(a.params.flow.rtol, b.params.flow.rtol));
  BOOST_TEST((a.structure == b.structure));
  BOOST_TEST(a.periods == b.periods);
  BOOST_TEST((a.guess == b.guess));
  BOOST_TEST((a.x0 == b.x0));
  BOOST_TEST((a.y0 == b.y0));
  BOOST_TEST((a.phase0 == b.phase0));
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_scene_round_trips_to_the_same_doubles) {
  Scene s;
  s.name = "round trip \"quoted\"";
  s.params.omega = 0.1 + 0.2;  // 0.30000000000000004: needs 17 digits
  s.params.A0 = 1.0 / 3.0;
  s.params.domain[0].d = 5e-324;  // the smallest subnormal
  s.params.domain[0].s = 40.0;    // s1 set, s2 left to follow b2
  s.params.friction = SlipLaw::exponential;
  s.params.vs = 0.7;
  s.params.flow.kind = FlowKind::numeric;
  s.params.flow.rtol = 1e-8;
  s.structure = "(02)^2 01";
  s.periods = 2;
  s.guess = std::vector<double>{-1.891740000000001, 2.5};
  s.x0 = -0.0;
  s.phase0 = 6.283185307179586;
  const std::string text = scene_toml(s);
  const Scene back = parse_scene(text, "round-trip");
  require_same_scene(s, back);
  BOOST_TEST(!back.params.domain[1].s.has_value());  // still follows b2
  BOOST_TEST(std::signbit(*back.x0));
  BOOST_TEST(scene_toml(back) == text);  // and writing it again gives the same text
  // Through a file.
  const auto path = std::filesystem::temp_directory_path() / ("stickslip-io-" + std::to_string(::getpid()) + ".toml");
  write_scene(path.string(), s);
  require_same_scene(s, read_scene(path.string()));
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(every_example_scene_round_trips) {
  int seen = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(STICKSLIP_EXAMPLES_DIR)) {
    if (e.path().extension() != ".toml") continue;
    const std::string name = e.path().filename().string();
    if (name.ends_with(".study.toml")) continue;  // a study (docs/studies.md) names a scene; it is not one
    const Scene a = read_scene(e.path().string());
    require_same_scene(a, parse_scene(scene_toml(a), e.path().string()));
    ++seen;
  }
  BOOST_TEST(seen >= 3);
}

BOOST_AUTO_TEST_CASE(bad_scenes_and_unwritable_paths_are_input_errors) {
  auto fails = [](const std::string& text, const char* fragment) {
    try {
      parse_scene(text, "t.toml");
      BOOST_FAIL("accepted: " << text);
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find(fragment) != std::string::npos, e.what());
    }
  };
  fails("[parameters]\nomgea = 3\n", "unknown key 'omgea' in [parameters]");
  fails("[parameters]\nomega = \"fast\"\n", "omega = 'fast' must be a number");
  fails("[parameters]\nb = 3\nb1 = 4\n", "b sets b1 = b and b2 = -b");
  fails("[orbit]\nperiods = 0\n", "periods = 0 must be a whole number from 1 to 4096");
  fails("[parameters\n", "t.toml:");
  try {
    write_scene(std::filesystem::temp_directory_path().string(), Scene{});
    BOOST_FAIL("wrote over a directory");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("cannot write") == 0u, e.what());
  }
}

BOOST_AUTO_TEST_CASE(provenance_names_the_version_commit_parameters_and_options) {
  BOOST_TEST(version() == STICKSLIP_VERSION);
  const std::string commit(git_commit());
  BOOST_TEST(!commit.empty());
  const bool hex = commit.find_first_not_of("0123456789abcdef") == std::string::npos || commit.find("-dirty") != std::string::npos ||
                   commit.find('-') != std::string::npos;
  BOOST_TEST((commit == "unknown" || hex), commit);
  Parameters p = Parameters::paper();
  p.omega = 1.35;
  const ContinuationOptions co{.param = Param::A0, .direction = Direction::up, .max_steps = 7, .upper_bound = 95.0};
  const nlohmann::json j = provenance_json(p, options_json(co), "a test");
  BOOST_TEST(j.at("program") == "stickslip");
  BOOST_TEST(j.at("command") == "a test");
  BOOST_TEST(j.at("parameters").at("omega").get<double>() == 1.35);
  BOOST_TEST(j.at("parameters").at("b2").get<double>() == -30.0);
  BOOST_TEST(j.at("parameters").size() == all_params().size() + 1);  // every primary parameter and the slip law
  BOOST_TEST(j.at("options").at("param") == "A0");
  BOOST_TEST(j.at("options").at("direction") == "up");
  BOOST_TEST(j.at("options").at("max_steps") == 7);
  BOOST_TEST(j.at("options").at("upper_bound").get<double>() == 95.0);
  BOOST_TEST(j.at("options").at("lower_bound").is_null());
  // Every options struct, from designated initialisers (-Wextra -Werror on this file).
  const SolveOptions so{.solver = SolverKind::ceres, .tolerance = 1e-11};
  BOOST_TEST(options_json(so).at("solver") == "ceres");
  const SimulateOptions sim{.periods = 12.0, .stop_when_settled = true};
  BOOST_TEST(options_json(sim).at("periods").get<double>() == 12.0);
  const AtlasOptions ao{.param = Param::A0, .max_word = 12};
  BOOST_TEST(options_json(ao).at("max_word") == 12);
  BOOST_TEST(options_json(ao).at("continuation").at("tolerance").get<double>() == ContinuationOptions{}.tolerance);
  const SweepOptions sw{.points = 9};
  BOOST_TEST(options_json(sw).at("points") == 9);
  const RegionsOptions ro{.lines = 3, .check_points = 5};
  BOOST_TEST(options_json(ro).at("lines") == 3);
  BOOST_TEST(options_json(ro).at("window").at("y") == "A0");
}

// A branch's JSON and CSV against the branch, and against what must hold whatever the numbers:
// the durations of one period's maps add up to 2πN, |λ| < 1 exactly where a point is stable.
BOOST_AUTO_TEST_CASE(a_branch_exports_to_json_and_csv_with_its_stability) {
  Parameters p = Parameters::paper();  // test_continuation's fold: d2 = -0.3, A0 = 20, b = 3
  p.domain[1].d = -0.3;
  p.A0 = 20.0;
  p.set(Param::b, 3.0);
  p.omega = 2.0;
  const ContinuationOptions co{.direction = Direction::down, .lower_bound = 0.3};
  const Branch b = continue_branch(Structure::parse("201"), p, co);  // passes a fold: stable and unstable points
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  const nlohmann::json j = branch_json(b);
  BOOST_TEST(j.at("structure") == "201");
  BOOST_TEST(j.at("start").get<std::size_t>() == b.start);
  BOOST_REQUIRE(j.at("points").size() == b.points.size());
  int stable = 0, unstable = 0;
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const nlohmann::json& q = j.at("points")[i];
    BOOST_TEST(q.at("value").get<double>() == b.points[i].value);
    double total = 0.0, radius = 0.0;
    for (const auto& sp : q.at("points")) {
      total += sp.at("duration").get<double>();
      const double ph = sp.at("phase").get<double>();
      BOOST_TEST((ph >= 0.0 && ph < 2.0 * std::numbers::pi));
    }
    BOOST_TEST(std::abs(total - 2.0 * std::numbers::pi) < 1e-9);
    for (const auto& l : q.at("eigenvalues")) radius = std::max(radius, std::hypot(l.at("re").get<double>(), l.at("im").get<double>()));
    BOOST_TEST(q.at("stable").get<bool>() == (radius < 1.0), "at " << b.points[i].value << ": |lambda| = " << radius);
    (q.at("stable").get<bool>() ? stable : unstable)++;
  }
  BOOST_TEST(stable > 0);
  BOOST_TEST(unstable > 0);
  BOOST_TEST(j.at("ends").size() == b.ends.size());
  // Labels as AUTO's: the ends EP1 and EP2 at the first and last points, the fold LP1 between,
  // where the parameter turns back (both neighbours on one side of it).
  BOOST_REQUIRE(j.at("labels").size() == 3u);
  BOOST_TEST(j.at("labels")[0].at("label") == "EP1");
  BOOST_TEST(j.at("labels")[0].at("point") == 0);
  BOOST_TEST(j.at("labels")[0].at("event") == std::string(event_kind_name(b.end(Direction::down)->event.kind)));
  BOOST_TEST(j.at("labels")[1].at("label") == "LP1");
  BOOST_TEST(j.at("labels")[1].at("event") == "fold");
  BOOST_TEST(j.at("labels")[2].at("label") == "EP2");
  BOOST_TEST(j.at("labels")[2].at("event").is_null());  // the start: continued down only
  BOOST_TEST(j.at("labels")[2].at("point").get<std::size_t>() == b.points.size() - 1);
  const std::size_t lp = j.at("labels")[1].at("point").get<std::size_t>();
  BOOST_REQUIRE((lp > 0 && lp + 1 < b.points.size()));
  const double v = b.points[lp].value;
  BOOST_TEST(((b.points[lp - 1].value - v) * (b.points[lp + 1].value - v) > 0.0), "not a turning point: " << b.points[lp - 1].value << ", " << v << ", " << b.points[lp + 1].value);
  for (const auto& l : j.at("labels")) {
    const BranchPoint& q = b.points[l.at("point").get<std::size_t>()];
    BOOST_TEST(l.at("value").get<double>() == q.value);
    BOOST_TEST(l.at("unknowns").get<std::vector<double>>() == std::vector<double>(q.unknowns.begin(), q.unknowns.end()));
    BOOST_TEST(j.at("points")[l.at("point").get<std::size_t>()].at("label") == l.at("label"));
  }
  std::ostringstream csv;
  write_branch_csv(csv, b);
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);  // the header first: the provenance is written beside the file
  BOOST_TEST(line == "omega,stable,abs_l1,abs_l2,re_l1,re_l2,map0,x0,phase0,map1,x1,phase1,map2,x2,phase2,period,max_x,max_v,amplitude,max_force,dissipated,stick_fraction,label");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    std::getline(row, cell, ',');
    BOOST_TEST(std::abs(std::stod(cell) - b.points[rows].value) <= 1e-14 * std::abs(b.points[rows].value));
    std::getline(row, cell, ',');
    BOOST_TEST((cell == "1") == b.points[rows].stability.stable);
    const std::string label = line.substr(line.rfind(',') + 1);
    const nlohmann::json& q = j.at("points")[rows];
    BOOST_TEST(label == (q.contains("label") ? q.at("label").get<std::string>() : ""), "row " << rows);
    ++rows;
  }
  BOOST_TEST(rows == b.points.size());
}

// A run file: a scene with the settings of continue, atlas and regions (examples/run/p201.toml).
// A branch read back from its JSON (what Python's stickslip.load returns) is the branch: the same
// values, switching displacements, eigenvalues and stability at every point, the labelled points'
// unknowns as solved, the same ends and events, and it writes the same document again.
BOOST_AUTO_TEST_CASE(a_branch_reads_back_from_its_json) {
  Parameters p = Parameters::paper();  // the fold of the test above: stable and unstable points, an LP label
  p.domain[1].d = -0.3;
  p.A0 = 20.0;
  p.set(Param::b, 3.0);
  p.omega = 2.0;
  const Branch b = continue_branch(Structure::parse("201"), p, ContinuationOptions{.direction = Direction::down, .lower_bound = 0.3});
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  const nlohmann::json j = nlohmann::json::parse(branch_json(b).dump());  // through the text, as from a file
  const Branch r = branch_from_json(j, j);
  BOOST_TEST(r.ok());
  BOOST_TEST((r.structure == b.structure && r.param == b.param && r.start == b.start));
  BOOST_REQUIRE(r.points.size() == b.points.size());
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const BranchPoint &q = r.points[i], &o = b.points[i];
    BOOST_TEST(q.value == o.value);
    BOOST_TEST(q.stability.stable == o.stability.stable);
    BOOST_TEST(q.stability.count == o.stability.count);
    for (int e = 0; e < o.stability.count; ++e) BOOST_TEST(q.stability.eigenvalues[e] == o.stability.eigenvalues[e]);
    for (std::size_t k = 0; k < b.structure.size(); ++k) {
      BOOST_TEST(q.unknowns[2 * k] == o.unknowns[2 * k]);
      BOOST_TEST(reduced_phase(q.unknowns[2 * k + 1]) == reduced_phase(o.unknowns[2 * k + 1]), 1e-12);
    }
  }
  for (const auto& l : j.at("labels")) {
    const std::size_t i = l.at("point").get<std::size_t>();
    BOOST_TEST(r.points[i].unknowns == b.points[i].unknowns);
    BOOST_TEST(r.points[i].bifurcation == b.points[i].bifurcation);
  }
  BOOST_REQUIRE(r.ends.size() == b.ends.size());
  for (std::size_t e = 0; e < b.ends.size(); ++e) {
    BOOST_TEST((r.ends[e].direction == b.ends[e].direction && r.ends[e].cause == b.ends[e].cause));
    BOOST_TEST(end_name(r.ends[e]) == end_name(b.ends[e]));
    BOOST_TEST(r.ends[e].event.value == b.ends[e].event.value);
  }
  BOOST_TEST(r.unstable == b.unstable);
  const nlohmann::json again = branch_json(r);
  for (const char* key : {"structure", "range", "ends", "events", "unstable", "labels"}) BOOST_TEST(again.at(key) == j.at(key), key);
  BOOST_CHECK_THROW(branch_from_json(nlohmann::json{{"structure", "201"}}, nlohmann::json::object()), InputError);
}

BOOST_AUTO_TEST_CASE(a_run_file_holds_each_commands_settings_and_round_trips) {
  const Scene s = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/run/p201.toml");
  BOOST_REQUIRE(s.continuation.has_value());
  BOOST_TEST((s.continuation->param == Param::omega));
  BOOST_TEST((s.continuation->direction == Direction::both));
  BOOST_TEST(!s.continuation->to.has_value());
  const ContinueRun c = continue_run(s);
  BOOST_TEST(c.structure.str() == "201");
  BOOST_TEST(c.params.omega == 52.6);  // the start is the scene's own omega
  BOOST_TEST(c.options.tolerance == 1e-10);
  BOOST_TEST(!c.options.lower_bound.has_value());
  const AtlasRun a = atlas_run(s);
  BOOST_TEST(a.range.first == 50.0);
  BOOST_TEST(a.range.second == 85.0);
  BOOST_TEST(a.options.max_word == 24u);
  BOOST_TEST(!a.start.has_value());
  const RegionsRun r = regions_run(s);
  BOOST_TEST((r.options.window.y == Param::A0));
  BOOST_TEST(r.options.window.x1 == 90.0);
  BOOST_TEST(r.options.lines == 4);
  BOOST_TEST(r.options.check_points == RegionsOptions{}.check_points);  // not in the file: the default
  // Written and read back: the same settings, the same text.
  const Scene back = parse_scene(scene_toml(s), "back");
  BOOST_TEST(scene_toml(back) == scene_toml(s));
  BOOST_TEST(scene_toml(s).find("[continue]") != std::string::npos);
  BOOST_TEST(scene_toml(s).find("xrange = [ 40.0, 90.0 ]") != std::string::npos, scene_toml(s));
}

BOOST_AUTO_TEST_CASE(a_run_files_branch_is_the_branch_of_its_settings) {
  // The run file's branch against continue_branch given the same settings by hand.
  Scene s = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/run/p201.toml");
  s.continuation->to = 70.0;
  const ContinueRun c = continue_run(s);
  BOOST_TEST(*c.options.upper_bound == 70.0);
  const Branch from_file = continue_branch(c.structure, c.params, c.options, c.seed);
  Parameters p = Parameters::paper();
  p.omega = 52.6;
  const Branch by_hand = continue_branch(Structure::parse("201"), p, ContinuationOptions{.upper_bound = 70.0});
  BOOST_REQUIRE(from_file.ok());
  BOOST_REQUIRE(by_hand.ok());
  BOOST_TEST(from_file.points.size() == by_hand.points.size());
  const BranchEnd* up = from_file.end(Direction::up);
  BOOST_REQUIRE(up);
  BOOST_TEST((up->event.kind == EventKind::range_end));
  BOOST_TEST(std::abs(up->event.value - 70.0) <= 1e-10);  // the bound, located
  BOOST_TEST(up->event.value == by_hand.end(Direction::up)->event.value);
  BOOST_TEST(from_file.end(Direction::down)->event.value == by_hand.end(Direction::down)->event.value);
}

BOOST_AUTO_TEST_CASE(out_of_range_run_file_values_name_file_and_line_on_one_line) {
  // Ranges were checked only when the run was built, and said no file or line; an array of
  // tables printed over three lines.
  auto message = [](const std::string& text) -> std::string {
    try {
      parse_scene(text, "run.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  auto fails = [&](const std::string& text, std::initializer_list<const char*> fragments) {
    const std::string m = message(text);
    BOOST_TEST(m.find('\n') == std::string::npos, m);
    for (const char* f : fragments) BOOST_TEST(m.find(f) != std::string::npos, "'" << f << "' not in " << m);
  };
  fails("[atlas]\nfrom = 1\nto = 2\nmax_word = 0\n", {"run.toml:4", "max_word = 0", "[1, 512]"});
  fails("[atlas]\nmax_word = 600\n", {"run.toml:2", "max_word = 600", "[1, 512]"});
  fails("[regions]\nlines = 500\n", {"run.toml:2", "lines = 500", "[0, 200]"});
  fails("[regions]\ncolumns = 201\n", {"run.toml:2", "columns = 201", "[0, 200]"});
  fails("[regions]\ncheck = 2000000\n", {"run.toml:2", "check = 2000000", "[0, 1e6]"});
  fails("[regions]\nxrange = [2, 1]\n", {"run.toml:2", "xrange", "low < high"});
  fails("[[parameters]]\nomega = 3\n[[parameters]]\nomega = 4\n", {"run.toml:1", "[parameters] must be a table"});
}

BOOST_AUTO_TEST_CASE(bad_run_files_name_the_line_the_key_and_what_is_allowed) {
  auto fails = [](const std::string& text, std::initializer_list<const char*> fragments) {
    try {
      const Scene s = parse_scene(text, "run.toml");
      if (s.continuation) continue_run(s);
      if (s.atlas) atlas_run(s);
      if (s.regions) regions_run(s);
      BOOST_FAIL("accepted: " << text);
    } catch (const InputError& e) {
      for (const char* f : fragments) BOOST_TEST(std::string(e.what()).find(f) != std::string::npos, "'" << f << "' not in " << e.what());
    }
  };
  const std::string orbit = "[orbit]\nstructure = \"201\"\n";
  fails(orbit + "[continue]\nfrom = 4\n", {"run.toml:4", "unknown key 'from' in [continue]", "allowed: param, to, direction, tol, solver",
                                           "the start is the continued parameter's value in [parameters]"});
  fails(orbit + "[continue]\ntol = \"small\"\n", {"run.toml:4", "[continue] tol = 'small' must be a number"});
  fails(orbit + "[continue]\ndirection = \"sideways\"\n", {"run.toml:4", "direction = \"sideways\" must be one of \"up\", \"down\", \"both\""});
  fails(orbit + "[continue]\nparam = \"zeta\"\n", {"run.toml:4", "param = \"zeta\" is not a parameter; allowed: V, A0, omega"});
  fails(orbit + "[continue]\nsolver = \"gauss\"\n", {"solver = \"gauss\" must be one of \"newton\", \"ceres\""});
  fails("continue = 3\n" + orbit, {"run.toml:1", "[continue] must be a table"});
  fails(orbit + "[continue]\nto = 4\n", {"to = 4 must differ from the start omega = 4"});
  fails(orbit + "[continue]\nto = 3\ndirection = \"up\"\n", {"to = 3 lies below the start omega = 4", "against direction up"});
  fails(orbit + "[continue]\ntol = 0.0\n", {"continue:", "event tolerance 0 must be in (0, 1)"});
  fails("[continue]\ntol = 1e-8\n", {"names no structure", "[orbit] structure"});
  fails("[atlas]\nfrom = 1\n", {"atlas:", "from and to"});
  fails("[atlas]\nfrom = 1\nto = 2\nmax_word = 1.5\n", {"run.toml:4", "[atlas] max_word = 1.5 must be a whole number"});
  fails("[atlas]\nfrom = 1\nto = 2\nmax_word = 0\n", {"atlas:", "maximum word length must be in [1, 512]"});
  fails("[regions]\ny = \"A0\"\nxrange = [1]\nyrange = [1, 2]\n", {"run.toml:3", "xrange = [ 1 ] must be an array [low, high] of two numbers"});
  fails("[regions]\ny = \"A0\"\nxrange = [1, 2]\n", {"regions:", "y, xrange and yrange"});
  fails("[regions]\ny = \"A0\"\nxrange = [1, 2]\nyrange = [1, 2]\nlines = -1\n", {"run.toml:5", "lines = -1 must be a whole number >= 0"});
  fails("[regions]\nwindow = 3\n", {"run.toml:2", "unknown key 'window' in [regions]", "allowed: x, y, xrange, yrange, lines, columns, check, seed"});
}
