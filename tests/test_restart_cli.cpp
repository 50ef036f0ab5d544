// Restarts (continue --restart FILE:LABEL) from every label of the program's branch outputs, and
// the README's usage lines run as written.
#define BOOST_TEST_MODULE restart_cli
#include <boost/test/unit_test.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "cli_runner.hpp"

using namespace stickslip::testing;
using nlohmann::json;

namespace {

const std::string kExamples = STICKSLIP_SOURCE_DIR "/examples/";

std::filesystem::path written(const std::string& args) {
  const Run r = run_cli(args);
  BOOST_REQUIRE_MESSAGE(r.status == 0, args << ": " << r.err);
  const auto file = temp_name("json");
  std::ofstream(file) << r.out;
  return file;
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b)); }

// The restarted branch reaches `expected` (a label of the file) at its end `e`: the same event at
// the same value; a range-end that could not be given as a bound (a fold's restart goes both ways)
// is passed instead.
void check_end(const json& restarted, const json& e, const json& expected, bool bounded, const std::string& what) {
  const double v = expected["value"].get<double>();
  if (expected["event"] == "range-end" && !bounded) {
    const double lo = restarted["range"][0].get<double>(), hi = restarted["range"][1].get<double>();
    BOOST_TEST((lo <= v + 1e-9 && v - 1e-9 <= hi), what << ": the restarted range [" << lo << ", " << hi << "] misses the bound " << v);
    return;
  }
  BOOST_TEST(e["event"] == expected["event"], what << ": ends " << e["event"] << " at " << e["value"] << ", the file " << expected["event"]);
  BOOST_TEST(near(e["value"].get<double>(), v), what << ": ends at " << e["value"] << ", the file's " << expected["label"] << " at " << v);
}

// Every label of every branch of `file` restarts into a branch of more than one step, ending in
// each direction where the file's branch ends on that side of the label. Towards an end that was a
// bound, the bound is given again (--to); at a fold (both neighbours on one side in the parameter)
// the restart goes both ways.
void restart_every_label(const std::filesystem::path& file, const char* list) {
  const json doc = json::parse(slurp(file));
  std::vector<const json*> branches;
  if (doc.contains("labels")) branches.push_back(&doc);
  if (doc.contains(list))
    for (const json& b : doc[list]) branches.push_back(&b);
  BOOST_REQUIRE(!branches.empty());
  std::size_t restarts = 0;
  for (const json* b : branches) {
    const json& pts = (*b)["points"];
    const json& labels = (*b)["labels"];
    for (const json& l : labels) {
      const std::size_t p = l["point"].get<std::size_t>();
      const std::string name = l["label"].get<std::string>();
      auto way = [&](std::size_t q) { return pts[q]["value"].get<double>() > pts[p]["value"].get<double>() ? "up" : "down"; };
      const bool last = p + 1 == pts.size(), first = p == 0;
      const std::string restart = "continue --restart " + file.string() + ":" + name + " --json";
      if (!first && !last && std::string(way(p - 1)) == way(p + 1)) {  // a fold: both ways
        const json r = json::parse(run_cli(restart).out);
        BOOST_TEST(r["summary"]["steps"].get<int>() > 1, name);
        for (const json& e : r["ends"]) {
          const json& expected = near(e["value"].get<double>(), labels.front()["value"].get<double>()) ? labels.front() : labels.back();
          check_end(r, e, expected, false, name + " both");
        }
        ++restarts;
        continue;
      }
      for (const bool towards_last : {true, false}) {
        if ((towards_last && last) || (!towards_last && first)) continue;
        const std::string d = way(towards_last ? p + 1 : p - 1);
        const json& expected = towards_last ? labels.back() : labels.front();
        const std::string bound = expected["event"] == "range-end" ? " --to " + expected["value"].dump() : "";
        const Run r = run_cli(restart + " --direction " + d + bound);
        BOOST_REQUIRE_MESSAGE(r.status == 0, name << " " << d << ": " << r.err);
        const json j = json::parse(r.out);
        BOOST_TEST(j["summary"]["steps"].get<int>() > 1, name << " " << d << ": " << j["summary"]["steps"] << " steps");
        for (const json& e : j["ends"])
          if (e["direction"] == d) check_end(j, e, expected, true, name + " " + d);
        ++restarts;
      }
    }
  }
  BOOST_TEST_MESSAGE(file.string() << ": " << restarts << " restarts");
}

}  // namespace

