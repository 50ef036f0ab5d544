// `stickslip atlas` on an unforced scene: the self-excited diagram (self_excited_atlas.hpp) as
// text, JSON and a two-panel figure (amplitude and period against the parameter; stable solid,
// unstable dashed).
#pragma once

#include <optional>
#include <string>

#include "scene.hpp"
#include "stickslip/self_excited_atlas.hpp"

namespace stickslip::cli {

int self_excited_atlas_command(const Scene& scene, bool json, const SelfExcitedOptions& o, const std::string& plot_dir);

}  // namespace stickslip::cli
