// End-to-end: scenes of several masses ([system], [[contact]]) through `stickslip simulate`, the
// examples in examples/ndof, n = 1 written as [system] against the one-mass scene, and every bad
// input refused with exit 2 and one line naming the file, the line and the key.
#define BOOST_TEST_MODULE ndof_cli
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "cli_runner.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/scene.hpp"

using namespace stickslip;
using stickslip::testing::run_cli;
using stickslip::testing::run_cli_to;

namespace {

const std::string kExamples = std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/";

// A scene file with this text, removed at the end of the scope.
struct TempScene {
  std::filesystem::path path = stickslip::testing::temp_name("toml");
  explicit TempScene(const std::string& text) { std::ofstream(path) << text; }
  ~TempScene() { std::filesystem::remove(path); }
};

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

const std::string kTwo = R"([system]
mass = [1.0, 2.0]
stiffness = [[25, -5], [-5, 5]]
damping = [[0.4, -0.1], [-0.1, 0.1]]
forcing = [60, 0]
omega = 4

[[contact]]
dof = 1
V = 1
b = 20
s = 25
)";

// The paper's scene (d1 = 1, d2 = 0: damping1 = 2, damping2 = 0) as [system], at omega.
std::string paper_as_system(int omega) {
  return "[system]\nmass = [1]\nstiffness = [30]\ndamping1 = [2]\ndamping2 = [0]\nforcing = [90]\nomega = " +
         std::to_string(omega) + "\n\n[[contact]]\ndof = 1\nV = 1\nb = 30\n";
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_example_simulates_to_a_consistent_periodic_orbit) {
  // At each switching point the contact that switched is on its belt (v = V exactly) and is the
  // only contact whose letter changed from the previous point's; the word printed is the word of
  // the points' joint domains.
  for (const char* name : {"two-masses-one-belt", "three-block-chain", "two-belts"}) {
    const std::string file = kExamples + name + ".toml";
    const Scene scene = read_scene(file);
    BOOST_REQUIRE(scene.several);
    const LinearSystem& sys = scene.several->system;
    const auto r = run_cli("simulate --scene " + file + " --json");
    BOOST_REQUIRE_MESSAGE(r.status == 0, name << ": " << r.err);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    BOOST_TEST(j["steady"] == "periodic", name);
    BOOST_TEST(j["dofs"] == sys.dofs());
    const nlohmann::json& pts = j["points"];
    BOOST_REQUIRE(pts.size() >= 2u);
    std::vector<JointDomain> maps;
    for (const auto& q : pts) maps.push_back(joint_parse(q["map"].get<std::string>(), static_cast<int>(sys.contacts.size())).front());
    BOOST_TEST(j["structure"].get<std::string>() == joint_word(maps), name);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const auto& q = pts[k];
      BOOST_TEST(q["x"].size() == static_cast<std::size_t>(sys.dofs()));
      BOOST_TEST(q["v"].size() == static_cast<std::size_t>(sys.dofs()));
      BOOST_TEST((q["phase"].get<double>() >= 0.0 && q["phase"].get<double>() < 2 * std::numbers::pi));
      const int c = q["contact"].get<int>() - 1;
      BOOST_REQUIRE((c >= 0 && c < static_cast<int>(sys.contacts.size())));
      BOOST_TEST(q["v"][sys.contacts[c].dof].get<double>() == sys.contacts[c].V, name << " point " << k);
      const JointDomain& before = maps[(k + maps.size() - 1) % maps.size()];
      for (std::size_t i = 0; i < before.size(); ++i)
        BOOST_TEST((maps[k][i] != before[i]) == (static_cast<int>(i) == c), name << " point " << k << " contact " << i + 1);
    }
    const auto text = run_cli("simulate --scene " + file);
    BOOST_TEST(text.status == 0);
    BOOST_TEST(text.out.find("steady state: periodic " + j["structure"].get<std::string>() + ", N = " +
                             std::to_string(j["periods"].get<int>())) != std::string::npos, text.out);
  }
}

BOOST_AUTO_TEST_CASE(one_mass_written_as_a_system_is_the_one_mass_scene) {
  // The paper's scene (d1 = 1, d2 = 0: damping1 = 2, damping2 = 0) as [system]: the same
  // structure and switching points as the built-in one-mass scene, to 1e-12.
  const TempScene one(paper_as_system(4));
  const auto a = run_cli("simulate --json");
  const auto b = run_cli("simulate --json --scene " + one.path.string());
  BOOST_REQUIRE(a.status == 0);
  BOOST_REQUIRE_MESSAGE(b.status == 0, b.err);
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  BOOST_TEST(ja["structure"] == jb["structure"]);
  BOOST_TEST(ja["periods"] == jb["periods"]);
  BOOST_REQUIRE(ja["points"].size() == jb["points"].size());
  for (std::size_t k = 0; k < ja["points"].size(); ++k) {
    BOOST_TEST(std::abs(ja["points"][k]["x"].get<double>() - jb["points"][k]["x"][0].get<double>()) <= 1e-12);
    BOOST_TEST(std::abs(ja["points"][k]["phase"].get<double>() - jb["points"][k]["phase"].get<double>()) <= 1e-12);
    BOOST_TEST(ja["points"][k]["map"].get<int>() == jb["points"][k]["map"].get<int>());
  }
}

