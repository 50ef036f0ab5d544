// A scene: the oscillator's parameters, and the orbit and initial state a study starts from, as a
// TOML file (examples/, docs/guide.md "Scene files"). read_scene and write_scene round-trip: every
// number is written with the digits that read back to the same double, and a static limit s that
// follows b is left out (so it still follows b when read).
#pragma once

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stickslip/continuation.hpp"  // Direction, SolverKind
#include "stickslip/linear_system.hpp"
#include "stickslip/simulator.hpp"         // State
#include "stickslip/system_simulator.hpp"  // SystemState
#include "stickslip/parameters.hpp"

namespace stickslip {

// A run file is a scene with a command's settings in a table named after the command, like
// AUTO's constants files: `stickslip continue --scene run.toml` needs no other option. A key is
// the command's option without its dashes (max_word for --max-word); each is unset unless the
// file gives it, and an option on the command line overrides it.

// [continue]. The start is the scene's own value of `param` ([parameters]), so there is no `from`.
struct ContinueSettings {
  std::optional<Param> param{};          // default omega
  std::optional<double> to{};            // a bound on the side it lies
  std::optional<Direction> direction{};  // default both
  std::optional<double> tol{};           // ContinuationOptions::tolerance
  std::optional<SolverKind> solver{};    // the corrector and the seed's solver
};

// [atlas]: the range [from, to] of `param`, mapped from every branch found.
struct AtlasSettings {
  std::optional<Param> param{};
  std::optional<double> from{}, to{};
  std::optional<std::string> structure{};  // also start from this structure
  std::optional<int> max_word{};           // AtlasOptions::max_word
  std::optional<double> tol{};             // AtlasOptions::continuation.tolerance
};

// [regions]: the window xrange x yrange in (x, y) and its seeding.
struct RegionsSettings {
  std::optional<Param> x{}, y{};
  std::optional<std::array<double, 2>> xrange{}, yrange{};
  std::optional<int> lines{}, columns{}, check{};  // RegionsOptions::lines, columns, check_points
  std::optional<unsigned> seed{};
};

// [system] and [[contact]] tables (docs/several-masses.md): several masses and contacts. A scene
// with them has no [parameters]; [initial] then takes x0 and v0 as lists and phase0.
struct SystemScene {
  LinearSystem system{};
  std::optional<std::vector<double>> x0{}, v0{};  // default: x = 0, each contact's DOF at its belt's speed
  std::optional<double> phase0{};
  int line = 0;  // of [system], for messages

  // The [initial] state with its defaults (x = 0, each contact's DOF at its belt's speed, others 0).
  SystemState initial() const {
    const int n = system.dofs();
    SystemState s{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), phase0.value_or(0.0)};
    for (const Contact& c : system.contacts) s.v[c.dof] = c.V;
    if (x0) s.x = Eigen::Map<const Eigen::VectorXd>(x0->data(), n);
    if (v0) s.v = Eigen::Map<const Eigen::VectorXd>(v0->data(), n);
    return s;
  }
};

struct Scene {
  std::string name{};
  Parameters params = Parameters::paper();
  std::optional<std::string> structure{};    // [orbit] structure
  int periods = 1;                           // [orbit] periods (N)
  std::optional<std::vector<double>> guess{};  // [orbit] guess = [x, phase]
  std::optional<double> x0{}, y0{}, phase0{};  // [initial]
  // The [initial] state with its defaults: x0 = 0, y0 = V, phase0 = 0.
  State initial() const { return State{x0.value_or(0.0), y0.value_or(params.V), phase0.value_or(0.0)}; }
  std::optional<ContinueSettings> continuation{};  // [continue]
  std::optional<AtlasSettings> atlas{};            // [atlas]
  std::optional<RegionsSettings> regions{};        // [regions]
  std::optional<SystemScene> several{};            // [system], [[contact]]: params is then unused
  // Where the file gave each parameter ("path:line"), so that a value validate() refuses later
  // is named with its line (read_scene fills it; the parameter's own name, b not b1).
  std::vector<std::pair<Param, std::string>> given_at{};
};


// Reads a scene file. Throws InputError naming the file, line, key, what was written and what is
// allowed (an unknown key, a wrong type, a bad friction or flow name, b with b1, ...). The
// parameters are not validated here: Parameters::validate() when they are used.
Scene read_scene(const std::string& path);
// The same from TOML text; `source` names it in messages.
Scene parse_scene(std::string_view toml, const std::string& source = "scene");

// The scene as TOML text that parse_scene reads back to the same scene.
std::string scene_toml(const Scene& scene);
// Writes scene_toml(scene) to the stream (checked by the caller) or to a file (throws
// InputError "cannot write PATH: reason" when it cannot be written).
void write_scene(std::ostream& os, const Scene& scene);
void write_scene(const std::string& path, const Scene& scene);

// A parameter that sets two others (b sets b1 = b and b2 = -b; s, cubic likewise).
struct DerivedParam {
  Param both, first, second;
  std::string rule;  // "b1 = b and b2 = -b"
};
const std::vector<DerivedParam>& derived_params();

// Whether setting one parameter changes the other (b sets b1 and b2).
bool overlaps(Param a, Param b);

}  // namespace stickslip
