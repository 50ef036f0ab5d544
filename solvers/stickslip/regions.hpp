// The region map in two parameters (the paper's Figs. 15 and 16): the event curves that bound
// each structure's region, computed by continuation, and the regions labelled. Atlases along
// lines of constant y (the scene's own y and a few more across the window) give the events to
// start curves from and the structures to label regions with; a point's structure follows from a
// line's atlas and the curves crossed on the way to the point (each crossing swaps the curve's two
// structures). A check mode compares that with the simulator at random points.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/atlas.hpp"
#include "stickslip/event_curve.hpp"

namespace stickslip {

struct RegionsOptions {
  Window window{};
  int lines = 12;                // atlases along y = const, besides the scene's own y and the two edges
  int columns = 12;              // atlases along x = const (seeding only)
  bool scene_line = true;        // include the line through the scene's own y
  AtlasOptions atlas{};
  EventCurveOptions curves{};
  // Simulate from rest at the middle of every NM cell of the grid of lines and columns and seed
  // an atlas line where a periodic motion is found (islands that no line or column crosses).
  bool islands = true;
  int check_points = 0;          // random points to simulate and compare, 0 for none
  unsigned seed = 1;             // of the random check points
  // Worker threads for the atlas lines and columns (0: the machine's hardware threads). The map
  // is the same for any number: each line's atlas is computed on its own, the curves in order.
  int threads = 0;
  // Called now and then with the share done and a line of news; may stop the run.
  ProgressObserver progress{};

  bool is_valid(std::string* why) const;
};

// A region's structure: an orbit's (with its N), or none for NM (no motion reaches y = V).
using RegionStructure = std::optional<Structure>;
// Its text, for drawing and reports: the structure's describe(), or "NM".
std::string region_text(const RegionStructure& s);

struct RegionLabel {
  std::string structure{};  // canonical text, or "NM" (for drawing)
  double x = 0.0, y = 0.0;
  RegionStructure orbit{};  // the same, as a structure
};

struct CheckResult {
  int points = 0;
  int agree = 0;
  struct Disagreement {
    double x = 0.0, y = 0.0;
    std::string predicted, simulated, explanation;
  };
  std::vector<Disagreement> disagreements{};
  int islands = 0;  // disagreements (NM in the map, a periodic motion simulated) that seeded an island
  double rate() const { return points ? double(agree) / points : 1.0; }
};

// Whether a region map ran to its end or was stopped by its observer (keeping what it found).
enum class RegionMapEnd { complete, stopped };

// A cell the map labelled NM where the simulator from rest found a periodic motion, and an atlas
// line through it did not bring that motion's region into the map: left undecided.
struct UnresolvedCell {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
  std::string reason{};
};

struct RegionMap {
  Window window{};
  RegionMapEnd end = RegionMapEnd::complete;
  Parameters params{};
  std::vector<EventCurve> curves{};
  // The curves of local bifurcations (fold, period doubling, Neimark-Sacker) started from the
  // lines' branches: where an orbit is born, doubles or meets a torus. Drawn and reported; the
  // labels do not swap across them (a region's stable orbit changes there, not its structure).
  std::vector<EventCurve> bifurcations{};
  std::vector<RegionLabel> labels{};
  std::vector<double> line_values{};  // the y of each atlas line
  std::vector<Atlas> lines{};
  std::vector<double> column_values{};  // the x of each atlas column
  std::vector<UnresolvedCell> unresolved{};
  int island_lines = 0;  // atlas lines added through NM cells where the simulator found a periodic motion
  int codim2_lines = 0;  // short atlas lines across codimension-two points whose neighbourhood the simulator saw differ from the map
  std::optional<CheckResult> check{};
  double time_ms = 0.0;

  // The structures at (x, y): the stable ones (several where orbits coexist), NM when none,
  // empty when the curves do not decide it or the point is in an unresolved cell; ordered by
  // their text.
  std::vector<RegionStructure> orbits_at(double x, double y) const;
  // The same as text (region_text).
  std::vector<std::string> structures_at(double x, double y) const;
};

// Throws InputError for bad parameters, window or options.
RegionMap map_regions(const Parameters& p, const RegionsOptions& options);

}  // namespace stickslip