// Issue 26, item 1: the labels' unknowns are in the branch's own rotation of its word (which
// "structure" need not be); 24 of 30 labels of this atlas restarted nowhere.
BOOST_AUTO_TEST_CASE(every_label_of_the_default_atlas_restarts, *boost::unit_test::label("slow")) {
  const auto file = written("atlas --from 0.536 --to 90.33 --json");
  restart_every_label(file, "branches");
  std::filesystem::remove(file);
}

// Numeric flows, and words whose own rotation is not the canonical one (0201 as 0102, 2(01)^2 as
// 10120), which failed before.
BOOST_AUTO_TEST_CASE(every_label_of_a_stribeck_atlas_restarts, *boost::unit_test::label("slow")) {
  const auto file = written("atlas --scene " + kExamples + "models/stribeck-exponential.toml --from 2 --to 40 --json");
  const json doc = json::parse(slurp(file));
  bool rotated = false;
  for (const json& b : doc["branches"]) rotated = rotated || b["labels"][0]["word"] != b["structure"];
  BOOST_TEST(rotated);
  restart_every_label(file, "branches");
  // A file written before labels carried their word is read in the rotation its unknowns solve.
  json old = doc;
  for (json& b : old["branches"])
    for (json& l : b["labels"]) l.erase("word");
  const auto older = temp_name("json");
  std::ofstream(older) << old.dump();
  restart_every_label(older, "branches");
  std::filesystem::remove(file);
  std::filesystem::remove(older);
}

// Unforced: the unknowns end with the period's phase length Θ (one more than 2n).
BOOST_AUTO_TEST_CASE(labels_of_unforced_branches_restart) {
  const auto file = written("atlas --scene " + kExamples + "self-excited/exponential-belt.toml --param V --from 0.2 --to 3 --json");
  restart_every_label(file, "stick_slip");
  std::filesystem::remove(file);
}

// Issue 26, item 1: NM branches carry labels (EP at each end, named by the end), in text and JSON,
// numbered with the stick-slip labels of an unforced atlas so that each names one point, and each
// restarts into the branch the file holds: the same ends at the same values.
void restart_nm_labels(const std::filesystem::path& file, const json& nm, const std::string& bound) {
  BOOST_REQUIRE_EQUAL(nm["labels"].size(), 2u);
  for (const json& l : nm["labels"]) {
    BOOST_TEST(l["event"] == nm["ends"][l["point"].get<std::size_t>() == 0 ? 0 : 1]["kind"]);
    const Run r = run_cli("continue --restart " + file.string() + ":" + l["label"].get<std::string>() + bound + " --json");
    BOOST_REQUIRE_MESSAGE(r.status == 0, l["label"] << ": " << r.err);
    const json j = json::parse(r.out);
    BOOST_TEST(j["points"].size() > 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      BOOST_TEST(j["ends"][i]["kind"] == nm["ends"][i]["kind"], l["label"] << " end " << i);
      BOOST_TEST(near(j["ends"][i]["value"].get<double>(), nm["ends"][i]["value"].get<double>()), l["label"] << " end " << i);
    }
  }
}

BOOST_AUTO_TEST_CASE(nm_branches_carry_labels_that_restart) {
  const auto file = written("continue --structure NM --from 95 --to 200 --json");
  const json nm = json::parse(slurp(file));
  restart_nm_labels(file, nm, " --to 200");
  const Run text = run_cli("continue --structure NM --from 95 --to 200");
  BOOST_TEST(text.out.find("down end (EP1): grazing") != std::string::npos, text.out);
  BOOST_TEST(text.out.find("up end (EP2):   range-end") != std::string::npos, text.out);
  // One way is not what NM continuation does: refused, saying so.
  const Run one_way = run_cli("continue --restart " + file.string() + ":EP1 --direction up");
  BOOST_TEST(one_way.status == 2);
  BOOST_TEST(one_way.err.find("both ways") != std::string::npos, one_way.err);
  std::filesystem::remove(file);

  const auto atlas = written("atlas --scene " + kExamples + "self-excited/exponential-belt.toml --param V --from 0.2 --to 3 --json");
  const json doc = json::parse(slurp(atlas));
  std::set<std::string> names;
  std::size_t count = 0;
  for (const char* list : {"stick_slip", "NM"})
    for (const json& b : doc[list])
      for (const json& l : b["labels"]) names.insert(l["label"].get<std::string>()), ++count;
  BOOST_TEST(names.size() == count, "labels repeat across the atlas");
  BOOST_REQUIRE_EQUAL(doc["NM"].size(), 1u);
  restart_nm_labels(atlas, doc["NM"][0], "");
  std::filesystem::remove(atlas);
}

