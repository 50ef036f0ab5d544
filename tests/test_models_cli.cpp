// The models beyond the paper end to end (docs/models.md): the example scenes' orbits and branches,
// each confirmed by the independent simulator on both sides of every branch end; every command on
// the new scenes; and the bad input of the new keys and flags.
#define BOOST_TEST_MODULE models_cli
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <regex>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using namespace stickslip::testing;
using nlohmann::json;

namespace {

const std::string kModels = std::string(STICKSLIP_EXAMPLES_DIR) + "/models/";

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

json run_json(const std::string& args) {
  const Run r = run_cli(args + " --json");
  BOOST_REQUIRE_MESSAGE(r.status == 0, args << ": " << r.err);
  return json::parse(r.out);
}

// The simulator started at (x, phase) on y = V at parameter value v settles on `structure`.
std::string settles_on(const std::string& scene, const std::string& param, double v, double x, double phase) {
  const Run r = run_cli("simulate --scene " + scene + " --" + param + " " + exact(v) + " --x0 " + exact(x) + " --phase0 " +
                        exact(phase) + " --periods 400 --json");
  if (r.status != 0) return "(" + r.err + ")";
  const json j = json::parse(r.out);
  return j["structure"].is_null() ? "(unsettled)" : j["structure"].get<std::string>();
}

void expect_bad(const std::string& args, const std::vector<std::string>& fragments) {
  const Run r = run_cli(args);
  BOOST_TEST(r.status == 2, args << " -> exit " << r.status);
  BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, args << ": " << r.err);
  for (const auto& f : fragments) BOOST_TEST(r.err.find(f) != std::string::npos, args << ": '" << f << "' not in " << r.err);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_model_examples_reproduce_their_orbits_and_the_simulator_agrees) {
  int n = 0;
  for (const char* name : {"static-friction", "stribeck-exponential", "duffing"}) {
    const std::string scene = kModels + name + ".toml";
    std::ifstream in(kModels + name + ".expected.json");
    const json expected = json::parse(in);
    const json got = run_json("solve --scene " + scene);
    BOOST_TEST(got["structure"] == expected["structure"], name);
    BOOST_TEST(got["admissible"] == expected["admissible"], name);
    BOOST_TEST(got["stable"] == expected["stable"], name);
    BOOST_REQUIRE(got["points"].size() == expected["points"].size());
    for (std::size_t k = 0; k < got["points"].size(); ++k) {
      BOOST_TEST(got["points"][k]["map"] == expected["points"][k]["map"]);
      BOOST_TEST(std::abs(got["points"][k]["x"].get<double>() - expected["points"][k]["x"].get<double>()) <= 1e-8, name);
      BOOST_TEST(std::abs(got["points"][k]["phase"].get<double>() - expected["points"][k]["phase"].get<double>()) <= 1e-8, name);
    }
    // The report says which flow each domain used.
    const bool linear = std::string(name) == "static-friction";
    BOOST_TEST(got["flows"]["1"] == (linear ? "exact" : "numeric"));
    BOOST_TEST(got["flows"]["2"] == (linear ? "exact" : "numeric"));
    // The simulator, started on the expected orbit's first point, settles on it through its points.
    const json& pts = expected["points"];
    const json sim = run_json("simulate --scene " + scene + " --x0 " + exact(pts[0]["x"].get<double>()) + " --phase0 " +
                              exact(pts[0]["phase"].get<double>()) + " --periods 200");
    BOOST_TEST(sim["structure"] == expected["structure"], name);
    for (const auto& q : pts) {
      double best = INFINITY;
      for (const auto& w : sim["points"]) {
        const double dphi = std::remainder(w["phase"].get<double>() - q["phase"].get<double>(), 2.0 * M_PI);
        best = std::min(best, std::max(std::abs(w["x"].get<double>() - q["x"].get<double>()), std::abs(dphi)));
      }
      BOOST_TEST(best <= 1e-7, name << ": expected point is " << best << " from the simulation");
    }
    ++n;
  }
  BOOST_TEST(n == 3);
}

