// The program end to end: exit statuses, the one-line messages for bad input, JSON output, and
// the examples' expected results.
#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>
#include <array>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <iomanip>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include "cli_runner.hpp"

using namespace stickslip::testing;

namespace {
// A CSV the program wrote without its '#' provenance lines (which every one opens with).
std::string csv_body(const std::string& text) {
  std::size_t at = 0;
  while (at < text.size() && text[at] == '#') at = text.find('\n', at) + 1;
  return text.substr(at);
}
// Bad input: exit 2, exactly one line on stderr that contains every expected fragment.
void expect_bad(const std::string& args, std::initializer_list<const char*> fragments) {
  const Run r = run_cli(args);
  BOOST_TEST(r.status == 2, args << ": status " << r.status << ", stderr " << r.err);
  BOOST_TEST(lines(r.err) == 1, args << ": " << r.err);
  for (const char* f : fragments) BOOST_TEST(r.err.find(f) != std::string::npos, args << ": '" << f << "' not in " << r.err);
}
}  // namespace

BOOST_AUTO_TEST_CASE(bad_parameters_exit_2_naming_the_value) {
  expect_bad("simulate --omega -1", {"omega = -1", "> 0"});
  expect_bad("simulate --omega 0", {"omega = 0", "> 0"});
  expect_bad("simulate --omega nan", {"omega = nan", "finite"});
  expect_bad("simulate --A0 inf", {"A0 = inf", "finite"});
  expect_bad("simulate --omega abc", {"--omega", "abc", "number"});
  expect_bad("simulate --c1 0", {"c1 = 0", "> 0"});
  expect_bad("simulate --b -1", {"F2 - F1", "= 0", "> 0", "repel"});  // b1 - b2 + 2(d1 - d2)V = -2 + 2
  expect_bad("simulate --foo 3", {"--foo"});
  expect_bad("atlas --from 1 --to 2 --param zz", {"--param zz is not a parameter", "allowed: V, A0, omega"});
  expect_bad("regions --y zz --xrange 1,2 --yrange 1,2", {"--y zz is not a parameter", "allowed: V, A0, omega"});
  expect_bad("bogus", {"unknown command \"bogus\"", "simulate, solve, continue, atlas, sweep, regions"});
  expect_bad("", {"a command is required", "simulate"});
  expect_bad("continue --structure 201 --param b --from 52.6 --to 31 --direction up", {"to = 31", "below the start b = 52.6", "direction up"});
  expect_bad("simulate --periods 0", {"periods = 0"});
  expect_bad("solve --structure '(02)^2 0x1' --omega 1.35", {"(02)^2 0x1", "unexpected 'x' at column 9"});
  expect_bad("solve --structure '(02' --omega 1.35", {"unbalanced parentheses"});
  expect_bad("solve --structure '(20)^0' --omega 1.35", {"exponent at column 6"});
  expect_bad("solve --structure 00 --omega 1.35", {"stick"});
  expect_bad("solve --omega 1.35", {"--structure is required"});
  expect_bad("solve --structure 21 --solver gauss", {"--solver", "gauss"});
  expect_bad("solve --structure 21 --guess 1", {"--guess"});
  expect_bad("simulate --scene /nonexistent.toml", {"--scene", "/nonexistent.toml"});
  expect_bad("continue --structure 201", {"--from"});
  expect_bad("continue --structure 201 --from 52.6 --param speed", {"--param speed", "allowed"});
  expect_bad("continue --structure 201 --from 52.6 --tol 0", {"--tol 0", "(0, 1)"});
  expect_bad("continue --structure 201 --from 52.6 --to 52.6", {"to = 52.6 must differ from the start omega = 52.6"});
  expect_bad("continue --structure 201 --from -1", {"omega = -1"});
  expect_bad("continue --structure 201 --from 52.6 --direction sideways", {"--direction", "sideways"});
  expect_bad("continue --structure 201 --from 4 --omega 7", {"--omega 7 conflicts with --param omega --from 4", "leave out --omega"});
  expect_bad("atlas --from 2 --to 1", {"from", "to"});
  expect_bad("atlas --from 0 --to 3", {"omega = 0"});
  expect_bad("atlas --from 1 --to 3 --max-word 0", {"--max-word"});
  expect_bad("sweep --from 1 --to 3 --points 0", {"--points 0"});
  expect_bad("sweep --from 1 --to 3 --threads -2", {"--threads -2"});
  expect_bad("sweep --from 1 --to nan", {"range"});
  expect_bad("regions --y A0 --xrange 3,1 --yrange 40,200", {"--xrange 3,1", "low < high"});
  expect_bad("regions --y A0 --xrange 0.5 --yrange 40,200", {"--xrange", "2 required"});
  expect_bad("regions --y A0 --xrange 0.5,3,4 --yrange 40,200", {"--xrange", "2 required"});
  expect_bad("regions --y A0 --xrange 0.5,x --yrange 40,200", {"--xrange", "\"x\" is not a number"});
  expect_bad("regions --y A0 --xrange 0.5,3 --yrange 40,nan", {"--yrange 40,nan", "finite"});
  expect_bad("regions --y omega --xrange 0.5,3 --yrange 1,2", {"both omega", "different"});
  expect_bad("regions --y speed --xrange 0.5,3 --yrange 1,2", {"--y speed", "allowed"});
  expect_bad("regions --y A0 --xrange -1,3 --yrange 40,200", {"omega = -1", "> 0"});
  expect_bad("regions --y b --xrange 0.5,3 --yrange -5,10", {"F2 - F1"});
  expect_bad("regions --y A0 --xrange 0.5,3 --yrange 40,200 --check -3", {"--check -3"});
  expect_bad("regions --y A0 --xrange 0.5,3 --yrange 40,200 --lines 1000", {"--lines 1000"});
  expect_bad("regions --xrange 0.5,3 --yrange 40,200", {"--y is required"});
}

BOOST_AUTO_TEST_CASE(regions_end_to_end, *boost::unit_test::label("slow")) {
  // Fig. 16(b)'s detail window: curves as JSON and CSV, the map as PNG, a small check.
  const auto dir = std::filesystem::temp_directory_path() / "stickslip_regions_test";
  std::filesystem::create_directories(dir);
  const auto png = dir / "map.png", csv = dir / "curves.csv";
  const Run r = run_cli("regions --y b --xrange 0.5,3 --yrange 10,50 --check 40 --json --plot " + png.string() + " --csv " + csv.string());
  BOOST_TEST(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["x"] == "omega");
  BOOST_TEST(j["y"] == "b");
  BOOST_TEST(j["curves"].size() > 20u);
  for (const auto& c : j["curves"]) {
    BOOST_TEST(c["between"].size() == 2u);
    BOOST_TEST(c["points"].size() >= 1u);
  }
  BOOST_TEST(j["regions"].size() > 5u);
  BOOST_TEST(j["check"]["points"] == 40);
  BOOST_TEST(j["check"]["agree"].get<int>() >= 39);
  BOOST_TEST(std::filesystem::file_size(png) > 10000u);
  BOOST_TEST(std::filesystem::file_size(csv) > 1000u);
}

BOOST_AUTO_TEST_CASE(atlas_and_sweep_end_to_end, *boost::unit_test::label("slow")) {
  const auto dir = std::filesystem::temp_directory_path() / "stickslip-test-atlas";
  std::filesystem::create_directories(dir);
  const Run r = run_cli("atlas --from 0.536 --to 90.33 --json --markdown " + (dir / "t.md").string() + " --csv " +
                        (dir / "t.csv").string() + " --plot " + dir.string() + " --compare " +
                        std::string(STICKSLIP_REFERENCE_DIR) + "/table1.csv");
  BOOST_TEST(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["branches"].size() == 15u);
  BOOST_TEST(j["param"] == "omega");
  for (const char* f : {"fig12.png", "fig13.png", "fig14.png", "t.md", "t.csv"})
    BOOST_TEST(std::filesystem::exists(dir / f), f);
  const std::string md = slurp(dir / "t.md");
  BOOST_TEST(md.find("| P_{21} | 1 | (3.539992638, 52.59774936)") != std::string::npos, md.substr(0, 600));
  BOOST_TEST(md.find("Against the paper's Table 1") != std::string::npos);
  std::filesystem::remove_all(dir);
  const Run s = run_cli("sweep --from 1 --to 5 --points 50 --json");
  BOOST_TEST(s.status == 0, s.err);
  const auto k = nlohmann::json::parse(s.out);
  BOOST_TEST(k["samples"].size() == 50u);
  BOOST_TEST(k["samples"][49]["structure"] == "21");
}

BOOST_AUTO_TEST_CASE(continue_reports_both_ends) {
  const Run r = run_cli("continue --structure 201 --from 52.6 --json");
  BOOST_TEST(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["structure"] == "201");
  BOOST_TEST(j["param"] == "omega");
  BOOST_REQUIRE(j["ends"].size() == 2u);
  BOOST_TEST(j["ends"][0]["direction"] != j["ends"][1]["direction"]);  // one end each way
  for (const auto& e : j["ends"]) {
    if (e["direction"] == "down") {
      BOOST_TEST(e["event"] == "stick-vanishing");
      BOOST_TEST(e["next_structure"] == "21");
      BOOST_TEST(std::abs(e["value"].get<double>() - 52.59774936) < 1e-7);
    } else {
      BOOST_TEST(e["event"] == "flight-vanishing");
      BOOST_TEST(e["next_structure"] == "20");
      BOOST_TEST(std::abs(e["value"].get<double>() - 80.21023258) < 1e-7);
    }
  }
  BOOST_TEST(j["points"].size() > 5u);
  const Run t = run_cli("continue --structure 201 --from 52.6");
  BOOST_TEST(t.out.find("stick-vanishing at omega = 52.5977493594") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("beyond: 20") != std::string::npos);
  // No orbit of the structure at the start: exit 1 with the reason.
  const Run u = run_cli("continue --structure 201 --from 20");
  BOOST_TEST(u.status == 1);
  BOOST_TEST(u.err.find("no admissible orbit of 201") != std::string::npos, u.err);
}

BOOST_AUTO_TEST_CASE(bad_scene_files_exit_2_naming_the_key) {
  const auto p = std::filesystem::temp_directory_path() / "stickslip-bad-scene.toml";
  {
    std::ofstream f(p);
    f << "[parameters]\nomega = 2.0\nmu = 3.0\n";
  }
  expect_bad("simulate --scene " + p.string(), {"unknown key 'mu'", "allowed"});
  {
    std::ofstream f(p);
    f << "[parameters]\nomega = 2.0\nfriction = 3.0\n";
  }
  expect_bad("simulate --scene " + p.string(), {":3:", "[parameters] friction = 3.0 must be a string in quotes"});
  {
    std::ofstream f(p);
    f << "[parameters]\nfriction = \"stribeck\"\n";
  }
  expect_bad("simulate --scene " + p.string(), {"friction = \"stribeck\" must be one of \"coulomb\", \"exponential\", \"rational\""});
  {
    std::ofstream f(p);
    f << "[parameters]\nomega = \"fast\"\n";
  }
  expect_bad("simulate --scene " + p.string(), {"omega = 'fast' must be a number"});
  {
    std::ofstream f(p);
    f << "[parameters\nomega = 2\n";
  }
  expect_bad("simulate --scene " + p.string(), {p.string().c_str()});
  {
    std::ofstream f(p);
    f << "[orbit]\nstructure = \"201\"\nperiods = 5000\n";
  }
  expect_bad("solve --scene " + p.string(), {(p.string() + ":3").c_str(), "periods = 5000", "1 to 4096"});
  {
    std::ofstream f(p);
    f << "[orbit]\nguess = [1, 2, 3]\n";
  }
  expect_bad("solve --structure 21 --scene " + p.string(), {(p.string() + ":2").c_str(), "guess = [ 1, 2, 3 ]", "[x, phase] of two numbers"});
  // A value out of range names its line, unless the command line overrides it (issue 26, item 19).
  {
    std::ofstream f(p);
    f << "[parameters]\nV = 1.0\nomega = -4\nb = 30\ns1 = 10\n";
  }
  expect_bad("simulate --scene " + p.string(), {(p.string() + ":3: [parameters] omega = -4 must be > 0").c_str()});
  expect_bad("simulate --omega 4 --scene " + p.string(), {(p.string() + ":5: [parameters] s1 = 10 must be >= b1 = 30").c_str()});
  const Run over = run_cli("simulate --omega -2 --scene " + p.string());
  BOOST_TEST(over.status == 2);
  BOOST_TEST(over.err.find(p.string()) == std::string::npos, over.err);
  std::filesystem::remove(p);
}