// Issue 26, item 2: a restart at an event end does not take the event's vanishing function for a
// new event. Down from 201's stick vanishing (the lower end of its branch) there is no branch: the
// restart exits 1 naming that end (not the "inadmissible ... 2021" it found beyond); both ways,
// its down end is that point, where a fresh branch continued down from inside ends too.
BOOST_AUTO_TEST_CASE(a_restart_at_an_event_end_reports_that_end) {
  const auto file = written("atlas --from 50 --to 60 --json");
  const json doc = json::parse(slurp(file));
  std::string label;
  double at = 0.0;
  for (const json& b : doc["branches"])
    for (const json& l : b["labels"])
      if (b["structure"] == "201" && l["event"] == "stick-vanishing") label = l["label"], at = l["value"].get<double>();
  BOOST_REQUIRE(!label.empty());
  const Run down = run_cli("continue --restart " + file.string() + ":" + label + " --direction down");
  BOOST_TEST(down.status == 1, down.err);
  BOOST_TEST(down.err.find("no step") != std::string::npos, down.err);
  BOOST_TEST(down.err.find("stick-vanishing") != std::string::npos, down.err);
  BOOST_TEST(down.err.find("-> 21") != std::string::npos, down.err);
  BOOST_TEST(down.out.find("stable along the whole branch") == std::string::npos, down.out);
  const Run both = run_cli("continue --restart " + file.string() + ":" + label + " --json");
  BOOST_REQUIRE(both.status == 0);
  const json fresh = json::parse(run_cli("continue --structure 201 --from 52.6 --direction down --json").out);
  const json restarted = json::parse(both.out);
  for (const json& e : restarted["ends"]) {
    if (e["direction"] != "down") continue;
    BOOST_TEST(e["event"] == "stick-vanishing");
    BOOST_TEST(e["next_structure"] == "21");
    BOOST_TEST(e["value"].get<double>() == at);
    BOOST_TEST(std::abs(e["value"].get<double>() - fresh["ends"][0]["value"].get<double>()) <= 2e-10);
  }
  BOOST_TEST(restarted["summary"]["steps"].get<int>() > 1);
  std::filesystem::remove(file);
}

// Issue 26, item 10: a bound must be a number the branch can reach.
BOOST_AUTO_TEST_CASE(continue_refuses_a_non_finite_bound) {
  for (const char* to : {"inf", "-inf", "nan"}) {
    const Run r = run_cli(std::string("continue --structure 201 --from 52.6 --to ") + to);
    BOOST_TEST(r.status == 2, to << ": " << r.err);
    BOOST_TEST(r.err.find("must be a finite number") != std::string::npos, r.err);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, r.err);
  }
}

// Issue 26, item 18: the README's "Using it" lines run as written (in a scratch directory, the
// examples found where they are), each exits 0, and the restart continues a branch of more than
// one step from the file's label to the branch's other end.
BOOST_AUTO_TEST_CASE(the_readme_usage_lines_run_as_written, *boost::unit_test::label("slow")) {
  const std::string readme = slurp(STICKSLIP_SOURCE_DIR "/README.md");
  const std::size_t from = readme.find("```sh", readme.find("## Using it"));
  BOOST_REQUIRE(from != std::string::npos);
  std::istringstream block(readme.substr(from, readme.find("```\n", from + 5) - from));
  const auto dir = temp_name("readme");
  std::filesystem::create_directories(dir);
  // A line run in the scratch directory; its stdout in out.txt unless it sends it elsewhere.
  auto run_there = [&](std::string line) {
    line = std::regex_replace(line, std::regex("examples/"), kExamples);
    line = std::string(STICKSLIP_BINARY) + line.substr(std::string("build/stickslip").size());
    const bool redirected = line.find('>') != std::string::npos;
    const int raw = std::system(("cd " + dir.string() + " && " + line + (redirected ? "" : " > out.txt") + " 2> err.txt").c_str());
    Run r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, redirected ? "" : slurp(dir / "out.txt"), slurp(dir / "err.txt")};
    return r;
  };
  std::string restart;
  int lines = 0;
  for (std::string line; std::getline(block, line);) {
    if (line.rfind("build/stickslip ", 0) != 0) continue;
    ++lines;
    line = line.substr(0, line.find(" #"));
    const Run r = run_there(line);
    BOOST_TEST(r.status == 0, line << ": " << r.err);
    if (line.find("--restart") == std::string::npos) continue;
    restart = line;
    std::smatch m;
    BOOST_REQUIRE(std::regex_search(r.out, m, std::regex("(\\d+) steps")));
    BOOST_TEST(std::stoi(m[1]) > 1, r.out);
  }
  BOOST_TEST(lines >= 2);
  BOOST_REQUIRE(!restart.empty());
  // As JSON: it ends where the file's branch ends on the other side of its label.
  std::smatch m;
  BOOST_REQUIRE(std::regex_search(restart, m, std::regex("--restart ([^: ]+):(\\w+)")));
  const json file = json::parse(slurp(dir / m[1].str()));
  const json& labels = file["labels"];
  const json& other = labels.front()["label"] == m[2].str() ? labels.back() : labels.front();
  const Run rj = run_there(restart + " --json");
  BOOST_REQUIRE(rj.status == 0);
  const json r = json::parse(rj.out);
  BOOST_REQUIRE(r["ends"].size() == 1u);
  BOOST_TEST(r["ends"][0]["event"] == other["event"]);
  BOOST_TEST(near(r["ends"][0]["value"].get<double>(), other["value"].get<double>()));
  std::filesystem::remove_all(dir);
}

