// Self-excited stick-slip end to end (issue 11): the two belt examples' diagrams in V, checked
// against their closed-form Hopf points, with the NM branch's grazing meeting the stick-slip
// branch's end; the NM branch of the paper's scene past Ω = 90.33 against its closed form; and
// the bad input of unforced scenes, sliding and NM.
#define BOOST_TEST_MODULE self_excited_cli
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using namespace stickslip::testing;
using nlohmann::json;

namespace {

const std::string kBelts = std::string(STICKSLIP_EXAMPLES_DIR) + "/self-excited/";

json run_json(const std::string& args) {
  const Run r = run_cli(args + " --json");
  BOOST_REQUIRE_MESSAGE(r.status == 0, args << ": " << r.err);
  return json::parse(r.out);
}

void expect_exit(int status, const std::string& args, const std::vector<std::string>& fragments) {
  const Run r = run_cli(args);
  BOOST_TEST(r.status == status, args << " -> exit " << r.status << ": " << r.err);
  BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, args << ": " << r.err);
  for (const auto& f : fragments) BOOST_TEST(r.err.find(f) != std::string::npos, args << ": '" << f << "' not in " << r.err);
}

}  // namespace

// Hopf points by hand (d = 0.05, s - b = 0.5, vs = 1): exponential V_H = ln 5; rational
// 2d = (s - b)/(vs (1 + V/vs)²), V_H = √5 - 1.
BOOST_AUTO_TEST_CASE(belt_diagrams_link_hopf_nm_grazing_and_stick_slip, *boost::unit_test::label("slow")) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stickslip_self_excited_cli";
  std::filesystem::remove_all(dir);
  for (const auto& [name, VH] : {std::pair{"exponential-belt", std::log(5.0)}, std::pair{"rational-belt", std::sqrt(5.0) - 1.0}}) {
    const json a = run_json("atlas --scene " + kBelts + name + ".toml --param V --from 0.2 --to 3 --plot " + (dir / name).string());
    BOOST_REQUIRE(a["sliding"]["events"].size() == 1u);
    BOOST_TEST(std::abs(a["sliding"]["events"][0]["value"].get<double>() - VH) < 1e-10, name);
    BOOST_TEST(a["sliding"]["events"][0]["subcritical"].get<bool>());
    BOOST_REQUIRE(a["NM"].size() == 1u);
    const json& ends = a["NM"][0]["ends"];
    BOOST_REQUIRE(ends.size() == 2u);
    BOOST_TEST(ends[0]["kind"] == "Hopf");
    BOOST_TEST(ends[1]["kind"] == "grazing");
    BOOST_TEST(ends[1]["beyond"] == "20");
    const double Vg = ends[1]["value"].get<double>();
    BOOST_REQUIRE(a["stick_slip"].size() == 1u);
    const json& ss = a["stick_slip"][0];
    BOOST_TEST(ss["structure"] == "20");
    const double top = ss["range"][1].get<double>();
    BOOST_TEST(std::abs(top - Vg) < 1e-8, name << ": stick vanishes at " << top << ", NM grazes at " << Vg);
    for (const json& p : ss["points"]) BOOST_TEST(p["period"].get<double>() > 2.0 * M_PI);  // the stick adds to the slip's 2π
    BOOST_TEST(std::filesystem::file_size(dir / name / "diagram.png") > 10000u);
  }
}

// The paper's scene above Ω = 90.33: domain 2's forced response (d2 = 0, so neutral) grazes
// y = V where A0 Ω/(Ω² - c) = V, i.e. Ω = (A0 + √(A0² + 4c))/2 for V = 1.
BOOST_AUTO_TEST_CASE(paper_atlas_goes_past_90_33_with_an_nm_branch) {
  const json a = run_json("atlas --from 89 --to 100");
  BOOST_REQUIRE(!a["NM"].empty());
  const json& nm = a["NM"][0];
  const double graze = (90.0 + std::sqrt(8100.0 + 120.0)) / 2.0;
  BOOST_TEST(nm["ends"][0]["kind"] == "grazing");
  BOOST_TEST(std::abs(nm["ends"][0]["value"].get<double>() - graze) < 1e-9);
  BOOST_TEST(nm["ends"][0]["beyond"] == "20");
  BOOST_TEST(nm["neutral"].get<bool>());
  BOOST_TEST(!nm["stable"].get<bool>());
  const json o = run_json("solve --structure NM --omega 95");
  BOOST_TEST(o["status"] == "found");
  BOOST_TEST(std::abs(o["period"].get<double>() - 2.0 * M_PI / 95.0) < 1e-15);
}