BOOST_AUTO_TEST_CASE(no_admissible_orbit_exits_1_with_what_the_simulator_sees) {
  const Run r = run_cli("solve --structure 2101 --omega 2.58 --A0 23.25 --b 3");
  BOOST_TEST(r.status == 1);
  BOOST_TEST(lines(r.err) == 1);
  BOOST_TEST(r.err.find("no admissible orbit of 2101 at omega = 2.58") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("the simulated steady state is 2(01)^2") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(json_is_one_document_without_nan) {
  for (const char* args : {"simulate --omega 4 --json", "solve --structure 201 --omega 70 --json",
                           "solve --structure 2101 --omega 2.58 --A0 23.25 --b 3 --json"}) {
    const Run r = run_cli(args);
    BOOST_TEST(r.out.find("NaN") == std::string::npos);
    BOOST_TEST(!std::regex_search(r.out, std::regex("[^a-z]nan[^a-z]")));  // a word: "provenance" holds the letters
    const auto j = nlohmann::json::parse(r.out);  // throws if not exactly one document
    BOOST_TEST(j.is_object(), args);
  }
  const auto j = nlohmann::json::parse(run_cli("simulate --omega 4 --json").out);
  BOOST_TEST(j["structure"] == "21");
  BOOST_TEST(j["periods"] == 1);
  BOOST_TEST(j["points"].size() == 2u);
  for (const auto& p : j["points"]) BOOST_TEST((p["phase"].get<double>() >= 0.0 && p["phase"].get<double>() < 2 * M_PI));
}

BOOST_AUTO_TEST_CASE(the_examples_reproduce_their_expected_orbits) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(STICKSLIP_EXAMPLES_DIR) + "/table2")) {
    if (e.path().extension() != ".toml") continue;
    auto expected_path = e.path();
    expected_path.replace_extension(".expected.json");
    const auto expected = nlohmann::json::parse(slurp(expected_path));
    const Run r = run_cli("solve --scene " + e.path().string() + " --json");
    BOOST_TEST(r.status == 0, e.path() << ": " << r.err);
    const auto got = nlohmann::json::parse(r.out);
    BOOST_TEST(got["structure"] == expected["structure"], e.path());
    BOOST_TEST(got["admissible"] == expected["admissible"]);
    BOOST_TEST(got["stable"] == expected["stable"]);
    BOOST_REQUIRE(got["points"].size() == expected["points"].size());
    for (std::size_t k = 0; k < got["points"].size(); ++k) {
      BOOST_TEST(got["points"][k]["map"] == expected["points"][k]["map"]);
      BOOST_TEST(std::abs(got["points"][k]["x"].get<double>() - expected["points"][k]["x"].get<double>()) <= 1e-9, e.path());
      BOOST_TEST(std::abs(got["points"][k]["phase"].get<double>() - expected["points"][k]["phase"].get<double>()) <= 1e-9, e.path());
    }
    // The expected orbit is the simulator's too: started at its first stick point, the simulation
    // settles on the same structure through the same switching points (up to rotation; the
    // expected points are printed to 1e-10).
    const auto& pts = expected["points"];
    std::size_t k0 = 0;  // a stick start if there is one (a flight after a stick starts tangentially)
    while (k0 < pts.size() && pts[k0]["map"] != 0) ++k0;
    if (k0 == pts.size()) k0 = 0;
    auto exact = [](double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      return std::string(buf);
    };
    const Run sim = run_cli("simulate --scene " + e.path().string() + " --x0 " + exact(pts[k0]["x"].get<double>()) +
                            " --phase0 " + exact(pts[k0]["phase"].get<double>()) + " --periods 200 --json");
    BOOST_REQUIRE(sim.status == 0);
    const auto sj = nlohmann::json::parse(sim.out);
    BOOST_TEST(sj["structure"] == expected["structure"], e.path() << ": the simulator settles on " << sj["structure"]);
    for (const auto& q : pts) {
      double best = INFINITY;
      for (const auto& w : sj["points"]) {
        const double dphi = std::remainder(w["phase"].get<double>() - q["phase"].get<double>(), 2.0 * M_PI);
        best = std::min(best, std::max(std::abs(w["x"].get<double>() - q["x"].get<double>()), std::abs(dphi)));
      }
      BOOST_TEST(best <= 1e-8, e.path() << ": expected point (" << q["x"] << ", " << q["phase"] << ") is " << best << " from the simulation");
    }
    ++n;
  }
  BOOST_TEST(n == 12);
}

BOOST_AUTO_TEST_CASE(continue_writes_its_plot_and_csv) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto png = dir / "stickslip-test-cont.png", csv = dir / "stickslip-test-cont.csv";
  const Run r = run_cli("continue --structure 21 --from 4 --plot " + png.string() + " --csv " + csv.string());
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(std::filesystem::file_size(png) > 10000u);
  BOOST_TEST(csv_body(slurp(csv)).rfind("omega,stable,abs_l1,abs_l2,re_l1,re_l2,map0,x0,phase0,map1,x1,phase1,period,max_x,max_v,amplitude,max_force,dissipated,stick_fraction,label\n", 0) == 0u);
  std::filesystem::remove(png);
  std::filesystem::remove(csv);
}

BOOST_AUTO_TEST_CASE(plots_and_csv_are_written) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto png = dir / "stickslip-test-sim.png", csv = dir / "stickslip-test-sim.csv";
  const Run r = run_cli("simulate --omega 1.35 --periods 50 --plot " + png.string() + " --csv " + csv.string());
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(std::filesystem::file_size(png) > 10000u);
  BOOST_TEST(csv_body(slurp(csv)).rfind("t,x,y,F1,F2,map\n", 0) == 0u);
  // The exit forces at the ends of sticks are zero up to rounding: they print as 0, never as -0.
  BOOST_TEST(r.out.find("      0.000000") != std::string::npos, r.out);
  BOOST_TEST(r.out.find("-0.000000") == std::string::npos, r.out);
  std::filesystem::remove(png);
  std::filesystem::remove(csv);
}

// ---- Hostile input, output and long runs (issue 12, items 10-16) ----

BOOST_AUTO_TEST_CASE(hostile_numbers_and_flags_exit_2_naming_what_was_typed) {
  // Empty numbers used to be read as 0; spaces were accepted before a number but not after it;
  // 1e400 became inf; a huge whole number was "a number is required".
  for (const char* flag : {"--A0", "--V", "--x0", "--b", "--periods"})
    expect_bad(std::string("simulate ") + flag + " ''", {flag, "\"\" (empty) is not a number"});
  expect_bad("simulate --omega ' 4'", {"--omega", "\" 4\"", "spaces"});
  expect_bad("simulate --omega '4 '", {"--omega", "\"4 \"", "spaces"});
  expect_bad("simulate --omega 4x", {"--omega", "\"4x\" is not a number"});
  expect_bad("simulate --omega 1e400", {"--omega", "\"1e400\"", "outside the range of double precision"});
  expect_bad("sweep --from 1 --to 2 --points 99999999999", {"--points", "\"99999999999\" is out of range", "whole number"});
  expect_bad("sweep --from 1 --to 2 --points 2.5", {"--points", "\"2.5\" is not a whole number"});
  expect_bad("regions --y A0 --xrange 1,3 --yrange 10, --check 5", {"--yrange"});
  // Conflicting flags used to be resolved silently (--b dropped --b1).
  expect_bad("simulate --b 10 --b1 20", {"--b 10", "--b1 20", "cannot be combined"});
  expect_bad("simulate --b2 -20 --b 10", {"--b 10", "--b2 -20", "cannot be combined"});
  expect_bad("regions --x b1 --y b --xrange 1,2 --yrange 1,2", {"--x b1", "--y b", "same parameter"});
  expect_bad("regions --y A0 --A0 50 --xrange 1,3 --yrange 10,30", {"--A0 50", "--y A0"});
  expect_bad("continue --structure 21 --from 4 --omega 7", {"--omega 7", "--param omega --from 4"});
  expect_bad("atlas --from 1 --to 2 --omega 3", {"--omega 3", "--param omega"});
  expect_bad("sweep --from 1 --to 2 --param b --b1 3", {"--b1 3", "--param b"});
  // Nothing to map, or nothing that can be mapped, is said at once.
  expect_bad("regions --y A0 --xrange 1,3 --yrange 10,30 --lines 0 --columns 0", {"--lines 0", "--columns 0", "nothing to map"});
  expect_bad("regions --y A0 --xrange 1,3 --yrange 10,30 --threads -1", {"--threads -1", "[0, 1024]"});
  expect_bad("atlas --from 1 --to 2 --structure '(21)^300'", {"(21)^300", "600 maps", "max word = 24"});
  // Magnitudes that overflow are refused (they used to end in "a degenerate tangency").
  expect_bad("atlas --from 1 --to 10 --A0 1e200", {"A0 = 1e+200", "overflow double precision"});
  expect_bad("simulate --A0 1e200", {"A0 = 1e+200", "overflow double precision"});
  expect_bad("simulate --x0 1e308", {"x0 = 1e+308", "overflow double precision"});
  expect_bad("simulate --omega 1e-12", {"omega = 1e-12", "steps", "fewer periods"});
  // Issue 26 item 17: no dense output is no --samples 0; a run of hours is refused, naming the
  // value, the work and the bound (2.75e10 steps at Ω = 1e-6, some 3.8 hours).
  expect_bad("simulate --samples 0", {"--samples 0", "[1, 100000]"});
  expect_bad("simulate --omega 1e-6", {"omega = 1e-06", "2.75e+10 steps", "at most 1e+09"});
  expect_bad("simulate --phase0 1e12", {"phase0 = 1e+12", "within ±1e9"});
  // Work that cannot be bounded is refused: an atlas whose end simulations alone exceed its
  // budget (one at Ω = 1e-6 takes 2.75e10 steps, some 4 hours), a sweep of day-long simulations.
  expect_bad("atlas --from 1e-300 --to 1", {"omega = 1e-06", "2.75e+10 steps", "budget"});
  expect_bad("sweep --from 1e-5 --to 1e-4 --points 200", {"200 simulations", "steps", "at most 1e+11"});
  // A scene that exists but is not TOML: the parse error with its line, not "could not be opened".
  expect_bad("simulate --scene /proc/self/status", {"scene /proc/self/status:1:", "expected"});
}

BOOST_AUTO_TEST_CASE(wrong_typed_scene_keys_exit_2) {
  // `guess = 5` and `name = 5` used to be ignored silently.
  const auto p = std::filesystem::temp_directory_path() / "stickslip-typed-scene.toml";
  auto scene_with = [&](const std::string& text) {
    std::ofstream f(p);
    f << text;
  };
  scene_with("[orbit]\nstructure = \"21\"\nguess = 5\n");
  expect_bad("solve --scene " + p.string(), {(p.string() + ":3").c_str(), "[orbit] guess = 5", "[x, phase] of two numbers"});
  scene_with("name = 5\n");
  expect_bad("simulate --scene " + p.string(), {(p.string() + ":1").c_str(), "name = 5", "a string"});
  scene_with("[orbit]\nstructure = 201\n");
  expect_bad("solve --scene " + p.string(), {"[orbit] structure = 201", "a string"});
  scene_with("parameters = 5\n");
  expect_bad("simulate --scene " + p.string(), {"[parameters] must be a table"});
  scene_with("[initial]\nx0 = \"left\"\n");
  expect_bad("simulate --scene " + p.string(), {"[initial] x0 = 'left'", "a number"});
  scene_with("[orbit]\nperiods = 1.5\n");
  expect_bad("solve --structure 21 --scene " + p.string(), {"[orbit] periods = 1.5", "a whole number"});
  scene_with("[parameters]\nb = 10\nb1 = 20\n");
  expect_bad("simulate --scene " + p.string(), {"b sets b1 = b and b2 = -b", "b1"});
  std::filesystem::remove(p);
  expect_bad("simulate --scene " + std::filesystem::temp_directory_path().string(), {"--scene"});
  // A FIFO would block the read for ever.
  const auto fifo = std::filesystem::temp_directory_path() / "stickslip-scene-fifo";
  std::filesystem::remove(fifo);
  BOOST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  expect_bad("simulate --scene " + fifo.string(), {fifo.string().c_str(), "not a regular file"});
  std::filesystem::remove(fifo);
}