// Branch switching (continue --restart FILE:LABEL --switch) on the static-friction scene.
namespace {

const std::string kStatic = kExamples + "models/static-friction.toml";

json run_json(const std::string& args) {
  const Run r = run_cli(args);
  BOOST_REQUIRE_MESSAGE(r.status == 0, args << ": " << r.err);
  return json::parse(r.out);
}

// The switching points of a point as (phase mod 2π, x), sorted: an orbit's points whatever the
// rotation and the period its first point was taken in.
std::vector<std::pair<double, double>> orbit_points(const json& points) {
  std::vector<std::pair<double, double>> v;
  for (const json& q : points) v.emplace_back(std::fmod(q["phase"].get<double>(), 2.0 * M_PI), q["x"].get<double>());
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_switch_at_a_period_doubling_gives_the_doubled_orbit_solve_finds) {
  const auto file = written("continue --scene " + kStatic + " --structure \"(02)^2 01\" --from 0.85 --to 0.95 --json");
  const json single = json::parse(slurp(file));
  const json& pd = *std::find_if(single["labels"].begin(), single["labels"].end(), [](const json& l) { return l["event"] == "period-doubling"; });
  const json b = run_json("continue --restart " + file.string() + ":" + pd["label"].get<std::string>() + " --switch --json");
  BOOST_TEST(b["periods"] == 2 * single["periods"].get<int>());
  const json& start = b["points"][b["start"].get<std::size_t>()];
  const std::string word = b["labels"][0]["word"];
  BOOST_TEST(word == pd["word"].get<std::string>() + pd["word"].get<std::string>());
  // Next to the doubling, on the side the doubled orbit exists, and truly doubled: its halves differ.
  BOOST_TEST(std::abs(start["value"].get<double>() - pd["value"].get<double>()) <= 1e-2 * pd["value"].get<double>());
  const json& pts = start["points"];
  const std::size_t n = pts.size() / 2;
  double apart = 0.0;
  for (std::size_t k = 0; k < n; ++k) apart = std::max(apart, std::abs(pts[k]["x"].get<double>() - pts[k + n]["x"].get<double>()));
  BOOST_TEST(apart > 1e-3);
  // The doubled word solved there from its own seeds (simulation, search) is the same orbit.
  const json o = run_json("solve --scene " + kStatic + " --omega " +
                          start["value"].dump() + " --structure " + word + " --periods 2 --json");
  const auto a = orbit_points(pts), c = orbit_points(o["points"]);
  BOOST_REQUIRE(a.size() == c.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    BOOST_TEST(std::abs(a[k].first - c[k].first) <= 1e-8, "phase " << k << ": " << a[k].first << " vs " << c[k].first);
    BOOST_TEST(std::abs(a[k].second - c[k].second) <= 1e-8, "x " << k << ": " << a[k].second << " vs " << c[k].second);
  }
}

BOOST_AUTO_TEST_CASE(a_switch_at_an_event_end_continues_the_structure_beyond_from_the_event) {
  const auto file = written("continue --scene " + kStatic + " --structure 201 --from 3.5 --direction up --json");
  const json first = json::parse(slurp(file));
  const json& end = first["ends"].back();
  BOOST_REQUIRE(end["event"] == "stick-vanishing");
  const json b = run_json("continue --restart " + file.string() + ":EP2 --switch --to 4 --json");
  BOOST_TEST(b["structure"] == end["next_structure"]);
  BOOST_TEST(std::abs(b["range"][0].get<double>() - end["value"].get<double>()) <= 1e-9, b["range"][0] << " vs the event at " << end["value"]);
  BOOST_TEST(b["range"][1].get<double>() > end["value"].get<double>() + 0.1);
}

BOOST_AUTO_TEST_CASE(a_switch_at_a_fold_turns_back_along_the_side_it_was_reached_from) {
  const auto file = written("continue --scene " + kStatic + " --structure \"(02)^3 01\" --from 0.66 --json");
  const json first = json::parse(slurp(file));
  const json& labels = first["labels"];
  const auto lp = std::find_if(labels.begin(), labels.end(), [](const json& l) { return l["label"] == "LP1"; });
  BOOST_REQUIRE(lp != labels.end());
  BOOST_REQUIRE((*lp)["point"].get<std::size_t>() < first["start"].get<std::size_t>());  // reached going down the points
  const json b = run_json("continue --restart " + file.string() + ":LP1 --switch --json");
  BOOST_TEST(b["ends"].size() == 1u);  // one way
  BOOST_TEST(near(b["points"][b["start"].get<std::size_t>()]["value"].get<double>(), (*lp)["value"].get<double>()));
  // Back through the start's side to the file's far end beyond it.
  check_end(b, b["ends"][0], labels.back(), true, "LP1 turned");
}

BOOST_AUTO_TEST_CASE(a_switch_where_none_exists_is_one_line_and_exit_2) {
  const auto file = written("continue --scene " + kStatic + " --structure 201 --from 3.5 --direction up --json");
  const std::pair<std::string, std::string> cases[] = {
      {"continue --restart " + file.string() + ":EP1 --switch", "has no switch"},  // the start of a one-way branch
      {"continue --switch --scene " + kStatic + " --structure 201 --from 3.5", "needs --restart"},
      {"continue --restart " + file.string() + ":EP2 --switch --direction up", "decides the direction"}};
  for (const auto& [args, why] : cases) {
    const Run r = run_cli(args);
    BOOST_TEST(r.status == 2, args << ": exit " << r.status);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, args << ": " << r.err);
    BOOST_TEST(r.err.find(why) != std::string::npos, args << ": " << r.err);
    BOOST_TEST(r.out.empty(), args);
  }
}