BOOST_AUTO_TEST_CASE(the_model_examples_branches_end_where_the_simulator_changes_structure) {
  for (const char* name : {"static-friction", "stribeck-exponential", "duffing"}) {
    const std::string scene = kModels + name + ".toml";
    std::ifstream in(kModels + name + ".expected.json");
    const json expected = json::parse(in)["branch"];
    const std::string s = expected["structure"];
    const json b = run_json("continue --scene " + scene + " --structure " + s + " --from " + exact(expected["from"].get<double>()));
    BOOST_REQUIRE(b["ends"].size() == expected["ends"].size());
    for (std::size_t i = 0; i < b["ends"].size(); ++i) {
      const json &e = b["ends"][i], &x = expected["ends"][i];
      BOOST_TEST(e["direction"] == x["direction"], name);
      BOOST_TEST(e["event"] == x["event"], name);
      BOOST_TEST(e["next_structure"] == x["next_structure"], name);
      const double v = e["value"].get<double>();
      BOOST_TEST(std::abs(v - x["value"].get<double>()) <= 1e-7 * std::max(1.0, std::abs(v)), name);
      // Both sides by the simulator, started from the orbit at the end: inside, the branch's
      // structure; beyond, the one the event names.
      const bool up = e["direction"] == "up";
      const json& end = up ? b["points"].back() : b["points"].front();
      BOOST_REQUIRE(std::abs(end["value"].get<double>() - v) <= 1e-9 * std::max(1.0, std::abs(v)));
      const double x0 = end["points"][0]["x"], phase0 = end["points"][0]["phase"];
      const double dv = 1e-3 * std::max(1.0, std::abs(v)) * (up ? 1.0 : -1.0);
      BOOST_TEST(settles_on(scene, "omega", v - dv, x0, phase0) == s, name << " inside the " << e["direction"] << " end");
      const std::string beyond = settles_on(scene, "omega", v + dv, x0, phase0);
      if (x["next_structure"].is_null())  // a discontinuous transition names nothing: the structure changes
        BOOST_TEST((beyond != s && beyond[0] != '('), name << " beyond the " << e["direction"] << " end: " << beyond);
      else
        BOOST_TEST(beyond == x["next_structure"].get<std::string>(), name << " beyond the " << e["direction"] << " end");
    }
  }
}

BOOST_AUTO_TEST_CASE(every_command_runs_on_the_new_scenes) {
  const std::string stribeck = kModels + "stribeck-exponential.toml", statics = kModels + "static-friction.toml";
  // atlas: on the static-friction scene, the 21 and 201 branches meet where 21's crossing becomes a
  // stick and 201's stick vanishes (one event, found from both sides).
  const json a = run_json("atlas --scene " + statics + " --from 30 --to 60");
  bool found = false;
  for (const auto& e : a["events"]) found = found || std::abs(e["value"].get<double>() - 45.6456612661) < 1e-8;
  BOOST_TEST(found, a["events"].dump());
  BOOST_TEST(a["flows"]["1"] == "exact");
  // sweep: the brute-force simulation on a numeric scene agrees with the continued branch.
  const json sw = run_json("sweep --scene " + stribeck + " --from 5 --to 30 --points 6 --threads 2");
  for (const auto& q : sw["samples"]) BOOST_TEST(q["structure"] == "21", q.dump());
  // regions: a small window of a numeric scene maps, and names the 21 / 201 boundary.
  const Run r = run_cli("regions --scene " + stribeck + " --y A0 --xrange 30,40 --yrange 85,95 --lines 1 --columns 1 --json");
  BOOST_TEST(r.status == 0, r.err);
  if (r.status == 0) {
    const json j = json::parse(r.out);
    bool boundary = false;
    for (const auto& c : j["curves"])
      for (const auto& s : c["between"]) boundary = boundary || s == "201";
    BOOST_TEST(boundary, r.out.substr(0, 400));
  }
}

BOOST_AUTO_TEST_CASE(bad_model_input_exits_2_with_one_line) {
  expect_bad("simulate --s1 20", {"s1 = 20", "must be >= b1 = 30"});
  expect_bad("simulate --s2 -20", {"s2 = -20", "must be <= b2 = -30"});
  expect_bad("simulate --friction exponential --s 40 --vs 0", {"vs = 0", "must be > 0"});
  expect_bad("solve --structure 21 --omega 4 --vs -1", {"vs = -1", "must be > 0"});
  expect_bad("simulate --delta 0", {"delta = 0", "must be > 0"});
  expect_bad("simulate --friction stribeck", {"--friction", "stribeck", "coulomb"});
  expect_bad("simulate --rtol 1e-15", {"rtol = 1e-15", "(1e-14, 1e-2)"});
  expect_bad("continue --structure 21 --from 4 --rtol 0.05", {"rtol = 0.05", "(1e-14, 1e-2)"});
  expect_bad("simulate --flow exact --friction exponential --s 40", {"flow = exact", "exponential slip law", "auto or numeric"});
  expect_bad("solve --structure 21 --omega 4 --flow exact --cubic 3", {"flow = exact", "cubic spring"});
  expect_bad("simulate --flow magic", {"--flow", "magic", "auto"});
  expect_bad("simulate --cubic nan", {"cubic1 = nan", "finite"});
  const auto p = std::filesystem::temp_directory_path() / "stickslip-bad-model.toml";
  auto scene = [&](const std::string& text) {
    std::ofstream(p) << text;
    return "simulate --scene " + p.string();
  };
  expect_bad(scene("[parameters]\nvs = \"slow\"\n"), {":2:", "vs = 'slow' must be a number"});
  expect_bad(scene("[parameters]\ns1 = 10\n"), {"s1 = 10", "must be >= b1"});
  expect_bad(scene("[flow]\nkind = \"fast\"\n"), {":2:", "[flow] kind = \"fast\"", "\"auto\""});
  expect_bad(scene("[flow]\nrtol = \"tight\"\n"), {":2:", "[flow] rtol = 'tight' must be a number"});
  expect_bad(scene("[flow]\nsteps = 3\n"), {"unknown key 'steps' in [flow]", "kind, rtol"});
  expect_bad(scene("flow = 3\n"), {"[flow] must be a table, not flow = 3"});
  std::filesystem::remove(p);
}