BOOST_AUTO_TEST_CASE(write_failures_exit_1_naming_the_file) {
  // Every output used to be written unchecked: --csv /dev/full exited 0 in every command.
  for (const char* args : {"simulate --periods 20 --csv /dev/full", "simulate --periods 20 --plot /dev/full",
                           "sweep --from 1 --to 2 --points 5 --csv /dev/full", "continue --structure 21 --from 4 --csv /dev/full",
                           "atlas --from 3 --to 5 --csv /dev/full", "atlas --from 3 --to 5 --markdown /dev/full",
                           "regions --y A0 --xrange 3,5 --yrange 80,90 --lines 1 --columns 0 --csv /dev/full"}) {
    const Run r = run_cli(args);
    BOOST_TEST(r.status == 1, args << ": status " << r.status);
    BOOST_TEST(r.err.find("cannot write /dev/full: No space left on device") != std::string::npos, args << ": " << r.err);
  }
  for (const char* args : {"simulate --periods 20 --json", "simulate --periods 20", "solve --structure 21 --json",
                           "sweep --from 1 --to 2 --points 5 --json", "atlas --from 3 --to 5 --json"}) {
    const Run r = run_cli_to(args, "/dev/full");
    BOOST_TEST(r.status == 1, args << " > /dev/full: status " << r.status);
    BOOST_TEST(r.err.find("cannot write stdout: No space left on device") != std::string::npos, args << ": " << r.err);
  }
  const Run d = run_cli("simulate --periods 20 --csv " + std::filesystem::temp_directory_path().string());
  BOOST_TEST(d.status == 1);
  BOOST_TEST(d.err.find("is a directory") != std::string::npos, d.err);
  // A complete write replaces the file and leaves no temporary behind.
  const auto dir = std::filesystem::temp_directory_path() / "stickslip-atomic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Run ok = run_cli("sweep --from 1 --to 2 --points 5 --csv " + (dir / "s.csv").string());
  BOOST_TEST(ok.status == 0, ok.err);
  BOOST_TEST(csv_body(slurp(dir / "s.csv")).rfind("omega,structure,N,map,x,phase\n", 0) == 0u);
  // The CSV and its provenance beside it, no temporary.
  BOOST_TEST(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 2);
  BOOST_TEST(std::filesystem::is_regular_file(dir / "s.csv.provenance.json"));
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(accuracy_statements_name_what_limits_them) {
  // "located to 0" (a bracket closed to rounding) and "located to 2.1e-14" on a numeric flow at
  // rtol 1e-6 for an end 1.8e-5 off; an orbit found inadmissible at rtol 1e-5 said nothing of rtol.
  const std::string models = std::string(STICKSLIP_EXAMPLES_DIR) + "/models/stribeck-exponential.toml";
  const std::string belt = std::string(STICKSLIP_EXAMPLES_DIR) + "/self-excited/exponential-belt.toml";
  const Run sl = run_cli("sliding --scene " + belt + " --param V --from 0.2 --to 3 --points 41");
  BOOST_TEST(sl.status == 0, sl.err);
  BOOST_TEST(sl.out.find("located to 0") == std::string::npos, sl.out);
  BOOST_TEST(sl.out.find("located to < ") != std::string::npos, sl.out);
  const Run br = run_cli("continue --scene " + models + " --structure 21 --from 4 --rtol 1e-6");
  BOOST_TEST(br.status == 0, br.err);
  BOOST_TEST(br.out.find("re-located at rtol 1e-09 the end moves by") != std::string::npos, br.out);
  const Run loose = run_cli("solve --scene " + models + " --rtol 1e-5");
  BOOST_TEST(loose.status == 1);
  BOOST_TEST(loose.err.find("rtol too loose") != std::string::npos, loose.err);
  // The paper's scene (exact flows) says only the bracket.
  const Run exact = run_cli("continue --structure 201 --from 52.6");
  BOOST_TEST(exact.out.find("limits it") == std::string::npos, exact.out);
}

BOOST_AUTO_TEST_CASE(nm_sliding_and_unforced_atlas_json_carry_provenance) {
  // These four documents had no "provenance", every other command's had.
  const std::string belt = std::string("--scene ") + STICKSLIP_EXAMPLES_DIR + "/self-excited/exponential-belt.toml";
  for (const std::string& args : std::vector<std::string>{"solve --structure NM --A0 90 --omega 100 --json", "solve --structure sliding " + belt + " --json",
                                 "sliding " + belt + " --param V --from 0.2 --to 3 --points 41 --json",
                                 "atlas " + belt + " --param V --from 0.2 --to 3 --json"}) {
    const Run r = run_cli(args);
    BOOST_TEST(r.status == 0, args << ": " << r.err);
    const auto j = nlohmann::json::parse(r.out, nullptr, false);
    BOOST_TEST((j.is_object() && j.contains("provenance") && j["provenance"]["program"] == "stickslip"), args);
  }
}

BOOST_AUTO_TEST_CASE(nothing_settled_exits_1_and_wide_numbers_keep_columns_apart) {
  // A sweep where no simulation settled exited 0; `simulate --A0 1e12` ran its columns together.
  const Run sw = run_cli("sweep --from 1 --to 2 --points 3 --periods 0.5");
  BOOST_TEST(sw.status == 1);
  BOOST_TEST(sw.err.find("none of the 3 simulations settled") != std::string::npos, sw.err);
  BOOST_TEST(lines(sw.err) == 1);
  const Run big = run_cli("simulate --A0 1e12");
  BOOST_TEST(big.status == 0, big.err);
  std::istringstream in(big.out);
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  P", 0) != 0) continue;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    BOOST_TEST(w.size() == 6u, line);  // map, x, phase, F1, F2, duration: each its own word
    for (std::size_t i = 1; i < w.size(); ++i) BOOST_TEST(std::isfinite(std::stod(w[i])), line);
    ++rows;
  }
  BOOST_TEST(rows >= 2);
}

BOOST_AUTO_TEST_CASE(help_names_the_program_and_the_guide_copies_it) {
  // "Usage:" printed the path the program was run by; the guide's copy lacked `sliding`.
  const Run r = run_cli("--help");
  BOOST_TEST(r.status == 0);
  BOOST_TEST(r.out.find("Usage: stickslip [OPTIONS] SUBCOMMAND\n") != std::string::npos, r.out);
  BOOST_TEST(run_cli("solve --help").out.find("Usage: stickslip solve [OPTIONS]") != std::string::npos);
  const std::string guide = slurp(std::string(STICKSLIP_EXAMPLES_DIR) + "/../docs/guide.md");
  const std::string mark = "$ stickslip --help\n";
  const std::size_t at = guide.find(mark);
  BOOST_REQUIRE(at != std::string::npos);
  const std::size_t from = at + mark.size(), to = guide.find("```", from);
  auto trimmed = [](std::string t) {  // the program ends with a blank line, the guide's block does not
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  };
  BOOST_TEST(trimmed(guide.substr(from, to - from)) == trimmed(r.out));
}

BOOST_AUTO_TEST_CASE(tolerances_and_whole_numbers_name_the_allowed_range) {
  // `solve --structure NM` used to take any --tol; a huge --points named the range of int.
  for (const char* tol : {"-1", "0", "nan", "1e-300", "1"})
    for (const char* s : {"NM", "21"})
      expect_bad(std::string("solve --structure ") + s + " --tol " + tol, {"--tol", tol, "1e-14"});
  expect_bad("sweep --from 1 --to 2 --points 99999999999", {"--points", "\"99999999999\"", "from 1 to 10000000"});
  expect_bad("sliding --param V --from 1 --to 2 --points 99999999999", {"--points", "from 2 to 1000000"});
  expect_bad("solve --structure 21 --periods 99999999999", {"--periods", "from 1 to 4096"});
  const Run nm = run_cli("solve --structure NM --A0 90 --omega 100 --tol 1e-10");
  BOOST_TEST(nm.status == 0, nm.err);
}

