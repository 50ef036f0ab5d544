// The atlas of a LinearSystem over a parameter range (docs/several-masses.md, "Atlas"): n-DOF
// branches (system_continuation.hpp) chained across their ends. From the range's lower end the
// simulated steady state is solved and continued up; at each end whose word beyond is named the
// next branch is that word, seeded by the simulator a step past the end; where it is "not named"
// the simulator's steady word there is solved and continued, until the range is covered.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/system_continuation.hpp"
#include "stickslip/system_sweep.hpp"

namespace stickslip {

struct SystemAtlasBranch {
  SystemBranch branch{};
  double start = 0.0;    // where it was seeded and solved
  std::string seeded{};  // "the simulated steady state" or "the word named beyond the last end"
};

struct SystemAtlasOptions {
  SystemContinuationOptions continuation{};  // tolerance; its bounds and direction are the atlas's
  double step_past = 1e-3;                   // past an end, the next seed, as a share of the range
  int max_branches = 40;
  SimulateOptions simulation{};              // the seeds' simulations
};

struct SystemAtlas {
  std::pair<double, double> range{};
  std::vector<SystemAtlasBranch> branches{};  // in the order of the parameter
  double covered = 0.0;                       // the range is covered from its lower end to here
  // Where a branch starts above the last one's end by more than both ends' brackets (with s > b
  // a stick may begin or end with a finite duration, a jump): on no branch.
  std::vector<std::pair<double, double>> gaps{};
  std::string stopped{};                      // empty: covered to the upper end; else why not
};

// The word and N an end names beyond it (its "beyond" text "WORD, N = K ..."), or nullopt where
// it is "not named".
std::optional<std::pair<std::vector<JointDomain>, int>> named_beyond(const SystemBranchEnd& end, int contacts);

// Throws InputError for a bad range or options (either end an invalid or unforced system).
SystemAtlas atlas_system(const LinearSystem& s, const SystemParameter& param, std::pair<double, double> range, const SystemStart& start,
                         const SystemAtlasOptions& options = {});

}  // namespace stickslip