BOOST_AUTO_TEST_CASE(a_switch_tried_that_finds_nothing_is_one_line_and_exit_1) {
  // Above kinetic friction the stick that begins at this onset lasts a finite time: no continuous
  // orbit beyond (continuous_stick_onset), which the atlas finds by simulation instead.
  const auto file = written("continue --scene " + kStatic + " --structure 201 --from 3 --direction down --json");
  const Run r = run_cli("continue --restart " + file.string() + ":EP1 --switch");
  BOOST_TEST(r.status == 1, r.err);
  BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, r.err);
  BOOST_TEST(r.err.find("not continuous") != std::string::npos, r.err);
  BOOST_TEST(r.out.empty());
}

// Every branch point carries its orbit measures in the JSON and the CSV (orbit_measures.hpp, checked
// against the simulator in test_solve); the atlas's points too.
BOOST_AUTO_TEST_CASE(branch_points_carry_their_orbit_measures_in_json_and_csv) {
  const auto csv = temp_name("csv");
  const json b = run_json("continue --scene " + kStatic + " --structure 201 --from 3 --to 3.2 --direction up --json --csv " + csv.string());
  std::istringstream in(slurp(csv));
  std::string header, row;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::istringstream h(header); std::getline(h, row, ',');) names.push_back(row);
  const char* measures[] = {"period", "max_x", "max_v", "amplitude", "max_force", "dissipated", "stick_fraction"};
  for (const json& p : b["points"]) {
    BOOST_REQUIRE(std::getline(in, row));
    std::vector<std::string> cells;
    for (std::istringstream r(row); std::getline(r, header, ',');) cells.push_back(header);
    const json& m = p["measures"];
    BOOST_TEST(near(m["period"].get<double>(), p["period"].get<double>()));
    BOOST_TEST(m["stick_fraction"].get<double>() > 0.0);
    BOOST_TEST(m["max_x"].get<double>() <= m["amplitude"].get<double>());
    for (const char* name : measures) {
      const auto at = std::find(names.begin(), names.end(), name) - names.begin();
      BOOST_REQUIRE(static_cast<std::size_t>(at) < cells.size());
      BOOST_TEST(near(std::stod(cells[at]), m[name].get<double>()), name);
    }
  }
  std::filesystem::remove(csv);
}