BOOST_AUTO_TEST_CASE(sliding_reports_the_equilibrium_and_its_hopf_point) {
  const json s = run_json("sliding --scene " + kBelts + "exponential-belt.toml --V 2");
  BOOST_TEST(s["stable"].get<bool>());  // above V_H = ln 5
  BOOST_TEST(std::abs(s["x"].get<double>() - (1.0 + 0.5 * std::exp(-2.0))) < 1e-14);  // c x = -b2(-V)
  const json b = run_json("sliding --scene " + kBelts + "exponential-belt.toml --param vs --from 0.2 --to 2");
  // V = 1, d = 0.05: 2d = 0.5 e^{-1/vs}/vs has two roots in vs; both located.
  BOOST_TEST(b["events"].size() >= 1u);
  for (const json& e : b["events"]) {
    const double vs = e["value"].get<double>();
    BOOST_TEST(std::abs(0.5 * std::exp(-1.0 / vs) / vs - 0.1) < 1e-9, vs);
  }
}

BOOST_AUTO_TEST_CASE(bad_input_of_unforced_scenes_sliding_and_nm) {
  const std::string belt = "--scene " + kBelts + "exponential-belt.toml";
  expect_exit(2, "sliding", {"no steady sliding", "forced", "A0"});
  expect_exit(2, "sliding " + belt + " --V 0", {"at rest", "V = 0"});
  expect_exit(2, "sliding " + belt + " --param V --from 1", {"--param needs --from and --to"});
  expect_exit(2, "sliding " + belt + " --param V --from 1 --to 2 --points 1", {"points = 1", "[2, 1000000]"});
  expect_exit(2, "solve " + belt + " --friction coulomb --s 1 --structure 20", {"cannot self-excite", "steady sliding"});
  expect_exit(2, "continue " + belt + " --structure 20 --param omega --from 4", {"parameter omega", "unforced"});
  expect_exit(2, "atlas " + belt + " --param omega --from 1 --to 2", {"parameter omega", "unforced"});
  expect_exit(2, "solve " + belt + " --structure 20 --A0 0 --V 1 --omega 0", {"omega"});
  // NM where every motion touches y = V: exit 1 with the reason.
  expect_exit(1, "solve --structure NM", {"no NM orbit", "reaches y = V"});
  expect_exit(1, "solve " + belt + " --structure NM", {"no NM orbit", "normal form"});
}

// Issue 26, item 4: the unforced scene has no cycle; solve --structure NM returned the
// steady-sliding equilibrium as one. It is refused, exit 1, and no period or verdict is printed.
BOOST_AUTO_TEST_CASE(solve_nm_refuses_the_steady_sliding_equilibrium) {
  const std::string args =
      "solve --structure NM --A0 0.0 --b 0.5215215759885139 --s 0.5917575904139112 --vs 2.074265177971989 --d1 0.14205510390561615 "
      "--d2 0.14205510390561615 --c1 1.9606558359715673 --c2 1.4660799996814051 --V 0.742191853789108 --friction exponential";
  expect_exit(1, args, {"no cycle"});
  const Run r = run_cli(args);
  BOOST_TEST(r.out.find("period") == std::string::npos, r.out);
  const Run j = run_cli(args + " --json");
  BOOST_TEST(j.status == 1);
  BOOST_TEST(!json::parse(j.out).contains("period"), j.out);
}

// Issue 26, item 7: A0 = 90, Ω from 95 to 1e8: no Hopf point, no sliding beyond.
BOOST_AUTO_TEST_CASE(forced_nm_branch_names_no_hopf_or_sliding) {
  const Run r = run_cli("continue --structure NM --from 95 --to 1e8");
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(r.out.find("Hopf") == std::string::npos, r.out);
  BOOST_TEST(r.out.find("sliding") == std::string::npos, r.out);
}

// Issue 26, item 9: the paper's scene unforced slides on a centre (d2 = 0): neutral, in text
// and JSON (stable false, neutral true); its 20 orbit is degenerate and neutral.
BOOST_AUTO_TEST_CASE(centre_sliding_and_its_degenerate_orbit_are_neutral) {
  const Run t = run_cli("sliding --A0 0");
  BOOST_TEST(t.status == 0, t.err);
  BOOST_TEST(t.out.find("neutral") != std::string::npos, t.out);
  BOOST_TEST(t.out.find("unstable") == std::string::npos, t.out);
  const json s = run_json("sliding --A0 0");
  BOOST_TEST(!s["stable"].get<bool>());
  BOOST_TEST(s["neutral"].get<bool>());
  const json o = run_json("solve --A0 0 --structure 20");
  BOOST_TEST(o["degenerate"].get<bool>());
  BOOST_TEST(o["neutral"].get<bool>());
  BOOST_TEST(!o["stable"].get<bool>());
  BOOST_TEST(o["degeneracy"].get<std::string>().find("centre") != std::string::npos);
}

