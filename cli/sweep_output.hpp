// Sweeps as JSON, CSV, runs of one steady state, and the paper's Fig. 12 plot.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "plot.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/sweep.hpp"

namespace stickslip::cli {

// "2(01)^2, N = 1", or "NM" (no contact), "stuck", "unsettled"; in long form (for sentences)
// "no motion reaches y = V (NM)", "the mass sticks to the belt", "not settled".
std::string steady_label(const SteadyState& s, bool long_form = false);
// "periodic", "no-contact", "stuck", "unsettled" (the JSON's "steady").
std::string steady_kind_name(SteadyKind k);

struct SweepRun {
  double low = 0.0, high = 0.0;
  int count = 0;
  std::string label;
};
std::vector<SweepRun> sweep_runs(const std::vector<SweepSample>& samples);
// Runs of one label along (value, label) pairs in the values' order.
std::vector<SweepRun> label_runs(const std::vector<std::pair<double, std::string>>& labelled);
// "sweep of P over [a, b]: M simulations in T ms" and the runs, one a line.
void print_sweep_runs(std::ostream& out, const std::string& param, double from, double to, std::size_t simulations, double ms,
                      const std::vector<SweepRun>& runs);

// "largest Lyapunov exponent > 0 at 7 of 20 values (the largest 0.083 at omega = 1.52); 1 not resolved".
std::string lyapunov_summary(const std::vector<SweepSample>& samples);

nlohmann::json sweep_json(const std::vector<SweepSample>& samples, const std::string& param);
void write_sweep_csv(const std::string& path, const std::vector<SweepSample>& samples, const std::string& param,
                     const nlohmann::json& provenance);
// Switching phases and displacements of every periodic steady state against the parameter
// (Fig. 12), a colour per structure; `marks` (the atlas's events) drawn as the paper's SB/GB lines.
// --xrange sets the parameter axis, --yrange the displacement's. Samples with a cloud (SweepOptions::cloud)
// that did not settle add their stroboscopic x as grey dots under the branches; samples with λ1 add
// a third panel, λ1 against the parameter with the zero line.
// With `over` (atlas --cloud K), the lower panel is the stroboscopic section instead: every
// sample's cloud (x at its run's last forcing periods' ends, small grey dots) with the branches'
// own stroboscopic x (orbit_stroboscopic, from their orbits, no simulation) over it, stable solid
// and unstable dashed.
std::string plot_sweep(const std::string& path, const std::vector<SweepSample>& samples, const std::string& param,
                       const std::string& title, const std::vector<EventMark>& marks = {}, const PlotOptions& plot = {},
                       const std::vector<Branch>* over = nullptr);

// A sweep figure of any dimension (several masses): per word, in legend order, its colour key,
// legend text and dots (value, switching phase, y_1, ..., y_m; NaN where a row has none of a
// column); `cloud` (value, y_1, ..., y_m) the unsettled samples' grey dots. The top panel is the
// switching phase, then one panel per y with its label, drawn as plot_sweep draws its panels.
struct SweepDots {
  std::string key, legend;
  std::vector<std::vector<double>> rows;
};
std::string plot_sweep_panels(const std::string& path, const std::vector<SweepDots>& words, const std::vector<std::vector<double>>& cloud,
                              const std::vector<std::string>& ylabels, const std::string& param, const std::string& title,
                              std::pair<double, double> range, const PlotOptions& plot = {});

}  // namespace stickslip::cli
