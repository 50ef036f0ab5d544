// The scene: the oscillator's parameters from a TOML file (or the built-in default, the paper's
// scene), overridden by command-line options, plus the optional orbit and initial state a file
// may carry. Errors are InputError with the file, key and what is allowed.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/parameters.hpp"

namespace CLI {
class App;
}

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

// The options every subcommand shares: --scene, --json and the parameter overrides
// --V --A0 --omega --d1 --d2 --b1 --b2 --c1 --c2 --b.
class SceneOptions {
 public:
  void add_to(CLI::App& app, bool with_omega = true);
  // The scene with overrides applied; parameters validated. Throws InputError.
  Scene resolve() const;
  bool json() const { return json_; }

 private:
  std::string scene_path_;
  bool json_ = false;
  std::map<Param, double> values_;
  std::string friction_, flow_;
  double rtol_ = 1e-10;
  void* rtol_option_ = nullptr;  // CLI::Option*
  std::map<Param, void*> options_;  // CLI::Option*, to ask whether each was given
};

}  // namespace stickslip::cli
