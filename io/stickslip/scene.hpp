// A scene: the oscillator's parameters, and the orbit and initial state a study starts from, as a
// TOML file (examples/, docs/guide.md "Scene files"). read_scene and write_scene round-trip: every
// number is written with the digits that read back to the same double, and a static limit s that
// follows b is left out (so it still follows b when read).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/parameters.hpp"

namespace stickslip {

struct Scene {
  std::string name{};
  Parameters params = Parameters::paper();
  std::optional<std::string> structure{};    // [orbit] structure
  int periods = 1;                           // [orbit] periods (N)
  std::optional<std::vector<double>> guess{};  // [orbit] guess = [x, phase]
  std::optional<double> x0{}, y0{}, phase0{};  // [initial]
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