BOOST_AUTO_TEST_CASE(read_only_targets_are_refused_and_links_written_through) {
  // A mode-444 file used to be replaced (mode 644, exit 0), a symbolic link replaced by a file.
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / "stickslip-targets";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path locked = dir / "locked.csv", target = dir / "target.csv", link = dir / "link.csv";
  std::ofstream(locked) << "keep\n";
  fs::permissions(locked, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const Run r = run_cli("sweep --from 1 --to 2 --points 3 --csv " + locked.string());
  BOOST_TEST(r.status == 1);
  BOOST_TEST(r.err == "stickslip: cannot write " + locked.string() + ": it is read-only\n");
  BOOST_TEST(slurp(locked) == "keep\n");
  BOOST_TEST(((fs::status(locked).permissions() & fs::perms::owner_write) == fs::perms::none));
  std::ofstream(target) << "old\n";
  fs::create_symlink(target.filename(), link);  // relative, as `ln -s target.csv link.csv` makes it
  const Run w = run_cli("sweep --from 1 --to 2 --points 3 --csv " + link.string());
  BOOST_TEST(w.status == 0, w.err);
  BOOST_TEST(fs::is_symlink(link));
  BOOST_TEST(csv_body(slurp(target)).rfind("omega,structure,N,map,x,phase\n", 0) == 0u);
  // No temporary left: the three files and the provenance written beside the link.
  BOOST_TEST(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 4);
  BOOST_TEST(fs::is_regular_file(dir / "link.csv.provenance.json"));
  fs::permissions(locked, fs::perms::owner_write, fs::perm_options::add);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(compare_input_is_checked_before_computing) {
  // A malformed table used to end in "internal error: stod" after the report was printed, leaving
  // the Markdown behind; a missing one was an empty comparison with exit 0.
  const auto dir = std::filesystem::temp_directory_path() / "stickslip-compare";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(STICKSLIP_REFERENCE_DIR) + "/table1-events.csv", dir / "table1-events.csv");
  const std::string table = (dir / "table1.csv").string(), md = (dir / "out.md").string();
  auto table_with = [&](const std::string& text) {
    std::ofstream f(table);
    f << text;
  };
  table_with("# a comment\nstructure,omega_low,omega_high\n20,80.215,90.330\n201,52.600,abc\n");
  expect_bad("atlas --from 3 --to 5 --markdown " + md + " --compare " + table, {(table + ":4").c_str(), "omega_high", "\"abc\" is not a number"});
  BOOST_TEST(!std::filesystem::exists(md));
  table_with("structure,omega_low,omega_high\n20,80.215\n");
  expect_bad("atlas --from 3 --to 5 --compare " + table, {(table + ":2").c_str(), "2 columns; 3 are needed"});
  table_with("structure,omega_low,omega_high\n2x1,1,2\n");
  expect_bad("atlas --from 3 --to 5 --compare " + table, {(table + ":2").c_str(), "2x1"});
  expect_bad("atlas --from 3 --to 5 --json --compare " + (dir / "none.csv").string(), {"none.csv", "cannot be read"});
  std::filesystem::remove(dir / "table1-events.csv");
  table_with("structure,omega_low,omega_high\n20,80.215,90.330\n");
  expect_bad("atlas --from 3 --to 5 --compare " + table, {"table1-events.csv", "cannot be read"});
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(runs_say_what_they_found_and_how_far_they_got, *boost::unit_test::label("slow")) {
  // NM needs a minimum quiet horizon: --periods 0.3 used to report NM with exit 0.
  const Run shortrun = run_cli("simulate --periods 0.3 --json");
  BOOST_TEST(shortrun.status == 1);
  const auto j = nlohmann::json::parse(shortrun.out);
  BOOST_TEST(j["steady"] == "unsettled");
  BOOST_TEST(j["structure"].is_null());
  BOOST_TEST(j["periods"].is_null());  // used to be 0 beside "structure": null
  BOOST_TEST(j["simulated_periods"] == 0.3);
  BOOST_TEST(j["stop"] == "end of time");
  // A sweep with too short a horizon labels no value NM where the state is 21.
  const auto k = nlohmann::json::parse(run_cli("sweep --from 4 --to 5 --points 3 --periods 0.3 --json").out);
  BOOST_REQUIRE(k["samples"].size() == 3u);
  for (const auto& s : k["samples"]) {
    BOOST_TEST(s["steady"] == "unsettled");
    BOOST_TEST(s["periods"].is_null());
    BOOST_TEST(s["simulated_periods"] == 0.3);
  }
  // An atlas that finds nothing says why, and exits 1 (it used to print "0 branches, 0 events").
  const Run none = run_cli("atlas --from 1 --to 2 --V 0 --A0 1");
  BOOST_TEST(none.status == 1);
  BOOST_TEST(lines(none.err) == 1, none.err);
  BOOST_TEST(none.err.find("nothing mapped over [1, 2]") != std::string::npos, none.err);
  BOOST_TEST(none.err.find("stuck to the belt") != std::string::npos, none.err);
  BOOST_TEST(none.out.find("unresolved: stuck on (1, 2)") != std::string::npos, none.out);
  // Below the paper's range the atlas no longer calls (0.3, 0.3412) NM: (20)^2 is found at 0.34,
  // and the low end, where the simulation does not settle, is unresolved.
  const auto a = nlohmann::json::parse(run_cli("atlas --from 0.3 --to 0.536 --json").out);
  for (const auto& nm : a["no_contact"]) BOOST_TEST(nm[1].get<double>() < 0.3322);
  BOOST_REQUIRE(!a["unresolved"].empty());
  BOOST_TEST(a["unresolved"][0]["kind"] == "unsettled");
  BOOST_TEST(a["unresolved"][0]["low"] == 0.3);
  // A degenerate orbit is flagged in simulate and in solve.
  const Run sim = run_cli("simulate --c1 1e6 --c2 1e6");
  BOOST_TEST(sim.status == 0);
  BOOST_TEST(sim.out.find("degenerate orbit: map 1 (P0) has zero length") != std::string::npos, sim.out);
  const Run sol = run_cli("solve --structure 20 --c1 1e6 --c2 1e6 --json");
  BOOST_TEST(sol.status == 1);
  BOOST_TEST(nlohmann::json::parse(sol.out)["degenerate"] == true);
  BOOST_TEST(sol.err.find("zero length") != std::string::npos, sol.err);
}

BOOST_AUTO_TEST_CASE(long_runs_show_progress, *boost::unit_test::label("slow")) {
  // simulate --omega 1e-5 used to print nothing for minutes: a run longer than a second shows
  // its progress on stderr (a line a second when stderr is not a terminal). One period there
  // takes about 2 s.
  const Run r = run_cli("simulate --omega 1e-5 --periods 1");
  BOOST_TEST(r.err.find("simulate: ") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("%") != std::string::npos, r.err);
  // A sweep of 12000 values on one thread (about 2.5 s) likewise; it used to be silent.
  const Run w = run_cli("sweep --from 1 --to 90 --points 12000 --threads 1");
  BOOST_TEST(w.status == 0, w.err);
  BOOST_TEST(w.err.find("sweep: ") != std::string::npos, w.err);
  BOOST_TEST(w.err.find(" of 12000 values") != std::string::npos, w.err);
  // The 400th power of the simulated 21 is solved from it at once (it used to take a minute).
  const Run s = run_cli("solve --structure '(21)^400' --periods 400 --json");
  BOOST_TEST(s.status == 0, s.err);
  BOOST_TEST(nlohmann::json::parse(s.out)["seed"] == "simulation");
}

BOOST_AUTO_TEST_CASE(ctrl_c_stops_every_command_within_a_second, *boost::unit_test::label("slow")) {
  // Each is interrupted 1.5 s in (each would run far longer): it stops within a second, says so,
  // exits 130, and leaves no output file, nor a partial one under the file's name.
  const auto dir = std::filesystem::temp_directory_path() / "stickslip-interrupt";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string f = (dir / "out").string();
  {
    std::ofstream old(f);
    old << "old content\n";
  }
  for (const std::string args : std::vector<std::string>{"simulate --omega 1e-5 --periods 100 --samples 200 --csv " + f, "solve --structure (21)^2048",
                                 "continue --structure (21)^2048 --from 4 --csv " + f,
                                 "sweep --from 0.001 --to 0.01 --points 1000 --csv " + f,
                                 "atlas --from 0.001 --to 0.01 --markdown " + f}) {
    const Interrupted r = run_and_interrupt(args, 1.5);
    BOOST_TEST(!r.signalled, args);
    BOOST_TEST(r.status == 130, args << ": status " << r.status << ", " << r.err);
    BOOST_TEST(r.seconds < 1.0, args << ": stopped after " << r.seconds << " s");
    BOOST_TEST(r.err.find("interrupted") != std::string::npos, args << ": " << r.err);
    BOOST_TEST(slurp(f) == "old content\n", args);
    BOOST_TEST(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 1, args);
  }
  std::filesystem::remove_all(dir);
}

// Every JSON document carries its provenance: the program, version and commit, the command line
// as run, the full parameter set (flags applied) and the run's options.
BOOST_AUTO_TEST_CASE(every_json_output_carries_its_provenance) {
  const std::vector<std::pair<std::string, std::string>> runs{
      {"simulate --omega 4.5 --A0 80 --json", "periods"},
      {"solve --structure 20 --omega 70 --A0 80 --json", "tolerance"},
      {"continue --structure 21 --from 4 --A0 80 --direction up --to 5 --json", "continuation"},
      {"atlas --from 3 --to 5 --A0 80 --json", "max_word"},
      {"sweep --from 3 --to 5 --points 3 --A0 80 --json", "points"}};
  for (const auto& [args, option] : runs) {
    const Run r = run_cli(args);
    BOOST_TEST_REQUIRE(r.status == 0, args << ": " << r.err);
    const auto p = nlohmann::json::parse(r.out).at("provenance");
    BOOST_TEST(p.at("program") == "stickslip");
    BOOST_TEST(p.at("version") == STICKSLIP_VERSION_TEXT);
    BOOST_TEST(!p.at("commit").get<std::string>().empty());
    BOOST_TEST(p.at("command") == "stickslip " + args, args);
    BOOST_TEST(p.at("parameters").at("A0").get<double>() == 80.0, args);
    BOOST_TEST(p.at("parameters").at("c2").get<double>() == 30.0, args);
    BOOST_TEST(p.at("options").contains(option), args << ": " << p.at("options").dump());
  }
  const Run c = run_cli("continue --structure 21 --from 4 --direction up --to 5 --json");
  const auto o = nlohmann::json::parse(c.out).at("provenance").at("options");
  BOOST_TEST(o.at("continuation").at("upper_bound").get<double>() == 5.0);
  BOOST_TEST(o.at("continuation").at("direction") == "up");
  BOOST_TEST(o.at("seed").at("solver") == "newton");
  // A word with a space is quoted so that the command can be pasted back.
  const Run q = run_cli("solve --structure '(02)^2 01' --omega 1.35 --json");
  BOOST_TEST(nlohmann::json::parse(q.out).at("provenance").at("command") == "stickslip solve --structure '(02)^2 01' --omega 1.35 --json");
}

BOOST_AUTO_TEST_CASE(version_names_the_release_and_commit) {
  const Run r = run_cli("--version");
  BOOST_TEST(r.status == 0);
  BOOST_TEST(r.out.find(std::string("stickslip ") + STICKSLIP_VERSION_TEXT + " (commit ") == 0u, r.out);
}

namespace {
// The structure colours of a gnuplot SVG: every stroke='rgb(...)' other than the greys (r = g = b).
std::set<std::string> svg_colours(const std::filesystem::path& svg) {
  const std::string text = slurp(svg);
  std::set<std::string> out;
  const std::regex rgb("stroke='rgb\\( *([0-9]+), *([0-9]+), *([0-9]+)\\)'");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), rgb); it != std::sregex_iterator(); ++it)
    if (!((*it)[1] == (*it)[2] && (*it)[2] == (*it)[3])) out.insert((*it)[1].str() + "," + (*it)[2].str() + "," + (*it)[3].str());
  return out;
}
}  // namespace

