// The program under random arguments: every command with random options from its own --help
// (every key), each given a value from a pool of the awkward (NaN, inf, empty, huge, tiny,
// negative, malformed lists, missing files) and the plausible, with and without --json, from a
// fixed seed. Whatever the arguments, the program ends by itself within 20 s (no hang), by exit
// 0, 1 or 2 (no signal, no other status); exit 2 prints exactly one line on stderr; exit 1 says
// why on stderr; under --json a success writes one JSON document on stdout; and stdout never
// shows NaN or Inf.
#define BOOST_TEST_MODULE argument_fuzz
#include <boost/test/unit_test.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>

#include "cli_runner.hpp"

using namespace stickslip::testing;

namespace {

// Seconds a run may take before it counts as a hang (`timeout` kills it and exits 124).
constexpr int kHangSeconds = 20;

struct Option {
  std::string flag;
  bool takes_value = false;
};

// The options of `command` as its --help lists them (after the scene's, which every command shares).
std::vector<Option> options_of(const std::string& command) {
  const Run r = run_cli(command + " --help");
  BOOST_REQUIRE_EQUAL(r.status, 0);
  std::vector<Option> out;
  const std::regex line(R"(^\s+(?:-\w,)?(--[A-Za-z0-9][\w-]*)(\s+\S+)?)");
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_search(l, m, line) || m[1] == "--help") continue;
    out.push_back({m[1], m[2].matched});
  }
  return out;
}

// The commands as the program's --help lists them.
std::vector<std::string> commands() {
  const Run r = run_cli("--help");
  std::vector<std::string> out;
  std::istringstream in(r.out.substr(r.out.find("Subcommands:")));
  const std::regex line(R"(^  ([a-z]+)\s)");
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (std::regex_search(l, m, line)) out.push_back(m[1]);
  }
  return out;
}

// Shell quoting with single quotes.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

const std::vector<std::string> kAwkward = {"nan", "NaN", "inf", "-inf", "", "0", "-0", "-1", "1e308", "-1e308", "1e-308",
                                           "1e-320", "99999999999", "abc", "1,2", "1,", ",", "0.5,100", "1,2,3", "x",
                                           "/nonexistent/dir/f", "/dev/null", "201", "NM", "(02)^2 01", "sliding", "20",
                                           "up", "exponential", "numeric", "A0", "V", "omega", "2", "3", "0.001"};
const std::vector<std::string> kPlausible = {"1", "2", "4", "52.6", "0.5", "10", "30", "1.35", "60", "0.2"};

// A small run of each command, so that random options change a computation that is quick by itself.
std::string base_of(const std::string& command) {
  if (command == "solve") return "--structure 21 --omega 4";
  if (command == "continue") return "--structure 201 --from 52.6 --to 53";
  if (command == "atlas") return "--from 50 --to 53";
  if (command == "sweep") return "--from 50 --to 53 --points 4";
  if (command == "regions") return "--y A0 --xrange 50,53 --yrange 80,90 --lines 2 --columns 2";
  if (command == "sliding") return "--A0 0 --s 40 --friction exponential";
  if (command == "simulate") return "--omega 4 --periods 20";
  if (command == "lyapunov") return "--periods 20 --transient 20";
  if (command == "basins") return "--xrange -1,1 --yrange 0,1 --grid 3x3 --periods 50";
  return "";
}

bool is_numeric_flow_option(const std::string& flag) {
  for (const char* f : {"--cubic1", "--cubic2", "--friction", "--flow", "--vs", "--delta"})
    if (flag == f) return true;
  return false;
}

struct Outcome {
  Run run;
  std::string args;
  bool json = false;
};

