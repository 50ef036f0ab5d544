// A run file's runs: what `continue`, `atlas` and `regions` compute on a scene (scene.hpp), with
// the settings of its [continue], [atlas] and [regions] tables and the library's defaults for the
// rest, so that a C++ program runs the same computation as `stickslip continue --scene run.toml`.
#pragma once

#include <optional>
#include <utility>

#include "stickslip/atlas.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/scene.hpp"

namespace stickslip {

// What `continue` runs on a scene: the structure ([orbit] structure and periods), the parameters
// at the start, the continuation options ([continue], defaults elsewhere) and the seed's options
// ([orbit] guess, the solver). Throws InputError when the scene names no structure, the
// structure does not parse, or the options are inconsistent (a bound at the start, or against
// the direction).
struct ContinueRun {
  Structure structure{};
  Parameters params{};
  ContinuationOptions options{};
  SolveOptions seed{};
};
ContinueRun continue_run(const Scene& scene);
// The continuation options alone (for a structure continue_run does not parse, such as NM).
ContinuationOptions continuation_options(const Scene& scene);

// What `atlas` runs on a scene: the range and options from [atlas] (from and to required), the
// start structure if it names one. Throws InputError as continue_run does.
struct AtlasRun {
  Parameters params{};
  std::pair<double, double> range{};
  AtlasOptions options{};
  std::optional<Structure> start{};
};
AtlasRun atlas_run(const Scene& scene);

// What `regions` runs on a scene: the window and options from [regions] (y, xrange and yrange
// required; x defaults to omega). Throws InputError as continue_run does.
struct RegionsRun {
  Parameters params{};
  RegionsOptions options{};
};
RegionsRun regions_run(const Scene& scene);

}  // namespace stickslip