// A figure is the format its name says (a real PDF or SVG, not a PNG under another name), and a
// structure has one colour whatever the run: 21 from two different scenes alike, 201 another.
BOOST_AUTO_TEST_CASE(plots_are_the_format_their_name_says_and_structures_keep_their_colour) {
  const auto dir = std::filesystem::temp_directory_path() / ("stickslip-fmt-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> formats{{"f.png", "\x89PNG"}, {"f.pdf", "%PDF-"}, {"f.svg", "<?xml"}};
  for (const auto& [name, magic] : formats) {
    const Run r = run_cli("continue --structure 21 --from 4 --direction up --to 8 --plot " + (dir / name).string());
    BOOST_TEST_REQUIRE(r.status == 0, r.err);
    BOOST_TEST(slurp(dir / name).substr(0, magic.size()) == magic, name);
  }
  BOOST_TEST(slurp(dir / "f.svg").find("<svg") != std::string::npos);
  BOOST_TEST(run_cli("continue --structure 21 --from 5 --A0 80 --direction up --to 8 --plot " + (dir / "g.svg").string()).status == 0);
  BOOST_TEST(run_cli("continue --structure 201 --from 52.6 --plot " + (dir / "h.svg").string()).status == 0);
  const auto a = svg_colours(dir / "f.svg"), b = svg_colours(dir / "g.svg"), c = svg_colours(dir / "h.svg");
  BOOST_TEST(a.size() == 1u);
  BOOST_TEST((a == b));
  BOOST_TEST(c.size() == 1u);
  BOOST_TEST((a != c));
  std::filesystem::remove_all(dir);
}

// A run file needs no other option; options on the command line override it.
BOOST_AUTO_TEST_CASE(a_run_file_runs_continue_alone_and_options_override_it) {
  const std::string run = std::string(STICKSLIP_EXAMPLES_DIR) + "/run/p201.toml";
  const Run f = run_cli("continue --scene " + run + " --json");
  BOOST_TEST(f.status == 0, f.err);
  const Run g = run_cli("continue --structure 201 --from 52.6 --json");
  BOOST_REQUIRE(g.status == 0);
  auto j = nlohmann::json::parse(f.out), k = nlohmann::json::parse(g.out);
  BOOST_TEST(j["structure"] == "201");
  BOOST_TEST(j["ends"] == k["ends"]);  // the same branch, to the last bit
  BOOST_TEST(j["points"] == k["points"]);
  BOOST_TEST(j["provenance"]["options"] == k["provenance"]["options"]);
  // Options override the file: --to bounds the branch, --from moves the start.
  const Run h = run_cli("continue --scene " + run + " --to 70 --direction up --json");
  BOOST_REQUIRE(h.status == 0);
  const auto l = nlohmann::json::parse(h.out);
  BOOST_REQUIRE(l["ends"].size() == 1u);
  BOOST_TEST(l["ends"][0]["event"] == "range-end");
  BOOST_TEST(std::abs(l["ends"][0]["value"].get<double>() - 70.0) <= 1e-10);  // the bound, located
  const Run m = run_cli("continue --scene " + run + " --from 60 --json");
  BOOST_REQUIRE(m.status == 0);
  BOOST_TEST(nlohmann::json::parse(m.out)["points"][nlohmann::json::parse(m.out)["start"].get<std::size_t>()]["value"].get<double>() == 60.0);
  // A structure on the command line replaces the file's.
  const Run n = run_cli("continue --scene " + run + " --structure 21 --from 4 --json");
  BOOST_REQUIRE(n.status == 0);
  BOOST_TEST(nlohmann::json::parse(n.out)["structure"] == "21");
  // Without a scene the start must be given.
  expect_bad("continue --structure 201", {"--from is required", "--scene"});
}

BOOST_AUTO_TEST_CASE(bad_run_files_exit_2_naming_file_line_and_key) {
  const auto p = temp_name("toml");
  auto scene_with = [&](const std::string& text) {
    std::ofstream f(p);
    f << text;
  };
  scene_with("[orbit]\nstructure = \"201\"\n[continue]\nfrom = 52.6\n");
  expect_bad("continue --scene " + p.string(), {(p.string() + ":4").c_str(), "unknown key 'from' in [continue]", "allowed: param, to"});
  scene_with("[orbit]\nstructure = \"201\"\n[continue]\ndirection = 1\n");
  expect_bad("continue --scene " + p.string(), {(p.string() + ":4").c_str(), "[continue] direction = 1 must be a string"});
  // A value out of the options' range names the file and line too (it used to name neither).
  scene_with("[orbit]\nstructure = \"21\"\n[continue]\ntol = 1e-30\n");
  expect_bad("continue --scene " + p.string() + " --omega 4", {(p.string() + ":4").c_str(), "[continue] tol", "1e-30", "below 1e-13"});
  scene_with("[atlas]\nfrom = 1\nto = 2\ntol = 0.5e-20\n");
  expect_bad("atlas --scene " + p.string(), {(p.string() + ":4").c_str(), "[atlas] tol", "5e-21"});
  scene_with("[atlas]\nfrom = \"one\"\n");
  expect_bad("atlas --scene " + p.string(), {(p.string() + ":2").c_str(), "[atlas] from = 'one' must be a number"});
  scene_with("[regions]\nlines = 2.5\n");
  expect_bad("regions --scene " + p.string(), {(p.string() + ":2").c_str(), "[regions] lines = 2.5 must be a whole number"});
  scene_with("[atlas]\nfrom = 1\n");
  expect_bad("atlas --scene " + p.string(), {"from and to"});
  expect_bad("regions --scene " + p.string(), {"--y is required", "[regions] y"});
  std::filesystem::remove(p);
}

namespace {
nlohmann::json json_of(const std::string& args) {
  const Run r = run_cli(args);
  BOOST_REQUIRE_MESSAGE(r.status == 0, args << ": " << r.err);
  return nlohmann::json::parse(r.out);
}
const nlohmann::json& end_of(const nlohmann::json& j, const char* direction) {
  for (const auto& e : j["ends"])
    if (e["direction"] == direction) return e;
  BOOST_FAIL("no " << direction << " end");
  return j;
}
}  // namespace

// A restart at a labelled point continues the branch from there: what lies beyond the point is
// what a fresh computation finds there.
BOOST_AUTO_TEST_CASE(a_restart_at_a_label_reproduces_the_branch_beyond_it) {
  const auto file = temp_name("json");
  const Run w = run_cli("continue --structure 201 --from 52.6 --to 70 --direction up --json");
  BOOST_REQUIRE(w.status == 0);
  std::ofstream(file) << w.out;
  const nlohmann::json first = nlohmann::json::parse(slurp(file));
  BOOST_REQUIRE(first["labels"].size() == 2u);
  BOOST_TEST(first["labels"][0]["label"] == "EP1");
  BOOST_TEST(first["labels"][0]["event"].is_null());  // the start of a branch continued one way
  BOOST_TEST(first["labels"][1]["label"] == "EP2");
  BOOST_TEST(first["labels"][1]["event"] == "range-end");
  BOOST_TEST(first["points"].back()["label"] == "EP2");
  // Restarted at the bound Ω = 70 and continued up: the flight vanishes where it does for a
  // branch continued from 52.6 without the bound.
  const auto restarted = json_of("continue --restart " + file.string() + ":EP2 --direction up --json");
  const auto fresh = json_of("continue --structure 201 --from 52.6 --direction up --json");
  const auto& a = end_of(restarted, "up");
  const auto& b = end_of(fresh, "up");
  BOOST_TEST(a["event"] == "flight-vanishing");
  BOOST_TEST(a["event"] == b["event"]);
  BOOST_TEST(a["next_structure"] == b["next_structure"]);
  BOOST_TEST(std::abs(a["value"].get<double>() - b["value"].get<double>()) <= 2e-10);  // both located to 1e-10
  // It starts at the labelled point itself (the bound, located to 1e-10).
  const double at = first["labels"][1]["value"].get<double>();
  BOOST_TEST(std::abs(at - 70.0) <= 1e-10);
  BOOST_TEST(restarted["points"][restarted["start"].get<std::size_t>()]["value"].get<double>() == at);
  BOOST_TEST(restarted["provenance"]["parameters"]["omega"].get<double>() == at);
  std::filesystem::remove(file);
}

BOOST_AUTO_TEST_CASE(a_restart_through_a_labelled_bifurcation_reproduces_the_branch_through_it) {
  // P21 in d2 from 0 down to -5 passes a Neimark-Sacker point (docs/guide.md); restarted there,
  // the branch through it reaches the bound on the same orbit, unstable from the point on.
  const auto file = temp_name("json");
  const Run w = run_cli("continue --structure 21 --param d2 --from 0 --to -5 --direction down --json");
  BOOST_REQUIRE(w.status == 0);
  std::ofstream(file) << w.out;
  const nlohmann::json fresh = nlohmann::json::parse(slurp(file));
  BOOST_REQUIRE(fresh["labels"].size() == 3u);
  BOOST_TEST(fresh["labels"][1]["label"] == "NS1");
  BOOST_TEST(fresh["labels"][1]["event"] == "neimark-sacker");
  const double ns = fresh["labels"][1]["value"].get<double>();
  BOOST_TEST(std::abs(ns + 1.6158919644141) < 1e-9);
  const auto restarted = json_of("continue --restart " + file.string() + ":NS1 --to -5 --direction down --json");
  // EP1 the bound, NS1 the Neimark-Sacker point found again as the branch leaves it (within
  // 1e-9 of the start, where its test function is zero), EP2 the start.
  BOOST_REQUIRE(restarted["labels"].size() == 3u);
  BOOST_TEST(restarted["labels"][1]["event"] == "neimark-sacker");
  BOOST_TEST(std::abs(restarted["labels"][1]["value"].get<double>() - ns) <= 1e-9);
  BOOST_TEST(restarted["labels"][2]["value"].get<double>() == ns);
  const auto& a = restarted["labels"][0];  // EP1: the bound, from the restart
  const auto& b = fresh["labels"][0];      // EP1: the bound, from 0
  BOOST_TEST(a["event"] == "range-end");
  BOOST_TEST(std::abs(a["value"].get<double>() + 5.0) <= 1e-10);
  const auto ua = a["unknowns"].get<std::vector<double>>(), ub = b["unknowns"].get<std::vector<double>>();
  BOOST_REQUIRE(ua.size() == ub.size());
  for (std::size_t i = 0; i < ua.size(); ++i) BOOST_TEST(std::abs(ua[i] - ub[i]) <= 1e-8 * (1.0 + std::abs(ub[i])), "unknown " << i);
  // Unstable from the bound to the Neimark-Sacker point, on both.
  BOOST_REQUIRE(restarted["unstable"].size() == 1u);
  BOOST_TEST(std::abs(restarted["unstable"][0][1].get<double>() - ns) <= 1e-9);
  BOOST_TEST(std::abs(fresh["unstable"][0][1].get<double>() - ns) <= 1e-12);
  std::filesystem::remove(file);
}

BOOST_AUTO_TEST_CASE(bad_restarts_exit_2_naming_the_file_and_the_labels) {
  const auto file = temp_name("json");
  const Run w = run_cli("continue --structure 201 --from 52.6 --to 60 --direction up --json");
  BOOST_REQUIRE(w.status == 0);
  std::ofstream(file) << w.out;
  expect_bad("continue --restart " + file.string() + ":LP7", {file.string().c_str(), "no label 'LP7'", "the labels are EP1, EP2"});
  expect_bad("continue --restart " + file.string(), {"must be FILE:LABEL"});
  expect_bad("continue --restart /nonexistent.json:EP1", {"/nonexistent.json", "no such file"});
  expect_bad("continue --restart " + file.string() + ":EP1 --structure 21", {"leave out --structure"});
  expect_bad("continue --restart " + file.string() + ":EP1 --omega 3", {"leave out --omega"});
  expect_bad("continue --restart " + file.string() + ":EP1 --param A0", {"--param A0 differs from the branch's parameter omega"});
  const auto text = temp_name("json");
  { std::ofstream(text) << "not json\n"; }
  expect_bad("continue --restart " + text.string() + ":EP1", {text.string().c_str(), "not a JSON document"});
  { std::ofstream(text) << "{\"structure\": \"21\"}\n"; }
  expect_bad("continue --restart " + text.string() + ":EP1", {"holds no labelled points"});
  std::filesystem::remove(file);
  std::filesystem::remove(text);
}

// Every CSV has its provenance beside it, FILE.provenance.json: the program, version and commit,
// the command line, the parameters, flows and options (the JSON output's provenance); the CSV
// itself opens with its header, so that numpy, pandas and gnuplot read it as it is.
BOOST_AUTO_TEST_CASE(every_csv_output_carries_its_provenance) {
  const auto csv = temp_name("csv");
  const std::string c = csv.string();
  for (const std::string& args : {"simulate --omega 1.35 --periods 50 --csv " + c, "sweep --from 1 --to 2 --points 3 --csv " + c,
                                  "continue --structure 21 --from 4 --to 5 --direction up --csv " + c, "atlas --from 3 --to 5 --csv " + c,
                                  "regions --y A0 --xrange 3,5 --yrange 80,90 --lines 1 --columns 0 --csv " + c}) {
    const Run r = run_cli(args + " --json");
    BOOST_REQUIRE_MESSAGE(r.status == 0, args << ": " << r.err);
    const std::string text = slurp(csv);
    BOOST_TEST(text.find('#') == std::string::npos, args << ": " << text.substr(0, 200));
    BOOST_TEST(text.substr(0, text.find('\n')).find(',') != std::string::npos, args << ": the header first: " << text.substr(0, 200));
    const auto side = nlohmann::json::parse(slurp(c + ".provenance.json"));
    const auto j = nlohmann::json::parse(r.out)["provenance"];
    BOOST_TEST(side == j, args);
    BOOST_TEST(j["command"].get<std::string>().find(args.substr(0, 8)) != std::string::npos);
    std::filesystem::remove(c + ".provenance.json");
  }
  std::filesystem::remove(csv);
}

namespace {
// A fresh directory for a plot's kept script and data.
std::filesystem::path plot_dir(const std::string& what) {
  const auto d = std::filesystem::temp_directory_path() / ("stickslip-plot-" + what + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// The [a:b] of the script's first "set <axis>range" line.
std::pair<double, double> range_of(const std::string& script, const std::string& axis) {
  std::smatch m;
  const std::regex r("set " + axis + "range \\[([^:]+):([^\\]]+)\\]");
  BOOST_REQUIRE(std::regex_search(script, m, r));
  return {std::stod(m[1]), std::stod(m[2])};
}

// The colour (lc rgb) of the first clause titled with a structure.
std::string colour_of(const std::string& script, const std::string& structure) {
  std::smatch m;
  const std::regex r("lc rgb '(#[0-9a-f]{6})' t \"" + structure + "\"");
  return std::regex_search(script, m, r) ? m[1].str() : "";
}
}  // namespace

// Issue 23: a region map draws the period-doubling curve of 0201 on the chaotic Stribeck scene
// (s = 60, d1 = 0.1) as a boundary of its own: a dash and colour that no other curve of the map
// uses, its label PD in that colour, a legend entry only for what is drawn (no LP, no NS here),
// and the curve in the JSON with its kind and structure.
BOOST_AUTO_TEST_CASE(regions_draw_the_period_doubling_curve_with_its_dash_and_label) {
  const auto dir = plot_dir("pd");
  const Run r = run_cli("regions --s 60 --d1 0.1 --y A0 --xrange 1.51,1.55 --yrange 88,91 --lines 0 --columns 1 --threads 1 --json --plot " +
                        (dir / "pd.png").string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST_REQUIRE(j.contains("bifurcation_curves"));
  BOOST_TEST_REQUIRE(j["bifurcation_curves"].size() == 1u);
  const auto& c = j["bifurcation_curves"][0];
  BOOST_TEST(c["event"] == "period-doubling");
  BOOST_TEST(c["structure"] == "0201");
  BOOST_TEST(c["points"].size() >= 2u);
  const std::string gp = slurp(dir / "plot.gp");
  std::smatch key;
  BOOST_TEST_REQUIRE(std::regex_search(gp, key, std::regex("1/0 w l lw [0-9.]+ (dt [^ ]+) lc rgb '(#[0-9a-f]+)' t \"PD \\(period doubling\\)\"")), gp);
  const std::string dash = key[1], colour = key[2];
  BOOST_TEST(std::regex_search(gp, std::regex("'b0\\.dat' w l lw [0-9.]+ " + dash + " lc rgb '" + colour + "'")));
  BOOST_TEST(gp.find("set label \"PD\" at first ") != std::string::npos);
  BOOST_TEST(gp.find("tc rgb '" + colour + "'") != std::string::npos);
  // The SB and GB curves drawn (their legend entries are there only when they are): other dashes.
  const std::regex curve("'c[0-9]+\\.dat' w l lw [0-9.]+ (dt [^ ]+) lc rgb");
  int curves = 0;
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), curve); it != std::sregex_iterator(); ++it, ++curves)
    BOOST_TEST((*it)[1].str() != dash);
  for (const char* other : {"SB \\(sliding\\)", "GB \\(grazing\\)"}) {
    std::smatch o;
    if (std::regex_search(gp, o, std::regex("1/0 w l lw [0-9.]+ (dt [^ ]+) lc rgb '(#[0-9a-f]+)' t '" + std::string(other) + "'")))
      BOOST_TEST(o[1].str() != dash, other);
    else
      BOOST_TEST(curves == 0, other << " drawn without its legend entry");
  }
  BOOST_TEST(gp.find("LP (fold)") == std::string::npos);
  BOOST_TEST(gp.find("NS (Neimark-Sacker)") == std::string::npos);
  std::filesystem::remove_all(dir);
}

// The Neimark-Sacker scene (examples/models/neimark-sacker.toml): its region map draws the NS curve
// of 21 in its own dash and colour with its label, where `continue` on the scene's A0 locates the
// Neimark-Sacker point; left of it (the torus) the map says NM, right of it P21.
BOOST_AUTO_TEST_CASE(regions_draw_the_neimark_sacker_curve_with_its_dash_and_label) {
  const std::string scene = std::string(STICKSLIP_EXAMPLES_DIR) + "/models/neimark-sacker.toml";
  const auto dir = plot_dir("ns");
  const Run r = run_cli("regions --scene " + scene + " --threads 1 --json --plot " + (dir / "ns.png").string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST_REQUIRE(j["bifurcation_curves"].size() == 1u);
  const auto& c = j["bifurcation_curves"][0];
  BOOST_TEST(c["event"] == "neimark-sacker");
  BOOST_TEST(c["structure"] == "21");
  BOOST_TEST(c["points"].size() >= 2u);
  const std::string gp = slurp(dir / "plot.gp");
  std::smatch key;
  BOOST_TEST_REQUIRE(std::regex_search(gp, key, std::regex("1/0 w l lw [0-9.]+ (dt [^ ]+) lc rgb '(#[0-9a-f]+)' t \"NS \\(Neimark-Sacker\\)\"")), gp);
  const std::string dash = key[1], colour = key[2];
  const std::string quoted = std::regex_replace(dash, std::regex("[()]"), "\\$&");  // dt (14,6)
  BOOST_TEST(std::regex_search(gp, std::regex("'b0\\.dat' w l lw [0-9.]+ " + quoted + " lc rgb '" + colour + "'")), gp);
  BOOST_TEST(gp.find("PD (period doubling)") == std::string::npos);
  BOOST_TEST(gp.find("LP (fold)") == std::string::npos);
  // The label sits where the map's line (A0 = 90) met the point; continue locates it on its own.
  std::smatch at;
  BOOST_TEST_REQUIRE(std::regex_search(gp, at, std::regex("set label \"NS\" at first ([-0-9.e]+), first ([-0-9.e]+) .* tc rgb '" + colour + "'")), gp);
  const auto branch = json_of("continue --scene " + scene + " --from 7 --to 6 --direction down --json");
  double ns = NAN;
  for (const auto& l : branch["labels"])
    if (l["event"] == "neimark-sacker") ns = l["value"].get<double>();
  BOOST_TEST(std::abs(std::stod(at[1]) - ns) < 1e-5, "label at " << at[1] << ", continue's point " << ns);
  BOOST_TEST(std::stod(at[2]) == 90.0);
  // The cells on A0 = 90 either side of it: NM (no stable periodic orbit) left, P21 right.
  const std::string nm = colour_of(gp, "NM"), p21 = colour_of(gp, "P_\\{21\\}");
  BOOST_TEST_REQUIRE((!nm.empty() && !p21.empty()));
  std::ifstream cells(dir / "cells.dat");
  int left = 0, right = 0;
  for (double x, y, x0, x1, y0, y1; cells >> x >> y >> x0 >> x1 >> y0 >> y1;) {
    long rgb = 0;
    cells >> rgb;
    if (!(y0 <= 90.0 && y1 >= 90.0) || std::abs(x - ns) < 0.01) continue;
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%06lx", rgb);
    BOOST_TEST(std::string(hex) == (x < ns ? nm : p21), "cell at omega = " << x);
    ++(x < ns ? left : right);
  }
  BOOST_TEST((left > 0 && right > 0));
  std::filesystem::remove_all(dir);
}

// The paper's line code in the script gnuplot runs: on the Duffing scene's P21 branch (unstable
// between its two folds, a grazing at its lower end, a stick onset at its upper) stable stretches
// are solid, unstable ones dashed, the GB line dash-dot and the SB line dashed, both inside the
// frame, and hollow circles where the branch ends.
BOOST_AUTO_TEST_CASE(plot_scripts_carry_the_papers_line_code) {
  const auto dir = plot_dir("code");
  const auto png = dir / "duffing.png";
  const Run r = run_cli("continue --scene " + std::string(STICKSLIP_EXAMPLES_DIR) + "/models/duffing.toml --structure 21 --from 8 --plot " +
                        png.string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const std::string gp = slurp(dir / "plot.gp");
  BOOST_TEST(std::regex_search(gp, std::regex("'b0_0xs\\.dat' u 1:2 w l lw [0-9.]+ dt 1 ")));
  BOOST_TEST(std::regex_search(gp, std::regex("'b0_0xu\\.dat' u 1:2 w l lw [0-9.]+ dt 2 ")));
  BOOST_TEST(!slurp(dir / "b0_0xu.dat").empty());
  BOOST_TEST(std::regex_search(gp, std::regex("set arrow from 4\\.5032[0-9]*, graph 0 to 4\\.5032[0-9]*, graph 1 nohead back [^\\n]* dt 4\\n")));
  BOOST_TEST(std::regex_search(gp, std::regex("set arrow from 53\\.380[0-9]*, graph 0 to 53\\.380[0-9]*, graph 1 nohead back [^\\n]* dt 2\\n")));
  const auto [lo, hi] = range_of(gp, "x");
  BOOST_TEST((lo < 4.5032 && hi > 53.3805));  // the events inside the frame, not on it
  BOOST_TEST(gp.find("'ends.dat' u 1:2 w p pt 6") != std::string::npos);
  const std::string ends = slurp(dir / "ends.dat");
  BOOST_TEST(std::count(ends.begin(), ends.end(), '\n') == 4);  // 2 ends x 2 points
  BOOST_TEST(gp.find("cubic1=50") != std::string::npos);  // the scene in the title
  BOOST_TEST(gp.find("set xtics (\"5\" 5, \"10\" 10, \"20\" 20, \"50\" 50)") != std::string::npos);
  BOOST_TEST(slurp(png).substr(0, 4) == "\x89PNG");
  // The kept script redraws the figure in its directory.
  std::filesystem::remove(png);
  BOOST_TEST(std::system(("cd '" + dir.string() + "' && gnuplot plot.gp").c_str()) == 0);
  BOOST_TEST(slurp(png).substr(0, 4) == "\x89PNG");
  std::filesystem::remove_all(dir);
}

// --xrange and --yrange are what the figure shows, on every command that plots; a structure has
// the same colour in a sweep and in a continuation.
BOOST_AUTO_TEST_CASE(plot_ranges_are_honoured_and_colours_agree_across_commands) {
  const auto c = plot_dir("c"), s = plot_dir("s"), m = plot_dir("m");
  BOOST_TEST_REQUIRE(run_cli("continue --structure 21 --from 8 --direction up --to 20 --xrange 6,30 --yrange -5,5 --plot " + (c / "c.png").string() +
                             " --keep-plot-data " + c.string()).status == 0);
  BOOST_TEST_REQUIRE(run_cli("sweep --from 6 --to 20 --points 12 --xrange 5,25 --yrange -4,4 --plot " + (s / "s.png").string() +
                             " --keep-plot-data " + s.string()).status == 0);
  BOOST_TEST_REQUIRE(run_cli("simulate --omega 1.35 --periods 40 --xrange 100,120 --yrange -3,3 --plot " + (m / "m.png").string() +
                             " --keep-plot-data " + m.string()).status == 0);
  for (const auto& [dir, x, y] : {std::tuple{c, std::pair{6.0, 30.0}, std::pair{-5.0, 5.0}}, std::tuple{s, std::pair{5.0, 25.0}, std::pair{-4.0, 4.0}},
                                  std::tuple{m, std::pair{100.0, 120.0}, std::pair{-3.0, 3.0}}}) {
    const std::string gp = slurp(dir / "plot.gp");
    BOOST_TEST((range_of(gp, "x") == x), dir);
    BOOST_TEST(gp.find("set yrange [" + std::to_string(int(y.first)) + ":" + std::to_string(int(y.second)) + "]") != std::string::npos, dir);
  }
  const std::string a = colour_of(slurp(c / "plot.gp"), "21"), b = colour_of(slurp(s / "plot.gp"), "21");
  BOOST_TEST(!a.empty());
  BOOST_TEST(a == b);
  // Simulate's time window: only samples inside it are drawn.
  std::ifstream traj(m / "trajectory.dat");
  double t = 0, lo = 1e9, hi = -1e9;
  std::string line;
  while (std::getline(traj, line))
    if (std::istringstream(line) >> t) lo = std::min(lo, t), hi = std::max(hi, t);
  BOOST_TEST((lo >= 100.0 && hi <= 120.0 && hi - lo > 15.0));
  for (const auto& d : {c, s, m}) std::filesystem::remove_all(d);
}

// A bad range is one line naming the value and what is allowed, exit 2, before anything is computed.
BOOST_AUTO_TEST_CASE(bad_plot_ranges_are_refused) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"continue --structure 21 --from 8 --xrange 8,5 --plot /tmp/x.png", "--xrange 8,5: the first value must be below the second"},
      {"sweep --from 1 --to 2 --yrange 1,1 --plot /tmp/x.png", "--yrange 1,1: the first value must be below the second"},
      {"atlas --from 1 --to 2 --xrange 3,-1 --plot /tmp/xd", "--xrange 3,-1: the first value must be below the second"},
      {"simulate --periods 20 --xrange 1e6,2e6 --plot /tmp/x.png", "--xrange 1000000,2000000: no sample in it"},
      {"continue --structure 21 --from 8 --xrange 1 --plot /tmp/x.png", "--xrange"},
      {"continue --structure 21 --from 8 --yrange 1,nan --plot /tmp/x.png", "--yrange"}};
  for (const auto& [args, says] : cases) {
    const Run r = run_cli(args);
    BOOST_TEST(r.status == 2, args);
    BOOST_TEST(r.err.find(says) != std::string::npos, args << ": " << r.err);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, args << ": " << r.err);
  }
}