Outcome random_run(std::mt19937& g, const std::string& command, const std::vector<Option>& options,
                   const std::filesystem::path& dir) {
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(g); };
  Outcome o;
  std::string args = base_of(command);
  // A command with no options of its own here (study, in a build without the Python module) runs bare.
  const std::size_t count = options.empty() ? 0 : 1 + pick(3);
  for (std::size_t i = 0; i < count; ++i) {
    const Option& opt = options[pick(options.size())];
    // A region map on numeric flows (a cubic spring, a Stribeck law) takes minutes, not seconds
    // (docs/numerics.md, "Event curves and region maps"; their speed is open work): the hang
    // limit holds regions to the exact flows.
    if (command == "regions" && is_numeric_flow_option(opt.flag)) continue;
    args += " " + opt.flag;
    if (!opt.takes_value) continue;
    const std::vector<std::string>& pool = pick(3) == 0 ? kAwkward : kPlausible;
    args += " " + quoted(pool[pick(pool.size())]);
  }
  o.json = pick(2) == 0;
  if (o.json) args += " --json";
  o.args = command + " " + args;
  const auto out = dir / "out", err = dir / "err";
  const std::string cmd = "cd " + quoted(dir.string()) + " && timeout -s KILL " + std::to_string(kHangSeconds) + " " +
                          STICKSLIP_BINARY + " " + o.args + " > out 2> err < /dev/null";
  const int raw = std::system(cmd.c_str());
  o.run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  o.run.out = slurp(out);
  o.run.err = slurp(err);
  return o;
}

std::size_t lines_of(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

// `per_command` random runs of each command from `seed`, each held to the contract; the count of each exit status.
std::map<int, int> fuzz_runs(int per_command, unsigned seed) {
  const auto dir = std::filesystem::temp_directory_path() / ("stickslip-argfuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::mt19937 g(seed);
  const std::vector<std::string> cmds = commands();
  BOOST_REQUIRE_GE(cmds.size(), 7u);
  std::map<std::string, std::vector<Option>> options;
  for (const std::string& c : cmds) options[c] = options_of(c);
  const std::regex not_a_number(R"((^|[^A-Za-z])(nan|-nan|inf|-inf)([^A-Za-z]|$))", std::regex::icase);
  std::map<int, int> statuses;
  const int runs = per_command * static_cast<int>(cmds.size());
  for (int i = 0; i < runs; ++i) {
    const std::string& c = cmds[static_cast<std::size_t>(i) % cmds.size()];
    const Outcome o = random_run(g, c, options[c], dir);
    ++statuses[o.run.status];
    BOOST_TEST_CONTEXT("stickslip " << o.args << "\nstderr: " << o.run.err) {
      BOOST_TEST(o.run.status != 124, "no end within " << kHangSeconds << " s");
      BOOST_TEST((o.run.status == 0 || o.run.status == 1 || o.run.status == 2), "exit " << o.run.status);
      if (o.run.status == 2) BOOST_TEST(lines_of(o.run.err) == 1u);
      if (o.run.status == 1) BOOST_TEST(!o.run.err.empty());
      if (o.run.status == 0 && o.json) BOOST_TEST(nlohmann::json::accept(o.run.out), "stdout is not one JSON document");
      BOOST_TEST(!std::regex_search(o.run.out, not_a_number), "stdout shows NaN or Inf");
    }
  }
  std::filesystem::remove_all(dir);
  std::ostringstream s;
  for (const auto& [status, n] : statuses) s << " exit " << status << ": " << n;
  BOOST_TEST_MESSAGE(runs << " runs;" << s.str());
  return statuses;
}

}  // namespace

// A few runs of each command (the instrumented build runs these).
BOOST_AUTO_TEST_CASE(a_few_random_arguments_end_by_the_contract) { fuzz_runs(2, 7); }

BOOST_AUTO_TEST_CASE(random_arguments_end_by_the_contract, *boost::unit_test::label("slow")) {
  std::map<int, int> statuses = fuzz_runs(20, 26);
  int runs = 0;
  for (const auto& [status, n] : statuses) runs += n;
  // The draw must reach the computations, not only the refusals.
  BOOST_TEST(statuses[0] > runs / 10);
  BOOST_TEST(statuses[2] > runs / 10);
}
