// The scene options every subcommand shares: a scene file (read by the library's read_scene, or
// the built-in default, the paper's scene) overridden by command-line options.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/parameters.hpp"
#include "stickslip/scene.hpp"  // Scene, read_scene, derived_params, overlaps

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace stickslip::cli {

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
  // `base` is the scene to override (read() when null).
  Scene resolve(const std::string& command, const std::vector<OwnedParam>& owned = {}, const Scene* base = nullptr) const;
  // The scene file as read (a run file's settings included), or the default scene; no overrides.
  // A scene of several masses ([system]) is refused unless `several` (only simulate takes them yet).
  Scene read(bool several = false) const;
  // The first parameter override given (--omega, --b, --friction, ...), or "" for none.
  std::string first_override() const;
  bool json() const { return json_; }
  bool has_file() const { return !scene_path_.empty(); }
  const std::string& path() const { return scene_path_; }
  // The first scene option given (--scene or a parameter override), or "" for none.
  std::string first_given() const;

 private:
  std::string scene_path_;
  std::string command_;
  bool json_ = false;
  std::map<Param, double> values_;
  std::map<Param, CLI::Option*> options_;
  std::string friction_, flow_;
  double rtol_ = FlowOptions{}.rtol;
  CLI::Option* rtol_option_ = nullptr;
};

}  // namespace stickslip::cli