// continue --plot on an unforced scene draws what the self-excited diagram does (amplitude and
// period against the parameter), not the forced orbits' switching phases.
BOOST_AUTO_TEST_CASE(unforced_continue_plots_amplitude_and_period) {
  const auto dir = plot_dir("u");
  const Run r = run_cli("continue --scene " + std::string(STICKSLIP_EXAMPLES_DIR) + "/self-excited/exponential-belt.toml --structure 20 --param V --from 1 --plot " +
                        (dir / "u.png").string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const std::string gp = slurp(dir / "plot.gp");
  BOOST_TEST(gp.find("displacement amplitude") != std::string::npos);
  BOOST_TEST(gp.find("period T") != std::string::npos);
  BOOST_TEST(gp.find("switching phase") == std::string::npos);
  BOOST_TEST(gp.find("omega=") == std::string::npos);  // Ω means nothing unforced
  std::filesystem::remove_all(dir);
}

// The region map is filled by polygons cut along the curves, not a raster: Fig. 16(b)'s faces all
// close (no face drawn sample by sample), and its labels do not overlap (each fits in its face).
BOOST_AUTO_TEST_CASE(region_maps_are_polygons_bounded_by_the_curves, *boost::unit_test::label("slow")) {
  const auto dir = plot_dir("r");
  const Run r = run_cli("regions --y b --xrange 0.5,3 --yrange 10,50 --plot " + (dir / "r.png").string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const std::string gp = slurp(dir / "plot.gp"), polys = slurp(dir / "regions.dat");
  BOOST_TEST(gp.find("'regions.dat' u 1:2:3 w filledcurves closed lc rgb variable") != std::string::npos);
  std::size_t blocks = 0;
  for (std::size_t at = polys.find("\n\n"); at != std::string::npos; at = polys.find("\n\n", at + 2)) ++blocks;
  BOOST_TEST(blocks > 15u);
  const std::string cells = slurp(dir / "cells.dat");
  BOOST_TEST(std::count(cells.begin(), cells.end(), '\n') == 1);  // only the placeholder row
  BOOST_TEST(gp.find("set label \"P_{201}\"") != std::string::npos);
  BOOST_TEST(gp.find(", N = 1") == std::string::npos);
  BOOST_TEST(gp.find(" dt 2 lc rgb '#1f4e9c'") != std::string::npos);  // SB dashed
  BOOST_TEST(gp.find(" dt 4 lc rgb '#c0392b'") != std::string::npos);  // GB dash-dot
  std::filesystem::remove_all(dir);
}

// Fig. 15(a), whose lower left (curves ending inside regions) is drawn sample by sample: the
// structures' patches there are labelled too (none was before), each label on its own colour, NM
// where the simulator finds no motion reaching y = V, and no two labels' boxes overlap. (Fig. 15(b)
// was the case until its codimension-two points were closed by the curves found there.)
BOOST_AUTO_TEST_CASE(region_maps_label_the_pieces_drawn_sample_by_sample, *boost::unit_test::label("slow")) {
  const auto dir = plot_dir("s15a");
  const Run r = run_cli("regions --y A0 --xrange 0.5,100 --yrange 40,200 --plot " + (dir / "r.png").string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const std::string gp = slurp(dir / "plot.gp");
  std::vector<std::array<double, 7>> cells;  // x, y, x0, x1, y0, y1, colour
  {
    std::istringstream rows(slurp(dir / "cells.dat"));
    for (std::array<double, 7> c; rows >> c[0] >> c[1] >> c[2] >> c[3] >> c[4] >> c[5] >> c[6];) cells.push_back(c);
  }
  BOOST_TEST_REQUIRE(cells.size() > 100u);  // the window still has a piece drawn sample by sample
  struct Label {
    std::string text;
    double omega, A0;
  };
  std::vector<Label> labels;
  const std::regex set_label("set label \"([^\"]*)\" at ([^,]+),([^ ]+) center");
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), set_label); it != std::sregex_iterator(); ++it)
    labels.push_back({(*it)[1], std::stod((*it)[2]), std::stod((*it)[3])});
  BOOST_TEST(labels.size() > 5u);
  // The boxes as the figure draws them: 9-point text about 6 px a character and 15 px high, on
  // a log x axis and a linear y axis over a 1022 x 800 px plot (1400 x 1000 less the margins).
  auto px = [](const Label& l) {
    std::size_t chars = 0;
    for (char c : l.text) chars += !(c == '_' || c == '{' || c == '}');
    return std::array<double, 4>{1022 * std::log(l.omega / 0.5) / std::log(200.0), 800 * (l.A0 - 40) / 160, 6.0 * chars + 4, 15.0};
  };
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const auto a = px(labels[i]), c = px(labels[j]);
      BOOST_TEST(!(std::abs(a[0] - c[0]) < 0.5 * (a[2] + c[2]) && std::abs(a[1] - c[1]) < 0.5 * (a[3] + c[3])),
                 labels[i].text << " overlaps " << labels[j].text);
    }
  std::size_t on_samples = 0;
  for (const Label& l : labels) {
    std::smatch legend;
    BOOST_TEST_REQUIRE(std::regex_search(gp, legend, std::regex("lc rgb '#([0-9a-f]{6})' t \"" + std::regex_replace(l.text, std::regex("[\\^(){}]"), "\\$&") + "\"")));
    const double colour = double(std::stoul(legend[1], nullptr, 16));
    bool sampled = false;
    for (const auto& c : cells)
      if (c[2] <= l.omega && l.omega <= c[3] && c[4] <= l.A0 && l.A0 <= c[5]) {
        sampled = true;
        BOOST_TEST(c[6] == colour, l.text << " at (" << l.omega << ", " << l.A0 << ") on another colour");
      }
    if (!sampled) continue;
    ++on_samples;
    if (l.text != "NM") continue;
    std::ostringstream at;
    at.precision(12);
    at << "simulate --omega " << l.omega << " --A0 " << l.A0;
    const Run s = run_cli(at.str());
    BOOST_TEST(s.out.find("steady state: no motion reaches y = V (NM)") != std::string::npos, at.str() << ": " << s.out);
  }
  BOOST_TEST(on_samples > 0u);
  std::filesystem::remove_all(dir);
}