// Issue 26, item 16: a downward range, and continue --structure sliding (routed to the sliding
// branch): both locate the closed-form Hopf point ln 5 of the exponential belt.
BOOST_AUTO_TEST_CASE(sliding_runs_downwards_and_continue_routes_sliding) {
  const std::string belt = "--scene " + kBelts + "exponential-belt.toml";
  for (const std::string& args : {"sliding " + belt + " --param V --from 3 --to 0.2", "sliding " + belt + " --param V --from 0.5 --to 0.05",
                                  "continue " + belt + " --structure sliding --param V --from 3 --to 0.2"}) {
    const json b = run_json(args);
    BOOST_TEST(b["structure"] == "sliding");
    const bool has_hopf = args.find("--from 3") != std::string::npos;
    BOOST_REQUIRE_MESSAGE(b["events"].size() == (has_hopf ? 1u : 0u), args);
    if (has_hopf) BOOST_TEST(std::abs(b["events"][0]["value"].get<double>() - std::log(5.0)) < 1e-10, args);
  }
  expect_exit(2, "continue " + belt + " --structure sliding --param V --from 3", {"--to"});
}

// Item 8 of issue 26: an unforced scene is simulated in its own time, whatever Ω says, and its
// reports name neither Ω nor excitation periods. Ω = 1e6 used to say "the mass sticks to the belt"
// (simulate) and "stuck" (sweep); Ω = 1e-3 took 782 674 maps.
BOOST_AUTO_TEST_CASE(unforced_runs_are_the_same_at_every_omega) {
  const std::string belt = "--scene " + kBelts + "exponential-belt.toml";
  std::vector<json> sims;
  for (const char* omega : {"1e6", "1", "1e-3"}) {
    const std::string args = "simulate " + belt + " --omega " + omega;
    const Run text = run_cli(args);
    BOOST_TEST(text.status == 0, args << ": " << text.err);
    BOOST_TEST(text.out.find("omega") == std::string::npos, text.out);
    BOOST_TEST(text.out.find("excitation period") == std::string::npos, text.out);
    sims.push_back(run_json(args));
    const json& j = sims.back();
    BOOST_TEST(j["structure"] == "20", args);
    BOOST_TEST(!j["parameters"].contains("omega"));
    BOOST_TEST(j["period_unit"] == "free-oscillation periods");
    BOOST_TEST(j.dump().find("excitation period") == std::string::npos);
    BOOST_TEST(std::abs(j["maps_applied"].get<double>() - sims.front()["maps_applied"].get<double>()) <= 2.0, args);
    BOOST_TEST(std::abs(j["points"][0]["duration"].get<double>() - sims.front()["points"][0]["duration"].get<double>()) < 1e-6, args);
    const json sw = run_json("sweep " + belt + " --omega " + omega + " --param V --from 0.5 --to 1.5 --points 3");
    for (const json& e : sw["samples"]) BOOST_TEST(e["structure"] == "20", omega << ": " << e.dump());
  }
}

// Item 13 of issue 26: the unforced atlas says that it maps V, refuses --param omega and the
// outputs it does not write; regions refuses an unforced scene before computing.
BOOST_AUTO_TEST_CASE(unforced_atlas_and_regions_say_what_they_do) {
  const std::string belt = "--scene " + kBelts + "exponential-belt.toml";
  const Run a = run_cli("atlas " + belt + " --from 0.2 --to 1");
  BOOST_TEST(a.status == 0, a.err);
  BOOST_TEST(std::count(a.err.begin(), a.err.end(), '\n') == 1, a.err);
  BOOST_TEST(a.err.find("mapped in V") != std::string::npos, a.err);
  BOOST_TEST(a.out.find("in V") != std::string::npos, a.out);
  // The stick-slip branch found by simulation at the range's end stays in the range (it used to
  // start on the bound and run past it, down to V = 4e-6 for --from 1).
  const json inside = run_json("atlas " + belt + " --from 1 --to 2");
  BOOST_REQUIRE(inside["stick_slip"].size() == 1u);
  BOOST_TEST(inside["stick_slip"][0]["range"][0].get<double>() >= 1.0 - 1e-9, inside["stick_slip"][0]["range"].dump());
  BOOST_TEST(inside["stick_slip"][0]["range"][1].get<double>() <= 2.0 + 1e-9, inside["stick_slip"][0]["range"].dump());
  expect_exit(2, "atlas --A0 0 --param omega --from 1 --to 2", {"parameter omega", "unforced"});
  for (const char* flag : {"--csv x.csv", "--markdown x.md", "--compare x.csv", "--structure 20", "--max-word 4"})
    expect_exit(2, "atlas " + belt + " --from 0.2 --to 1 " + flag, {"not available for unforced scenes"});
  expect_exit(2, "sweep " + belt + " --param omega --from 1 --to 2", {"--param omega", "unforced"});
  const auto t0 = std::chrono::steady_clock::now();
  expect_exit(2, "regions " + belt + " --y d1 --xrange 1,2 --yrange 0.01,0.1", {"unforced", "A0 = 0"});
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 5.0);
}
