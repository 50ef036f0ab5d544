// `stickslip atlas` on an unforced scene: the self-excited diagram (self_excited_atlas.hpp) as
// text, JSON and a two-panel figure (amplitude and period against the parameter; stable solid,
// unstable dashed).
#pragma once

#include <optional>
#include <string>

#include "plot.hpp"
#include "scene.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/self_excited_atlas.hpp"

namespace stickslip::cli {

// The diagram is written as plot_dir/diagram.<format> (png, svg or pdf).
int self_excited_atlas_command(const Scene& scene, bool json, const SelfExcitedOptions& o, const std::string& plot_dir,
                               const PlotOptions& plot = {}, const std::string& format = "png");
// A stick-slip branch of an unforced scene drawn as the diagram is: displacement amplitude and
// period against the parameter (continue --plot when A0 = 0). "" on success, else the reason.
std::string plot_unforced_branch(const std::string& path, const Branch& b, const std::string& title, const PlotOptions& plot = {});

}  // namespace stickslip::cli