// The atlas writes every branch's points (the data behind Figs. 13 and 14), as continue does,
// labelled at their special points; a middle point agrees with an independent solve there.
BOOST_AUTO_TEST_CASE(atlas_json_has_every_branch_point) {
  const nlohmann::json j = json_of("atlas --from 3 --to 5 --json");
  BOOST_REQUIRE(j["branches"].size() >= 2u);
  for (const auto& b : j["branches"]) {
    const auto& pts = b["points"];
    BOOST_REQUIRE(pts.size() >= 2u);
    BOOST_TEST(pts.front()["value"].get<double>() == b["low"].get<double>());
    BOOST_TEST(pts.back()["value"].get<double>() == b["high"].get<double>());
    for (const auto& l : b["labels"]) BOOST_TEST(pts[l["point"].get<std::size_t>()]["label"] == l["label"]);
    if (b["structure"] != "21") continue;
    const auto& mid = pts[pts.size() / 2];
    std::ostringstream w;
    w << std::setprecision(17) << mid["value"].get<double>();
    const nlohmann::json s = json_of("solve --structure 21 --omega " + w.str() + " --json");
    std::vector<double> xa, xs;
    for (const auto& p : mid["points"]) xa.push_back(p["x"].get<double>());
    for (const auto& p : s["points"]) xs.push_back(p["x"].get<double>());
    std::sort(xa.begin(), xa.end());
    std::sort(xs.begin(), xs.end());
    BOOST_REQUIRE(xa.size() == xs.size());
    for (std::size_t k = 0; k < xa.size(); ++k) BOOST_TEST(std::abs(xa[k] - xs[k]) <= 1e-8);
  }
}

// Only the command named on the command line gets its options built; the others are names and
// descriptions. The program's help lists every command, and each command's help its own options
// (and only its own), as when all seven were built.
BOOST_AUTO_TEST_CASE(help_lists_every_command_and_each_command_its_own_options) {
  const Run top = run_cli("--help");
  BOOST_TEST(top.status == 0, top.err);
  const std::map<std::string, std::string> own = {{"simulate", "--periods"}, {"solve", "--structure"}, {"continue", "--direction"},
                                                  {"atlas", "--from"},       {"sweep", "--points"},     {"regions", "--yrange"},
                                                  {"sliding", "--scene"}};
  for (const auto& [name, option] : own) {
    BOOST_TEST(std::regex_search(top.out, std::regex("\\n  " + name + " +[a-z]")), name << " with its description in: " << top.out);
    const Run sub = run_cli(name + " --help");
    BOOST_TEST(sub.status == 0, name << ": " << sub.err);
    BOOST_TEST(sub.out.find(option) != std::string::npos, name << " --help lists " << option << ": " << sub.out);
  }
  // The program's help flag before the command is that command's help, with its options.
  const Run before = run_cli("--help solve");
  BOOST_TEST(before.status == 0, before.err);
  BOOST_TEST(before.out.find("--structure") != std::string::npos, "--help solve lists --structure: " << before.out);
  // An option of another command is refused with its name, not accepted silently.
  expect_bad("solve --structure 21 --yrange 1,2", {"--yrange"});
}