BOOST_AUTO_TEST_CASE(bad_scenes_of_several_masses_exit_2_naming_file_line_and_key) {
  struct Case {
    std::string text, needle;
    int line;
  };
  const std::string contact = "\n[[contact]]\ndof = 1\nb = 1\n";
  const std::vector<Case> cases = {
      {"[parameters]\nV = 1\n" + kTwo, "[parameters] (the one-mass keys) cannot be mixed with [system]", 1},
      {kTwo + "[orbit]\nstructure = \"201\"\n", "[orbit] is not yet for several masses", 13},
      {"[system]\nmass = [[1, 2], [2, 1]]\nstiffness = [1, 1]\n" + contact, "[system] mass = [ [ 1, 2 ], [ 2, 1 ] ] must be positive definite", 2},
      {"[system]\nmass = [[1, 0.5], [0, 1]]\nstiffness = [1, 1]\n" + contact, "must be symmetric", 2},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1, 1]\n" + contact, "[system] stiffness has 3 rows, must have 2 (the size of mass)", 3},
      {"[system]\nmass = [1, 1]\nstiffness = [[1, 0], [0]]\n" + contact, "[system] stiffness row 2 = [ 0 ] must be a list of 2 numbers", 3},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\nforcing = [1]\nomega = 2\n" + contact, "[system] forcing = [ 1 ] must be a list of 2 numbers", 4},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\nforcing = [1, 0]\n" + contact, "[system] needs omega", 1},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\nstiff = 3\n" + contact, "unknown key 'stiff' in [system]; allowed: mass, stiffness", 4},
      {"[system]\nmass = [1, 1]\nstiffness1 = [1, 1]\n" + contact, "[system] stiffness1 needs stiffness2", 3},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\nstiffness2 = [1, 1]\n" + contact, "[system] stiffness cannot be given with stiffness2", 4},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\ndamping1 = [1, 1]\ndamping2 = [1, 2]\n" + contact,
       "damping1 and damping2 differ in row 2: they may differ only in row 1", 1},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n\n[[contact]]\ndof = 3\nb = 1\n", "[[contact]] 1 dof = 3 must be a whole number from 1 to 2", 6},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n" + contact + contact, "[[contact]] 2 dof = 1 already has [[contact]] 1 (one contact per DOF)", 10},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n\n[[contact]]\ndof = 1\nb = 2\ns = 1\n", "[[contact]] 1 s = 1 must be at least b = 2", 8},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n\n[[contact]]\ndof = 1\nb = -2\n", "[[contact]] 1 b = -2 must be at least 0", 7},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n" + contact + "friction = \"exponential\"\n",
       "[[contact]] 1 friction = \"exponential\" is not yet for several masses (only \"coulomb\")", 8},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n" + contact + "mu = 1\n", "unknown key 'mu' in [[contact]] 1; allowed: dof, V, b, s", 8},
      {"[system]\nmass = [1, 1]\nstiffness = [1, 1]\n", "[system] needs at least one [[contact]] table", 1},
      {contact, "[[contact]] needs a [system] table", 2},
      {kTwo + "\n[initial]\nx0 = [1]\n", "[initial] x0 = [ 1 ] must be a list of 2 numbers", 15},
  };
  for (const Case& c : cases) {
    const TempScene t(c.text);
    const auto r = run_cli("simulate --scene " + t.path.string());
    BOOST_TEST(r.status == 2, c.needle << ": exit " << r.status << ", " << r.err);
    BOOST_TEST(lines(r.err) == 1, r.err);
    BOOST_TEST(r.err.find(t.path.string() + ":" + std::to_string(c.line) + ": ") != std::string::npos, c.needle << " -> " << r.err);
    BOOST_TEST(r.err.find(c.needle) != std::string::npos, c.needle << " -> " << r.err);
  }
}