BOOST_AUTO_TEST_CASE(a_softening_spring_that_escapes_says_so) {
  const Run r = run_cli("simulate --cubic -2 --omega 4");
  BOOST_TEST(r.status == 1);
  BOOST_TEST(r.err.find("escapes to infinity") != std::string::npos, r.err);
  BOOST_TEST(r.out.find("nan") == std::string::npos);
  const Run s = run_cli("solve --structure 21 --omega 4 --cubic -2");
  BOOST_TEST(s.status == 1, s.err);
  BOOST_TEST(s.out.find("nan") == std::string::npos);
}

// Issue 26, item 12: on a numeric flow "located to" includes the flow's error. At --rtol 1e-6 the
// Stribeck branch's ends lie 2e-6 and 2.5e-5 from where a run at rtol 1e-12 puts them, while the
// bracket alone said 3e-13: each end's stated accuracy covers its distance to the tight run.
BOOST_AUTO_TEST_CASE(located_to_covers_the_numeric_flows_error) {
  const std::string scene = "continue --scene " + kModels + "stribeck-exponential.toml --from 4";
  const json tight = run_json(scene + " --rtol 1e-12 --json");
  const Run loose = run_cli(scene + " --rtol 1e-6");
  BOOST_REQUIRE_MESSAGE(loose.status == 0, loose.err);
  std::istringstream in(loose.out);
  std::string line;
  int ends = 0;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, std::regex("(up|down) end: +stick-onset at omega = ([-0-9.e+]+) \\(located to ([-0-9.e+]+)"))) continue;
    const double at = std::stod(m[2]), accuracy = std::stod(m[3]);
    for (const json& e : tight["ends"])
      if (e["direction"] == m[1].str()) {
        const double off = std::abs(at - e["value"].get<double>());
        BOOST_TEST(off <= accuracy, line << ": off by " << off << " from the rtol 1e-12 run");
        BOOST_TEST(accuracy <= 100.0 * off, line << ": the stated accuracy is far looser than the error");
        ++ends;
      }
  }
  BOOST_TEST(ends == 2, loose.out);
  // The JSON's "accuracy" of each end says the same.
  const json j = run_json(scene + " --rtol 1e-6 --json");
  for (std::size_t i = 0; i < 2; ++i) {
    const double off = std::abs(j["ends"][i]["value"].get<double>() - tight["ends"][i]["value"].get<double>());
    BOOST_TEST(j["ends"][i]["accuracy"].get<double>() >= off, "end " << i);
    BOOST_TEST(j["ends"][i]["relocated_at_rtol"] == 1e-9);
  }
}

// The same for an NM branch's grazing end (the exponential belt's cycle, in V), whose stated
// accuracy covers its distance to a run at rtol 1e-12; its Hopf end is located on steady
// sliding, which no flow integrates, and says only its bracket.
BOOST_AUTO_TEST_CASE(located_to_of_nm_ends_covers_the_numeric_flows_error) {
  const std::string scene = "continue --scene " + std::string(STICKSLIP_EXAMPLES_DIR) +
                            "/self-excited/exponential-belt.toml --structure NM --param V --from 1.65 --to 3";
  const json tight = run_json(scene + " --rtol 1e-12 --json");
  const Run r = run_cli(scene);
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  std::smatch m;
  BOOST_REQUIRE_MESSAGE(std::regex_search(r.out, m, std::regex("up end \\(EP2\\): +grazing at V = ([-0-9.e+]+) \\(located to ([-0-9.e+]+)")), r.out);
  const double off = std::abs(std::stod(m[1]) - tight["ends"][1]["value"].get<double>());
  BOOST_TEST(tight["ends"][1]["kind"] == "grazing");
  BOOST_TEST(off <= std::stod(m[2]), m[0] << ": off by " << off << " from the rtol 1e-12 run");
  BOOST_TEST(std::regex_search(r.out, std::regex("down end \\(EP1\\): Hopf at V = [-0-9.e+]+ \\(located to < [-0-9.e+]+\\);")), r.out);
}