// Issue 26, item 10: the atlas names what bounds each branch's interval. A branch that turns back
// at a fold was listed "range-end" there; a range-end is only a bound of the range, in the text,
// the JSON (ends and labels), the CSV and the Markdown alike.
BOOST_AUTO_TEST_CASE(atlas_ends_are_named_by_what_they_are, *boost::unit_test::label("slow")) {
  const auto dir = std::filesystem::temp_directory_path() / ("stickslip-test-ends-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string scene = "atlas --s 40 --from 0.6 --to 0.7";
  const Run r = run_cli(scene + " --json --csv " + (dir / "a.csv").string() + " --markdown " + (dir / "a.md").string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  int folds = 0;
  for (const auto& b : j["branches"]) {
    for (const char* side : {"low", "high"}) {
      const std::string name = b[std::string(side) + "_event"];
      const double v = b[side], bound = std::string(side) == "low" ? 0.6 : 0.7;
      BOOST_TEST((name != "range-end" || std::abs(v - bound) < 1e-9), b["structure"] << " " << side << " at " << v << ": range-end");
      folds += name == "fold";
    }
    for (const auto& l : b["labels"])
      if (l["event"] == "range-end") BOOST_TEST((std::abs(l["value"].get<double>() - 0.6) < 1e-9 || std::abs(l["value"].get<double>() - 0.7) < 1e-9));
  }
  BOOST_TEST(folds > 0);
  const Run t = run_cli(scene);
  BOOST_REQUIRE(t.status == 0);
  const std::string csv = slurp(dir / "a.csv"), md = slurp(dir / "a.md");
  auto count = [](const std::string& s, const std::string& w) {
    std::size_t n = 0;
    for (std::size_t i = s.find(w); i != std::string::npos; i = s.find(w, i + 1)) ++n;
    return n;
  };
  // Each output names the same ends: as many folds in each, and range-ends only at the bounds.
  BOOST_TEST(count(t.out, "fold") == static_cast<std::size_t>(folds), t.out);
  BOOST_TEST(count(csv, ",fold") == static_cast<std::size_t>(folds), csv);
  BOOST_TEST(count(md, "| fold |") >= 1u, md);
  std::istringstream lines(t.out);
  for (std::string line; std::getline(lines, line);)
    if (line.find("range-end") != std::string::npos)
      BOOST_TEST((line.find("(0.6,") != std::string::npos || line.find(", 0.7)") != std::string::npos), line);
  std::filesystem::remove_all(dir);
}

// Issue 26, item 6: an orbit asked as a power of a shorter word with N divisible alike is that
// word's orbit traversed k times, and solve and continue say so; 201, N = 1 itself is no repeat.
BOOST_AUTO_TEST_CASE(a_repeated_word_is_reported_as_its_root) {
  const Run r = run_cli("solve --structure \"(201)^2\" --periods 2 --omega 60 --json");
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST(j.value("repeats", std::string()) == "the orbit of 201, N = 1 traversed 2 times");
  const Run single = run_cli("solve --structure 201 --omega 60 --json");
  BOOST_TEST(!nlohmann::json::parse(single.out).contains("repeats"));
  const Run c = run_cli("continue --structure \"(201)^2\" --periods 2 --from 60 --to 61");
  BOOST_TEST(c.out.find("the start is the orbit of 201, N = 1 traversed 2 times") != std::string::npos, c.out);
}

namespace {
// The right ends of the whitespace-separated words of a line.
std::vector<std::size_t> word_ends(const std::string& line) {
  std::vector<std::size_t> ends;
  for (std::size_t i = 0; i < line.size(); ++i)
    if (line[i] != ' ' && (i + 1 == line.size() || line[i + 1] == ' ')) ends.push_back(i + 1);
  return ends;
}
}  // namespace

// Tables size their columns from the values (issue 26, item 19): at A0 = 1e12 every column's
// values still end where the column ends in every row, and each header label sits over its column.
BOOST_AUTO_TEST_CASE(tables_stay_aligned_for_large_magnitudes) {
  for (const char* args : {"simulate --A0 1e12", "solve --structure 21 --omega 4 --A0 1e12"}) {
    const Run r = run_cli(args);
    BOOST_TEST_REQUIRE(r.status == 0, args << ": " << r.err);
    std::istringstream in(r.out);
    std::string line;
    std::vector<std::size_t> header;
    std::vector<std::vector<std::size_t>> rows;
    while (std::getline(in, line)) {
      if (line.rfind("  map ", 0) == 0) header = word_ends(line);
      else if (!header.empty() && line.rfind("  P", 0) == 0) rows.push_back(word_ends(line));
    }
    BOOST_TEST_REQUIRE(rows.size() >= 2, args);
    for (const auto& row : rows) {
      BOOST_TEST_REQUIRE(row.size() == header.size(), args);
      BOOST_TEST((row == rows.front()), args << ": a row's columns end elsewhere than the first row's");
    }
    for (std::size_t i = 1; i < header.size(); ++i)
      BOOST_TEST((header[i] <= rows[0][i] && header[i] > rows[0][i - 1]), args << ": header label " << i << " is not over its column");
  }
}

// lyapunov: the spectrum as JSON, the stick's collapse as null with its reason; bad windows exit 2.
BOOST_AUTO_TEST_CASE(lyapunov_end_to_end) {
  const Run r = run_cli("lyapunov --omega 2 --periods 50 --transient 100 --json");
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["structure"] == "0201");
  // The contract's names: "exponents" per unit time, "per_period", "error".
  BOOST_TEST(j["exponents"][0].get<double>() < 0.0);
  BOOST_TEST(std::abs(j["per_period"][0].get<double>() - j["exponents"][0].get<double>() * j["period"].get<double>()) < 1e-12);
  BOOST_TEST(j["error"][0].get<double>() >= 0.0);
  BOOST_TEST(j["exponents"][1].is_null());
  BOOST_TEST(j["per_period"][1].is_null());
  BOOST_TEST(j["collapsed"] == nlohmann::json({false, true}));
  BOOST_TEST(j["two_routes"].is_null());
  const Run t = run_cli("lyapunov --omega 2 --periods 50 --transient 100 --two-routes");
  BOOST_TEST(t.status == 0, t.err);
  BOOST_TEST(t.out.find("lambda2 = −∞ (collapsed by a stick") != std::string::npos, t.out);  // no "inf" word in a report (the fuzz contract)
  BOOST_TEST(t.out.find("by two nearby trajectories") != std::string::npos, t.out);
  expect_bad("lyapunov --periods 0", {"--periods 0", "periods = 0", "[2, "});
  expect_bad("lyapunov --transient -5", {"--transient -5", "[0, "});
  expect_bad("lyapunov --two-routes --separation 0.5", {"--separation 0.5", "(1e-14, 1e-2)"});
  expect_bad("lyapunov --A0 0", {"A0 = 0"});
}

// simulate --section: each kind's points in the JSON and the CSV; a section the motion never meets
// exits 1 with one line; an unknown kind exits 2.
BOOST_AUTO_TEST_CASE(simulate_sections_end_to_end) {
  const auto csv = temp_name("csv");
  const Run s = run_cli("simulate --omega 2 --periods 30 --section stroboscopic --json --csv " + csv.string());
  BOOST_TEST_REQUIRE(s.status == 0, s.err);
  const auto j = nlohmann::json::parse(s.out);
  BOOST_TEST(j["section_kind"] == "stroboscopic");
  BOOST_TEST_REQUIRE(j["section"].size() == 30u);  // rows [phase, x, v], the phase Ωt along the run
  for (std::size_t k = 0; k < 30; ++k) {
    BOOST_TEST(j["section"][k].size() == 3u);
    BOOST_TEST(j["section"][k][0].get<double>() == 2.0 * M_PI * static_cast<double>(k + 1), boost::test_tools::tolerance(1e-12));
  }
  BOOST_TEST(lines(csv_body(slurp(csv))) == 31);  // the header and a row per point
  std::filesystem::remove(csv);
  const Run k = run_cli("simulate --omega 2 --periods 30 --section stick --json");
  BOOST_TEST_REQUIRE(k.status == 0, k.err);
  const auto jk = nlohmann::json::parse(k.out);
  std::size_t sticks = 0;
  for (const auto& m : jk["section_maps"]) sticks += m == 0;
  BOOST_TEST(sticks == jk["section"].size());
  BOOST_TEST(sticks >= 58u);
  const auto png = temp_name("png");
  const Run v = run_cli("simulate --omega 2 --periods 30 --section V --plot " + png.string());
  BOOST_TEST(v.status == 0, v.err);
  BOOST_TEST(v.out.find("section V: ") != std::string::npos, v.out);
  BOOST_TEST(std::filesystem::exists(png));
  BOOST_TEST(std::filesystem::file_size(png) > 1000u);
  std::filesystem::remove(png);
  const Run nm = run_cli("simulate --V 100 --y0 0 --periods 30 --section stick");
  BOOST_TEST(nm.status == 1);
  BOOST_TEST(lines(nm.err) == 1, nm.err);
  BOOST_TEST(nm.err.find("never meets the stick section") != std::string::npos, nm.err);
  BOOST_TEST(nm.out.empty(), nm.out);
  expect_bad("simulate --section poincare", {"--section poincare", "stroboscopic, stick, V"});
  expect_bad("simulate --A0 0 --section stroboscopic", {"A0 = 0"});
}

// basins: two coexisting attractors, each confirmed by solve; JSON, the CSV's label grid, the plot;
// bad grids, ranges and coordinates exit 2 with one line.
BOOST_AUTO_TEST_CASE(basins_end_to_end) {
  const std::string scene = "basins --s 40 --A0 60 --omega 1.3 --x x0 --y y0 --xrange -8,8 --yrange -8,8 --grid 8x6";
  const auto csv = temp_name("csv"), png = temp_name("png");
  const Run r = run_cli(scene + " --json --csv " + csv.string() + " --plot " + png.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["labels"].size() == 6u);
  BOOST_TEST(j["labels"][0].size() == 8u);
  BOOST_TEST_REQUIRE(j["attractors"].size() == 2u);
  int counted = j["unsettled"]["count"];
  for (std::size_t k = 0; k < 2; ++k) {
    BOOST_TEST(j["attractors"][k]["confirmed"] == true);
    int in_grid = 0;
    for (const auto& row : j["labels"])
      for (const auto& l : row) in_grid += l == int(k);
    BOOST_TEST(j["attractors"][k]["count"] == in_grid);
    counted += in_grid;
  }
  BOOST_TEST(counted == 48);
  // The contract's "fractions" by structure, the label grid's shares.
  BOOST_TEST(j["fractions"].size() == 3u);
  BOOST_TEST(j["fractions"]["unsettled"].get<double>() == j["unsettled"]["count"].get<double>() / 48.0);
  for (std::size_t k = 0; k < 2; ++k)
    BOOST_TEST(j["fractions"][j["attractors"][k]["structure"].get<std::string>()].get<double>() ==
               j["attractors"][k]["count"].get<double>() / 48.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(lines(csv_body(slurp(csv))) == 49);  // the header and a row per start
  BOOST_TEST(std::filesystem::file_size(png) > 1000u);
  std::filesystem::remove(csv);
  std::filesystem::remove(png);
  const Run t = run_cli(scene);
  BOOST_TEST(t.status == 0, t.err);
  BOOST_TEST(t.out.find("(20)^2, N = 1") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("solved: admissible, stable") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("unsettled") != std::string::npos, t.out);
  expect_bad("basins --xrange 0,1 --yrange 0,1 --grid 0x10", {"--grid \"0x10\"", "1 to 2000"});
  expect_bad("basins --xrange 0,1 --yrange 0,1 --grid 10", {"--grid \"10\"", "NxM"});
  expect_bad("basins --xrange 3,-3 --yrange 0,1", {"--xrange 3,-3", "below the second"});
  expect_bad("basins --x v0 --xrange 0,1 --yrange 0,1", {"\"v0\"", "x0, y0, phase0"});
  expect_bad("basins --x y0 --y y0 --xrange 0,1 --yrange 0,1", {"both y0", "two different coordinates"});
  expect_bad("basins --A0 0 --xrange 0,1 --yrange 0,1", {"A0 = 0"});
}

// sweep --cloud K --lyapunov around the chaotic scene: each value keeps its last K stroboscopic
// points (a periodic value's tail repeats after N periods, an unsettled one's do not), λ1 per value (negative
// on every periodic value, positive only where the motion did not settle), the plot's three panels;
// without the flags the JSON has neither.
BOOST_AUTO_TEST_CASE(sweep_cloud_and_lyapunov) {
  const std::string sweep = "sweep --s 60 --d1 0.1 --from 1.4 --to 1.65 --points 20";
  const auto png = temp_name("png");
  const Run r = run_cli(sweep + " --cloud 40 --lyapunov --json --plot " + png.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  int chaotic = 0, periodic = 0;
  for (const auto& s : j["samples"]) {
    BOOST_TEST_REQUIRE(s.contains("cloud"));
    BOOST_TEST_REQUIRE(s["lyapunov"].is_number());
    const double l1 = s["lyapunov"];
    std::set<long long> xs;  // the cloud's x to 1e-6
    for (const auto& q : s["cloud"]) xs.insert(std::llround(double(q[0]) * 1e6));
    if (s["steady"] == "periodic") {
      ++periodic;
      BOOST_TEST(l1 < 0.0, s["value"]);
      // The run stops once settled: the cloud's tail repeats after N forcing periods.
      const auto& c = s["cloud"];
      const std::size_t n = c.size(), N = s["periods"];
      BOOST_TEST_REQUIRE(n > N);
      BOOST_TEST(std::abs(double(c[n - 1][0]) - double(c[n - 1 - N][0])) < 1e-6, s["value"]);
      BOOST_TEST(std::abs(double(c[n - 1][1]) - double(c[n - 1 - N][1])) < 1e-6, s["value"]);
    } else {
      BOOST_TEST(s["cloud"].size() == 40u);
      BOOST_TEST(xs.size() > 20u, s["value"]);
      chaotic += l1 > 0.01;
    }
    if (l1 > 0.01) BOOST_TEST(s["steady"] == "unsettled", s["value"]);
  }
  BOOST_TEST(periodic >= 5);
  BOOST_TEST(chaotic >= 3);
  BOOST_TEST(std::filesystem::file_size(png) > 1000u);
  std::filesystem::remove(png);
  const Run t = run_cli(sweep + " --lyapunov");
  BOOST_TEST(t.status == 0, t.err);
  BOOST_TEST(t.out.find("largest Lyapunov exponent > 0 at ") != std::string::npos, t.out);
  const Run plain = run_cli(sweep + " --json");
  BOOST_TEST_REQUIRE(plain.status == 0, plain.err);
  const auto k = nlohmann::json::parse(plain.out);
  BOOST_TEST(!k["samples"][0].contains("cloud"));
  BOOST_TEST(!k["samples"][0].contains("lyapunov"));
  expect_bad(sweep + " --cloud -1", {"--cloud"});
  expect_bad("sweep --A0 0 --param V --from 1 --to 2 --points 2 --lyapunov", {"need forcing", "A0 = 0"});
}

namespace {
// The rows of a kept plot data file (blank lines, which break a curve, left out).
std::vector<std::vector<double>> data_rows(const std::filesystem::path& file) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(slurp(file));
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    std::vector<double> row;
    for (std::string w; l >> w;) row.push_back(std::stod(w));
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}
}  // namespace

// Issue 23: the atlas reports each period-doubling cascade's Feigenbaum ratios, computed from the
// doublings it located (the JSON's values), and where the cascade was left, with the reason.
BOOST_AUTO_TEST_CASE(atlas_reports_the_feigenbaum_ratios_and_where_a_cascade_was_left) {
  const std::string atlas = "atlas --omega 3 --param d2 --from -1.75 --to -1.5";
  const Run t = run_cli(atlas);
  BOOST_TEST_REQUIRE(t.status == 0, t.err);
  BOOST_TEST(t.out.find("period-doubling cascade from 21201, N = 2, doublings at d2 =") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("Feigenbaum ratios (v_k - v_(k-1)) / (v_(k+1) - v_k): δ_1 = ") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("left: (21201)^(2^k), k >= 3, unresolved (depth limit: ") != std::string::npos, t.out);
  const Run j = run_cli(atlas + " --json");
  BOOST_TEST_REQUIRE(j.status == 0, j.err);
  const auto a = nlohmann::json::parse(j.out);
  bool seen = false;
  for (const auto& c : a["cascades"]) {
    const auto& d = c["doublings"];
    BOOST_TEST_REQUIRE(c["feigenbaum_ratios"].size() == (d.size() >= 2 ? d.size() - 2 : 0));
    for (std::size_t k = 1; k + 1 < d.size(); ++k) {
      const double v0 = d[k - 1]["value"], v1 = d[k]["value"], v2 = d[k + 1]["value"];
      BOOST_TEST(double(c["feigenbaum_ratios"][k - 1]["delta"]) == (v1 - v0) / (v2 - v1), boost::test_tools::tolerance(1e-12));
    }
    BOOST_TEST(!std::string(c["left"]).empty());
    BOOST_TEST(std::string(c["why"]).find(std::string(c["end"])) == 0, c["why"]);  // the reason is named first
    seen = seen || (c["first"] == "21201" && d.size() == 3u && c["end"] == "depth limit");
  }
  BOOST_TEST(seen, a["cascades"].dump());
}

// Issue 23: --measure NAME draws an orbit measure in fig13's lower panel: the plotted column is
// the JSON's "measures" at the same points; a name that is no measure exits 2 listing them.
BOOST_AUTO_TEST_CASE(plot_measure_draws_the_json_measures) {
  const auto dir = plot_dir("measure");
  const Run r = run_cli("continue --structure 201 --from 3 --to 3.6 --direction up --json --measure amplitude --plot " +
                        (dir / "m.png").string() + " --keep-plot-data " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto b = nlohmann::json::parse(r.out);
  std::map<double, double> measure;  // value -> amplitude
  for (const auto& p : b["points"]) measure[p["value"]] = p["measures"]["amplitude"];
  std::size_t rows = 0;
  for (const char* f : {"b0_ms.dat", "b0_mu.dat"}) {
    if (!std::filesystem::exists(dir / f)) continue;
    for (const auto& row : data_rows(dir / f)) {
      const auto near = measure.lower_bound(row[0] - 1e-10);
      BOOST_TEST_REQUIRE((near != measure.end() && std::abs(near->first - row[0]) <= 1e-10), row[0]);
      BOOST_TEST(row[1] == near->second, boost::test_tools::tolerance(1e-10));
      ++rows;
    }
  }
  BOOST_TEST(rows >= measure.size());
  const std::string gp = slurp(dir / "plot.gp");
  BOOST_TEST(gp.find("set ylabel \"peak-to-peak amplitude max x − min x\"") != std::string::npos);
  BOOST_TEST(!std::filesystem::exists(dir / "b0_0xs.dat"));  // not the switching displacements
  std::filesystem::remove_all(dir);
  expect_bad("continue --structure 201 --from 3 --measure width --plot m.png", {"--measure width", "period", "stick_fraction", "amplitude"});
  expect_bad("continue --structure 201 --from 3 --measure period", {"--measure period", "--plot"});
  expect_bad("atlas --from 3 --to 3.5 --measure widths --plot d", {"--measure widths", "amplitude"});
}

// Issue 23: atlas --cloud K draws fig12 as the stroboscopic section: the sweep's last K section
// points of every value and the branches' own stroboscopic x over them, stable solid and unstable
// dashed; without --cloud fig12 is the switching points as before.
BOOST_AUTO_TEST_CASE(atlas_cloud_draws_the_section_points_with_the_branches_over_them) {
  const auto dir = plot_dir("cloud"), keep = plot_dir("cloud-keep");
  const std::string atlas = "atlas --from 2.5 --to 3.5 --sweep-points 12 --plot " + dir.string() + " --keep-plot-data " + keep.string();
  const Run r = run_cli(atlas + " --cloud 5");
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
  const auto cloud = data_rows(keep / "fig12" / "cloud.dat");
  std::map<double, int> per_value;
  for (const auto& row : cloud) ++per_value[row[0]];
  BOOST_TEST(per_value.size() == 12u);
  for (const auto& [v, n] : per_value) BOOST_TEST((n >= 1 && n <= 5), v << ": " << n);
  const std::string gp = slurp(keep / "fig12" / "plot.gp");
  BOOST_TEST(gp.find("'cloud.dat' u 1:2 w p pt 7 ps 0.15") != std::string::npos);
  BOOST_TEST(std::regex_search(gp, std::regex("'strobe[0-9]+_0s\\.dat' u 1:2 w l lw [0-9.]+ dt 1 ")));
  BOOST_TEST(gp.find("cloud.dat") < gp.find("strobe"));  // the branches drawn over the cloud
  BOOST_TEST(std::filesystem::file_size(dir / "fig12.png") > 1000u);
  std::filesystem::remove_all(keep);
  const Run plain = run_cli(atlas);
  BOOST_TEST_REQUIRE(plain.status == 0, plain.err);
  BOOST_TEST(!std::filesystem::exists(keep / "fig12" / "cloud.dat"));
  BOOST_TEST(slurp(keep / "fig12" / "plot.gp").find("strobe") == std::string::npos);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(keep);
  expect_bad("atlas --from 2.5 --to 3.5 --cloud 0 --plot d", {"--cloud"});
  expect_bad("atlas --from 2.5 --to 3.5 --cloud 5", {"--cloud 5", "--plot"});
}