BOOST_AUTO_TEST_CASE(other_commands_refuse_several_masses) {
  const std::string file = kExamples + "two-belts.toml";
  for (const std::string cmd : {"regions --x omega --xrange 1,2 --y A0 --yrange 1,2", "sliding"}) {
    const auto r = run_cli(cmd + " --scene " + file);
    const std::string name = cmd.substr(0, cmd.find(' '));
    BOOST_TEST(r.status == 2, cmd << ": " << r.err);
    BOOST_TEST(lines(r.err) == 1, r.err);
    BOOST_TEST(r.err.find(name + " does not take several masses yet") != std::string::npos, cmd << ": " << r.err);
  }
  const auto r = run_cli("simulate --omega 3 --scene " + file);
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.err.find("--omega does not apply to a scene of several masses") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(scenes_of_several_masses_round_trip) {
  for (const char* name : {"two-masses-one-belt", "three-block-chain", "two-belts"}) {
    const Scene a = read_scene(kExamples + name + ".toml");
    const Scene b = parse_scene(scene_toml(a), "written");
    BOOST_REQUIRE(b.several);
    const LinearSystem &s = a.several->system, &t = b.several->system;
    BOOST_TEST(b.name == a.name);
    BOOST_TEST((s.mass == t.mass && s.damping == t.damping && s.stiffness == t.stiffness && s.forcing == t.forcing), name);
    BOOST_TEST(s.omega == t.omega);
    BOOST_REQUIRE(s.contacts.size() == t.contacts.size());
    for (std::size_t i = 0; i < s.contacts.size(); ++i)
      BOOST_TEST((s.contacts[i].dof == t.contacts[i].dof && s.contacts[i].V == t.contacts[i].V && s.contacts[i].b == t.contacts[i].b &&
                  s.contacts[i].s == t.contacts[i].s));
  }
}

BOOST_AUTO_TEST_CASE(the_csv_of_several_masses_holds_every_dof) {
  // Where a contact sticks, its DOF moves with its belt: v = V in every such sample.
  const std::string file = kExamples + "two-belts.toml";
  const LinearSystem sys = read_scene(file).several->system;
  const auto csv = stickslip::testing::temp_name("csv");
  const auto r = run_cli("simulate --scene " + file + " --periods 40 --samples 50 --csv " + csv.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  BOOST_TEST(line == "t,x1,x2,v1,v2,map");
  int rows = 0, stuck = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    BOOST_REQUIRE(f.size() == 6u);
    const JointDomain d = joint_parse(f[5], 2).front();
    for (int i = 0; i < 2; ++i)
      if (d[i] == 0) {
        ++stuck;
        BOOST_TEST(std::abs(std::stod(f[3 + sys.contacts[i].dof]) - sys.contacts[i].V) <= 1e-9, line);
      }
    ++rows;
  }
  std::filesystem::remove(csv);
  BOOST_TEST(rows >= 40 * 50);
  BOOST_TEST(stuck > 0);
}

namespace {

// The largest gap between two lists of JSON points (x and v lists, reduced phase), in order.
double points_gap(const nlohmann::json& a, const nlohmann::json& b) {
  BOOST_REQUIRE_EQUAL(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    BOOST_TEST(a[k]["map"] == b[k]["map"]);
    for (const char* key : {"x", "v"})
      for (std::size_t i = 0; i < a[k][key].size(); ++i)
        gap = std::max(gap, std::abs(a[k][key][i].get<double>() - b[k][key][i].get<double>()));
    const double d = std::abs(a[k]["phase"].get<double>() - b[k]["phase"].get<double>());
    gap = std::max(gap, std::min(d, 2.0 * std::numbers::pi - d));
  }
  return gap;
}

}  // namespace

BOOST_AUTO_TEST_CASE(solve_takes_several_masses_and_the_simulator_confirms_it) {
  // Each example: solve (seeded by simulation) gives the simulated steady state's word, N and
  // switching points (the simulator's own, never the equations') to 1e-9, admissible and stable
  // with 2n multipliers inside the unit circle; the same word given in another rotation gives
  // the same orbit.
  for (const char* name : {"two-masses-one-belt", "three-block-chain", "two-belts"}) {
    const std::string file = kExamples + name + ".toml";
    const auto sim = run_cli("simulate --json --scene " + file);
    const auto sol = run_cli("solve --json --scene " + file);
    BOOST_REQUIRE_MESSAGE(sim.status == 0, sim.err);
    BOOST_REQUIRE_MESSAGE(sol.status == 0, name << ": " << sol.err);
    const nlohmann::json js = nlohmann::json::parse(sim.out), jo = nlohmann::json::parse(sol.out);
    BOOST_TEST(jo["structure"] == js["structure"], name);
    BOOST_TEST(jo["periods"] == js["periods"], name);
    BOOST_TEST(jo["admissible"].get<bool>(), name);
    BOOST_TEST(jo["stable"].get<bool>(), name);
    BOOST_TEST(jo["eigenvalues"].size() == 2 * js["dofs"].get<std::size_t>(), name);
    for (const auto& l : jo["eigenvalues"]) BOOST_TEST(std::hypot(l["re"].get<double>(), l["im"].get<double>()) < 1.0);
    const double gap = points_gap(js["points"], jo["points"]);
    BOOST_TEST_MESSAGE(name << ": solve against simulate " << gap);
    BOOST_TEST(gap <= 1e-9, name);
    // The word in another rotation: the letters of the simulated word, the first moved last.
    const std::vector<JointDomain> w = joint_parse(js["structure"].get<std::string>(), js["contacts"].get<int>());
    std::string rotated;
    for (std::size_t k = w.size(); k-- > 0;) rotated += joint_domain_text(w[(k + 1) % w.size()]);
    const auto again = run_cli("solve --json --scene " + file + " --periods 1 --structure \"" + rotated + "\"");
    BOOST_REQUIRE_MESSAGE(again.status == 0, again.err);
    const nlohmann::json ja = nlohmann::json::parse(again.out);
    BOOST_TEST(ja["structure"] == js["structure"]);
    BOOST_TEST(ja["points"][0]["map"] == jo["points"][1]["map"]);
    BOOST_TEST(std::abs(ja["points"][0]["phase"].get<double>() - jo["points"][1]["phase"].get<double>()) <= 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(solve_of_one_mass_as_a_system_is_the_one_mass_solve) {
  // The paper's scene as [system] at Ω = 60 (Table 1: 201): the one-mass solve's points and
  // multipliers to 1e-10.
  const TempScene one(paper_as_system(60));
  const auto a = run_cli("solve --json --structure 201 --omega 60");
  const auto b = run_cli("solve --json --structure 201 --scene " + one.path.string());
  BOOST_REQUIRE_MESSAGE(a.status == 0, a.err);
  BOOST_REQUIRE_MESSAGE(b.status == 0, b.err);
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  BOOST_TEST(ja["structure"] == jb["structure"]);
  BOOST_REQUIRE(ja["points"].size() == jb["points"].size());
  for (std::size_t k = 0; k < ja["points"].size(); ++k) {
    BOOST_TEST(ja["points"][k]["map"].get<int>() == jb["points"][k]["map"].get<int>());
    BOOST_TEST(std::abs(ja["points"][k]["x"].get<double>() - jb["points"][k]["x"][0].get<double>()) <= 1e-10);
    BOOST_TEST(std::abs(ja["points"][k]["phase"].get<double>() - jb["points"][k]["phase"].get<double>()) <= 1e-10);
  }
  BOOST_REQUIRE(ja["eigenvalues"].size() == jb["eigenvalues"].size());
  for (std::size_t i = 0; i < ja["eigenvalues"].size(); ++i)
    BOOST_TEST(std::abs(ja["eigenvalues"][i]["re"].get<double>() - jb["eigenvalues"][i]["re"].get<double>()) <= 1e-10);
  BOOST_TEST(ja["stable"] == jb["stable"]);
}

BOOST_AUTO_TEST_CASE(solve_of_several_masses_refuses_bad_input_and_says_why_there_is_no_orbit) {
  const std::string file = kExamples + "two-masses-one-belt.toml";
  struct Bad {
    std::string args, needle;
  };
  for (const Bad& c : {Bad{"--structure \"[1]\"", "[1]"}, Bad{"--structure \"[11][22]\"", "differ in 2 contacts"},
                       Bad{"--structure 12", "12"}, Bad{"--guess 1,2", "--guess does not apply"},
                       Bad{"--omega 3", "--omega does not apply"}, Bad{"--periods 2", "--periods 2 needs --structure"},
                       Bad{"--solver ceres", "--solver does not apply"}}) {
    const auto r = run_cli("solve --scene " + file + " " + c.args);
    BOOST_TEST(r.status == 2, c.args << ": " << r.err);
    BOOST_TEST(lines(r.err) == 1, r.err);
    BOOST_TEST(r.err.find(c.needle) != std::string::npos, c.args << " -> " << r.err);
  }
  // A word the simulation never follows: no seed, exit 1, with what it follows instead.
  const auto r = run_cli("solve --scene " + file + " --structure \"[01][02]\"");
  BOOST_TEST(r.status == 1, r.err);
  BOOST_TEST(r.err.find("never follows") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("[22][21][22][12]") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(continue_takes_several_masses) {
  // The two masses' branch in Ω through the program: text and --json agree on the ends, which lie
  // either side of the start and are located to 1e-10; the start's orbit is solve's; a bound ends
  // it by range-end; bad options exit 2 with one line.
  const std::string file = kExamples + "two-masses-one-belt.toml";
  const auto r = run_cli("continue --scene " + file + " --json");
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["param"] == "omega");
  BOOST_TEST(j["structure"] == "[22][21][22][12]");
  BOOST_REQUIRE(j["ends"].size() == 2u);
  const auto& pts = j["points"];
  BOOST_REQUIRE(pts.size() > 10u);
  const double start = pts[j["start"].get<std::size_t>()]["value"].get<double>();
  BOOST_TEST(start == 4.0);
  for (const auto& e : j["ends"]) {
    BOOST_TEST(e["bracket"].get<double>() <= 1e-10);
    BOOST_TEST((e["direction"] == "up" ? e["value"].get<double>() > start : e["value"].get<double>() < start));
  }
  const auto solved = run_cli("solve --scene " + file + " --json");
  BOOST_REQUIRE(solved.status == 0);
  const nlohmann::json sj = nlohmann::json::parse(solved.out);
  const auto& p0 = pts[j["start"].get<std::size_t>()]["points"];
  BOOST_REQUIRE(p0.size() == sj["points"].size());
  for (std::size_t k = 0; k < p0.size(); ++k) BOOST_TEST(std::abs(p0[k]["phase"].get<double>() - sj["points"][k]["phase"].get<double>()) <= 1e-10);
  const auto text = run_cli("continue --scene " + file);
  BOOST_REQUIRE(text.status == 0);
  BOOST_TEST(text.out.find("branch of [22][21][22][12] (N = 1) in omega") != std::string::npos, text.out);
  BOOST_TEST(text.out.find("up end:   " + j["ends"][1]["event"].get<std::string>()) != std::string::npos, text.out);
  const auto bounded = run_cli("continue --scene " + file + " --to 4.2 --direction up --json");
  BOOST_REQUIRE_MESSAGE(bounded.status == 0, bounded.err);
  const nlohmann::json bj = nlohmann::json::parse(bounded.out);
  BOOST_REQUIRE(bj["ends"].size() == 1u);
  BOOST_TEST(bj["ends"][0]["event"] == "range-end");
  BOOST_TEST(std::abs(bj["ends"][0]["value"].get<double>() - 4.2) <= 1e-10);
  for (const std::string bad : {"--param contact3.V", "--param A0", "--structure 201", "--omega 3", "--tol 0", "--to 4"}) {
    const auto b = run_cli("continue --scene " + file + " " + bad);
    BOOST_TEST(b.status == 2, bad << ": " << b.err);
    BOOST_TEST(lines(b.err) == 1, bad << ": " << b.err);
  }
}

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The CSV's header names and rows (no comment lines: the provenance is beside it); empty cells are NaN.
std::pair<std::vector<std::string>, std::vector<std::vector<double>>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    BOOST_REQUIRE(line.empty() || line[0] != '#');
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (names.empty()) {
      names = cells;
      continue;
    }
    std::vector<double> r;
    for (const std::string& c : cells) r.push_back(c.empty() ? NAN : std::stod(c));
    rows.push_back(r);
  }
  return {names, rows};
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-14 * (1.0 + std::abs(a)); }

}  // namespace

BOOST_AUTO_TEST_CASE(every_ndof_figure_is_drawn_and_names_every_dof) {
  // simulate and solve draw the motion, continue the branch, sweep and atlas the sections; the kept script names each DOF.
  const std::string chain = kExamples + "three-block-chain.toml", two = kExamples + "two-masses-one-belt.toml";
  const std::vector<std::pair<std::string, int>> runs{{"simulate --scene " + chain, 3}, {"solve --scene " + two, 2}, {"continue --scene " + two, 2},
                                                      {"sweep --from 3 --to 3.2 --points 3 --scene " + chain, 3},
                                                      {"atlas --from 3 --to 3.5 --scene " + two, 2}};
  for (const auto& [command, dofs] : runs) {
    const auto png = stickslip::testing::temp_name("png"), keep = stickslip::testing::temp_name("dir");
    const auto r = run_cli(command + " --plot " + png.string() + " --keep-plot-data " + keep.string());
    BOOST_REQUIRE_MESSAGE(r.status == 0, command << ": " << r.err);
    const std::string image = slurp(png);
    BOOST_TEST(image.size() > 1000u, command);
    BOOST_TEST(image.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n"), command);
    const std::string script = slurp(keep / "plot.gp");
    for (int i = 1; i <= dofs; ++i) BOOST_TEST(script.find("(DOF " + std::to_string(i) + ")") != std::string::npos, command << ": DOF " << i);
    BOOST_TEST(script.find("(DOF " + std::to_string(dofs + 1) + ")") == std::string::npos, command);
    std::filesystem::remove(png);
    std::filesystem::remove_all(keep);
  }
}

BOOST_AUTO_TEST_CASE(ndof_branch_csv_holds_the_json_points) {
  const std::string two = kExamples + "two-masses-one-belt.toml";
  const auto csv = stickslip::testing::temp_name("csv");
  const auto r = run_cli("continue --scene " + two + " --csv " + csv.string() + " --json");
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto [names, rows] = read_csv(csv);
  std::filesystem::remove(csv);
  const std::size_t n = 2, M = j["points"][0]["points"].size();
  const std::size_t nc = j["contacts"].get<std::size_t>(), measures = 3 * n + 3 * nc;  // per DOF and per contact
  BOOST_REQUIRE(names.size() == 2 + M * (1 + 2 * n) + 1 + 2 * n + measures);
  BOOST_TEST(names.front() == "value");
  BOOST_TEST(names[2 + M * (1 + 2 * n)] == "stable");
  BOOST_REQUIRE(rows.size() == j["points"].size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& p = j["points"][i];
    const auto& row = rows[i];
    BOOST_REQUIRE(row.size() == names.size());
    BOOST_TEST(same(row[0], p["value"].get<double>()));
    BOOST_TEST(same(row[1], 2 * std::numbers::pi / p["value"].get<double>()));  // omega is the parameter, N = 1
    for (std::size_t k = 0; k < M; ++k) {
      const auto& q = p["points"][k];
      const std::size_t c = 2 + k * (1 + 2 * n);
      BOOST_TEST(same(row[c], q["phase"].get<double>()));
      for (std::size_t d = 0; d < n; ++d) {
        BOOST_TEST(same(row[c + 1 + d], q["x"][d].get<double>()));
        BOOST_TEST(same(row[c + 1 + n + d], q["v"][d].get<double>()));
      }
    }
    const std::size_t s = 2 + M * (1 + 2 * n);
    BOOST_TEST(row[s] == (p["stable"].get<bool>() ? 1.0 : 0.0));
    for (std::size_t k = 0; k < 2 * n; ++k)
      BOOST_TEST(same(row[s + 1 + k], std::hypot(p["eigenvalues"][k]["re"].get<double>(), p["eigenvalues"][k]["im"].get<double>())));
    std::size_t c = s + 1 + 2 * n;  // then the JSON's "measures", each a list per DOF or per contact
    for (const char* key : {"max_x", "max_v", "amplitude", "max_force", "dissipated", "stick_fraction"}) {
      const auto& list = p["measures"][key];
      const bool per_dof = std::string(key) == "max_x" || std::string(key) == "max_v" || std::string(key) == "amplitude";
      BOOST_TEST(list.size() == (per_dof ? n : nc));
      for (const auto& v : list) {
        BOOST_TEST(names[c].rfind(key, 0) == 0u, names[c]);
        BOOST_TEST(same(row[c++], v.get<double>()));
      }
    }
    BOOST_TEST(c == row.size());
  }
}

BOOST_AUTO_TEST_CASE(ndof_restart_from_ep2_starts_at_the_end_and_continues) {
  const std::string two = kExamples + "two-masses-one-belt.toml";
  const auto file = stickslip::testing::temp_name("json");
  const auto r = run_cli_to("continue --scene " + two + " --json", file.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(slurp(file));
  const auto again = run_cli("continue --restart " + file.string() + ":EP2 --direction down --json");
  const auto missing = run_cli("continue --restart " + file.string() + ":LP7");
  std::filesystem::remove(file);
  BOOST_REQUIRE_MESSAGE(again.status == 0, again.err);
  const nlohmann::json k = nlohmann::json::parse(again.out);
  // Its start, the upper end, is the branch's end point: value and every switching point.
  const auto& end = j["points"].back();
  const auto& start = k["points"].back();
  BOOST_TEST(start["value"].get<double>() == end["value"].get<double>());
  BOOST_REQUIRE(start["points"].size() == end["points"].size());
  for (std::size_t q = 0; q < end["points"].size(); ++q)
    for (const char* c : {"x", "v"})
      for (std::size_t d = 0; d < 2; ++d)
        BOOST_TEST(std::abs(start["points"][q][c][d].get<double>() - end["points"][q][c][d].get<double>()) <= 1e-9);
  // Continued down from there, it ends where the branch's lower end is, by the same event.
  BOOST_TEST(k["points"].size() > 10u);
  BOOST_REQUIRE(k["ends"].size() == 1u);
  BOOST_TEST(k["ends"][0]["event"] == j["ends"][0]["event"]);
  BOOST_TEST(std::abs(k["ends"][0]["value"].get<double>() - j["ends"][0]["value"].get<double>()) <= 1e-9);
  BOOST_TEST(missing.status == 2);
  BOOST_TEST(lines(missing.err) == 1, missing.err);
}

namespace {

// The example of two masses on one belt, as text.
std::string two_masses() {
  std::ifstream in(kExamples + "two-masses-one-belt.toml");
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

// That scene at another omega.
std::string two_at(double omega) {
  std::string t = two_masses();
  std::ostringstream v;
  v.precision(17);
  v << omega;
  t.replace(t.find("omega = 4"), 9, "omega = " + v.str());
  return t;
}

}  // namespace

BOOST_AUTO_TEST_CASE(sweep_of_several_masses_gives_solves_orbits_and_the_simulators_sections) {
  // At each swept value the simulated steady word and N are solve's (the equations, seeded
  // apart), its switching points solve's to 1e-7; each section point is where the simulator's
  // own dense output (simulate --csv) passes Ωt = 2πk at the end of its run, to 1e-7.
  const TempScene scene(two_masses());
  const auto r = run_cli("sweep --json --param omega --from 3.5 --to 4.2 --points 2 --scene " + scene.path.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  BOOST_TEST(j["param"] == "omega");
  BOOST_REQUIRE_EQUAL(j["samples"].size(), 2u);
  for (const auto& sample : j["samples"]) {
    const double omega = sample["value"].get<double>();
    BOOST_REQUIRE_MESSAGE(sample["steady"] == "periodic", omega << ": " << sample.dump());
    const TempScene at(two_at(omega));
    const auto sol = run_cli("solve --json --scene " + at.path.string());
    BOOST_REQUIRE_MESSAGE(sol.status == 0, omega << ": " << sol.err);
    const nlohmann::json jo = nlohmann::json::parse(sol.out);
    BOOST_TEST(jo["structure"] == sample["structure"], omega);
    BOOST_TEST(jo["periods"] == sample["periods"], omega);
    BOOST_TEST(jo["admissible"].get<bool>(), omega);
    BOOST_TEST(points_gap(sample["points"], jo["points"]) <= 1e-7, omega);
    BOOST_REQUIRE_EQUAL(sample["section"].size(), sample["periods"].get<std::size_t>());
    const auto csv = stickslip::testing::temp_name("csv");
    BOOST_REQUIRE(run_cli("simulate --samples 8 --csv " + csv.string() + " --scene " + at.path.string()).status == 0);
    std::ifstream in(csv);
    std::string line, last;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const double k = std::stod(line) * omega / (2.0 * std::numbers::pi);
      if (std::abs(k - std::round(k)) < 1e-9) last = line;
    }
    std::filesystem::remove(csv);
    std::filesystem::remove(csv.string() + ".provenance.json");
    BOOST_REQUIRE(!last.empty());
    std::vector<double> row;
    std::stringstream ss(last);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::atof(cell.c_str()));
    const nlohmann::json& q = sample["section"][0];
    for (int i = 0; i < 2; ++i) {
      BOOST_TEST(std::abs(row[1 + i] - q["x"][i].get<double>()) <= 1e-7, omega << " x" << i + 1);
      BOOST_TEST(std::abs(row[3 + i] - q["v"][i].get<double>()) <= 1e-7, omega << " v" << i + 1);
    }
  }
}

BOOST_AUTO_TEST_CASE(sweep_of_several_masses_takes_continues_parameters_text_csv_and_plot) {
  // A contact's V and a matrix entry as the parameter: the sample at the scene's own value is
  // simulate's word; text lists the runs; the CSV's section rows are the JSON's section.
  const TempScene scene(two_masses());
  const auto sim = run_cli("simulate --json --scene " + scene.path.string());
  BOOST_REQUIRE(sim.status == 0);
  const std::string word = nlohmann::json::parse(sim.out)["structure"];
  for (const std::string p : {"contact1.V --from 1 --to 1.0001", "stiffness[1,2] --from -5 --to -4.999"}) {
    const auto r = run_cli("sweep --json --points 2 --param " + p + " --scene " + scene.path.string());
    BOOST_REQUIRE_MESSAGE(r.status == 0, p << ": " << r.err);
    BOOST_TEST(nlohmann::json::parse(r.out)["samples"][0]["structure"] == word, p);
  }
  const auto csv = stickslip::testing::temp_name("csv");
  const auto t = run_cli("sweep --points 2 --param b --from 19 --to 20 --csv " + csv.string() + " --scene " + scene.path.string());
  BOOST_REQUIRE_MESSAGE(t.status == 0, t.err);
  BOOST_TEST(t.out.find("sweep of b over [19, 20]: 2 simulations") != std::string::npos, t.out);
  BOOST_TEST(t.out.find(word) != std::string::npos, t.out);
  const auto j = run_cli("sweep --json --points 2 --param b --from 19 --to 20 --scene " + scene.path.string());
  const nlohmann::json js = nlohmann::json::parse(j.out);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  BOOST_TEST(line == "b,structure,N,point,map,phase,x1,x2,v1,v2");
  std::size_t sections = 0;
  std::map<double, std::size_t> seen;  // section rows per value so far
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    BOOST_REQUIRE_EQUAL(cells.size(), 10u);
    if (cells[3] != "section") continue;
    const double value = std::stod(cells[0]);
    const auto& sample = js["samples"][std::abs(value - 19.0) < 1e-12 ? 0 : 1];
    BOOST_TEST(sample["value"].get<double>() == value);
    const auto& q = sample["section"][seen[value]++];
    BOOST_TEST(std::stod(cells[6]) == q["x"][0].get<double>());
    BOOST_TEST(std::stod(cells[9]) == q["v"][1].get<double>());
    ++sections;
  }
  BOOST_TEST(sections == js["samples"][0]["section"].size() + js["samples"][1]["section"].size());
  std::filesystem::remove(csv);
  std::filesystem::remove(csv.string() + ".provenance.json");
}

BOOST_AUTO_TEST_CASE(sweep_of_several_masses_refuses_bad_input) {
  const std::string two = two_masses();
  const TempScene scene(two), unforced(std::string(two).replace(two.find("forcing = [60, 0]"), 17, "forcing = [0, 0]"));
  const std::string f = " --scene " + scene.path.string();
  const std::vector<std::pair<std::string, std::string>> bad{
      {"--param nonsense --from 1 --to 2" + f, "sweep: --param nonsense"},
      {"--param omega --from 5 --to 4" + f, "--from 5 --to 4: the range must be finite with from < to"},
      {"--param mass[1,1] --from -1 --to 1" + f, "at mass[1] = -1"},
      {"--param omega --from 3 --to 4 --lyapunov" + f, "--lyapunov"},
      {"--param omega --from 3 --to 4 --omega 3" + f, "--omega does not apply"},
      {"--param omega --from 3 --to 4 --points 0" + f, "--points"},
      {"--param b --from 19 --to 20 --scene " + unforced.path.string(), "unforced"},
      {"--param omega --from 3 --to 4 --measure x", "--measure applies to scenes of several masses"}};
  for (const auto& [args, needle] : bad) {
    const auto r = run_cli("sweep " + args);
    BOOST_TEST(r.status == 2, args << ": exit " << r.status << ", " << r.err);
    BOOST_TEST(lines(r.err) == 1, args << ": " << r.err);
    BOOST_TEST(r.err.find(needle) != std::string::npos, args << ": " << r.err);
  }
}

namespace {

// The end of a branch of atlas --json in one direction.
const nlohmann::json& end_of(const nlohmann::json& branch, const std::string& direction) {
  for (const auto& e : branch["ends"])
    if (e["direction"] == direction) return e;
  BOOST_FAIL("no " + direction + " end");
  return branch;
}

}  // namespace

BOOST_AUTO_TEST_CASE(atlas_of_several_masses_chains_branches_that_join_and_cover_the_range) {
  // The two belts in the second belt's speed: the first branch starts at --from, the last ends
  // there by range-end, each next one starts where the last ended (within both ends' brackets);
  // the simulator (sweep, no equations) settles on each branch's word at its middle.
  const std::string file = kExamples + "two-belts.toml";
  const auto csv = stickslip::testing::temp_name("csv");
  const auto r = run_cli("atlas --json --param contact2.V --from -1.5 --to -0.1 --csv " + csv.string() + " --scene " + file);
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  {  // the CSV: one row per switching point of every branch point, the JSON's values
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    BOOST_TEST(line == "branch,structure,N,contact2.V,point,map,phase,x1,x2,v1,v2,stable");
    std::size_t rows = 0, expected = 0;
    for (const auto& b : j["branches"]) expected += b["branch"]["points"].size() * b["branch"]["points"][0]["points"].size();
    std::getline(in, line);
    ++rows;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    const auto& first = j["branches"][0]["branch"]["points"][0];
    BOOST_TEST(std::stod(cells[3]) == first["value"].get<double>());
    BOOST_TEST(std::stod(cells[7]) == first["points"][0]["x"][0].get<double>());
    while (std::getline(in, line)) ++rows;
    BOOST_TEST(rows == expected);
    std::filesystem::remove(csv);
    std::filesystem::remove(csv.string() + ".provenance.json");
  }
  BOOST_TEST(j["stopped"].is_null());
  BOOST_TEST(j["gaps"].empty());
  const auto& bs = j["branches"];
  BOOST_REQUIRE(bs.size() >= 2u);
  BOOST_TEST(end_of(bs[0]["branch"], "down")["event"] == "range-end");
  BOOST_TEST(end_of(bs[0]["branch"], "down")["value"].get<double>() == -1.5);
  BOOST_TEST(end_of(bs.back()["branch"], "up")["event"] == "range-end");
  BOOST_TEST(std::abs(end_of(bs.back()["branch"], "up")["value"].get<double>() + 0.1) <= 1e-9);
  for (std::size_t k = 0; k < bs.size(); ++k) {
    const auto& b = bs[k]["branch"];
    if (k > 0) {
      const auto &last = end_of(bs[k - 1]["branch"], "up"), &first = end_of(b, "down");
      BOOST_TEST(last["beyond"].get<std::string>().rfind(b["structure"].get<std::string>(), 0) == 0u, last["beyond"]);
      BOOST_TEST(std::abs(first["value"].get<double>() - last["value"].get<double>()) <=
                     first["bracket"].get<double>() + last["bracket"].get<double>(), k);
    }
    const double lo = b["range"][0].get<double>(), hi = b["range"][1].get<double>();
    std::ostringstream args;
    args.precision(17);
    args << "sweep --json --points 1 --param contact2.V --from " << lo << " --to " << hi << " --scene " << file;
    const auto s = run_cli(args.str());
    BOOST_REQUIRE_MESSAGE(s.status == 0, s.err);
    BOOST_TEST(nlohmann::json::parse(s.out)["samples"][0]["structure"] == b["structure"], "middle of branch " << k + 1);
  }
}

BOOST_AUTO_TEST_CASE(atlas_of_a_decoupled_second_mass_has_the_one_mass_atlas_events) {
  // The paper's oscillator with a second mass coupled to nothing (2 x'' + 4 x' + 7 x = 5 cos Ωt,
  // no contact): the n-DOF atlas over Ω in [30, 70] ends its branches at the one-mass atlas's
  // events (its own equations and events), same kind, same word beyond, to 1e-8.
  const TempScene scene(R"([system]
mass = [1, 2]
stiffness = [30, 7]
damping1 = [2, 4]
damping2 = [0, 4]
forcing = [90, 5]
omega = 30

[[contact]]
dof = 1
V = 1
b = 30
)");
  const auto n = run_cli("atlas --json --from 30 --to 70 --scene " + scene.path.string());
  const auto one = run_cli("atlas --json --from 30 --to 70");
  BOOST_REQUIRE_MESSAGE(n.status == 0, n.err);
  BOOST_REQUIRE_MESSAGE(one.status == 0, one.err);
  const nlohmann::json jn = nlohmann::json::parse(n.out), j1 = nlohmann::json::parse(one.out);
  const auto& events = j1["events"];
  const auto& bs = jn["branches"];
  BOOST_REQUIRE(!events.empty());
  BOOST_REQUIRE_EQUAL(bs.size(), events.size() + 1);
  for (std::size_t k = 0; k < events.size(); ++k) {
    const auto& e = end_of(bs[k]["branch"], "up");
    BOOST_TEST(e["event"] == events[k]["event"], k);
    BOOST_TEST(std::abs(e["value"].get<double>() - events[k]["value"].get<double>()) <= 1e-8, k);
    BOOST_TEST(bs[k + 1]["branch"]["structure"] == events[k]["next_structure"], k);
    BOOST_TEST(bs[k]["branch"]["structure"] == j1["branches"][k]["structure"], k);
  }
}

BOOST_AUTO_TEST_CASE(atlas_of_several_masses_refuses_bad_input) {
  const std::string two = two_masses();
  const TempScene scene(two), unforced(std::string(two).replace(two.find("forcing = [60, 0]"), 17, "forcing = [0, 0]"));
  const std::string f = " --scene " + scene.path.string();
  const std::vector<std::pair<std::string, std::string>> bad{
      {"--param nonsense --from 1 --to 2" + f, "atlas: --param nonsense"},
      {"--from 5 --to 4" + f, "--from 5 --to 4: the range must be finite with from < to"},
      {"--from 3" + f, "--from and --to"},
      {"--param mass[1,1] --from -1 --to 1" + f, "at mass[1] = -1"},
      {"--from 3 --to 4 --markdown x.md" + f, "--markdown does not apply"},
      {"--from 3 --to 4 --omega 3" + f, "--omega does not apply"},
      {"--from 3 --to 4 --tol 1" + f, "--tol"},
      {"--param b --from 19 --to 20 --scene " + unforced.path.string(), "unforced"}};
  for (const auto& [args, needle] : bad) {
    const auto r = run_cli("atlas " + args);
    BOOST_TEST(r.status == 2, args << ": exit " << r.status << ", " << r.err);
    BOOST_TEST(lines(r.err) == 1, args << ": " << r.err);
    BOOST_TEST(r.err.find(needle) != std::string::npos, args << ": " << r.err);
  }
}
