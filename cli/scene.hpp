// The scene: the oscillator's parameters from a TOML file (or the built-in default, the paper's
// scene), overridden by command-line options, plus the optional orbit and initial state a file
// may carry. Errors are InputError with the file, line, key, what was written and what is allowed.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/parameters.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace stickslip::cli {

struct Scene {
  std::string name;
  Parameters params = Parameters::paper();
  std::optional<std::string> structure;    // [orbit] structure
  int periods = 1;                         // [orbit] periods (N)
  std::optional<std::vector<double>> guess;  // [orbit] guess = [x, phase]
  std::optional<double> x0, y0, phase0;    // [initial]
};

// Loads a scene file; throws InputError naming the file and the offending key or value.
Scene load_scene(const std::string& path);

// A parameter that sets two others (b sets b1 = b and b2 = -b; s, cubic likewise).
struct DerivedParam {
  Param both, first, second;
  std::string rule;  // "b1 = b and b2 = -b"
};
const std::vector<DerivedParam>& derived_params();

// Whether setting one parameter changes the other (b sets b1 and b2).
bool overlaps(Param a, Param b);

// A parameter a command sets itself (the continued or mapped one), with the option that sets it.
struct OwnedParam {
  Param param;
  std::string by;  // e.g. "--param omega --from 4"
};

// The options every subcommand shares: --scene, --json and the parameter overrides
// --V --A0 --omega --d1 --d2 --b1 --b2 --c1 --c2 --b.
class SceneOptions {
 public:
  void add_to(CLI::App& app, bool with_omega = true);
  // The scene with overrides applied; parameters validated. An override of an owned parameter,
  // or --b with --b1 or --b2, is refused. Throws InputError.
  Scene resolve(const std::string& command, const std::vector<OwnedParam>& owned = {}) const;
  bool json() const { return json_; }

 private:
  std::string scene_path_;
  bool json_ = false;
  std::map<Param, double> values_;
  std::map<Param, CLI::Option*> options_;
  std::string friction_, flow_;
  double rtol_ = 1e-10;
  CLI::Option* rtol_option_ = nullptr;
};

}  // namespace stickslip::cli
