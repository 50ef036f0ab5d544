// Plots are drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal): the program writes the
// data and a script to a temporary directory and runs gnuplot on it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot_labels.hpp"
#include "structure_colours.hpp"
#include "stickslip/parameters.hpp"

namespace CLI {
class App;
}

namespace stickslip::cli {

// What the user asks of every plot: the axes' ranges (--xrange, --yrange; the data's own
// otherwise) and a directory that keeps the gnuplot script and its data (--keep-plot-data).
struct PlotOptions {
  std::optional<std::array<double, 2>> xrange{}, yrange{};
  std::string keep_dir{};
  // A PDF figure's width (--size): "page" 7 in with 9-pt text (the default) or "column" 3.5 in
  // with 8-pt text, its legend below the panels. PNG and SVG keep their pixel sizes.
  std::string size = "page";
  // A range is two finite numbers, the first below the second; on a logarithmic axis both > 0.
  bool is_valid(std::string* why) const;
};

// The flags behind PlotOptions on a command: --xrange A,B and --yrange C,D (what they set is
// the command's `xwhat` and `ywhat`; left out where the command has its own --xrange, as
// regions does), and --keep-plot-data DIR.
class PlotFlags {
 public:
  void add_to(CLI::App& app, const std::string& xwhat, const std::string& ywhat, bool ranges = true);
  // Throws InputError naming the flag, its value and what is allowed.
  PlotOptions resolve(const std::string& command) const;

 private:
  std::vector<double> x_, y_;
  std::string keep_, size_ = "page";
};

// An axis for data over [lo, hi]: the user's range when given, else the data's, widened by a
// margin so that what sits at the ends (an event line, a branch end) is inside the frame;
// logarithmic when positive and wider than `log_ratio`.
Axis plot_axis(double lo, double hi, const std::optional<std::array<double, 2>>& user, double margin = 0.02,
               double log_ratio = 8.0);

// "set <axis>range [A:B]" for a user's range, else `otherwise` (e.g. "set autoscale y\n").
std::string range_script(const char* axis, const std::optional<std::array<double, 2>>& range, const std::string& otherwise);

// gnuplot's set xrange/yrange (and log ticks) for an axis.
std::string axis_script(const char* axis, const Axis& a);

// The scene's parameters for a title, leaving out those that vary along the figure's axes.
std::string scene_title(const Parameters& p, const std::vector<Param>& varied = {});

// The paper's event lines (Figs. 12-14): a vertical line per event, dashed for a sliding
// bifurcation (SB), dash-dot for a grazing one (GB), labelled with its value above the frame,
// labels spread so that none overlaps another (a thin leader joins a moved label to its line).
struct EventMark {
  double value = 0.0;
  bool grazing = false;
  bool hopf = false;  // a Hopf point of steady sliding (unforced scenes): dotted, labelled "Hopf"
};
// `plot_width_px` is the plot's width in pixels (for the labels' spacing). The lines are kept for
// every panel; the labels (and their leaders) are set before the top row of panels and unset
// after it, so that the panels below need no room for them.
struct EventMarksScript {
  std::string lines, labels, unset_labels;
};
EventMarksScript event_marks_script(const std::vector<EventMark>& marks, const Axis& x, double plot_width_px);
// The legend's entries for the line code: SB, GB (when there are events), stable (when
// `stability`) and unstable (when `unstable` too: only where a dashed stretch is drawn).
std::string line_code_keys(bool events, bool stability, bool unstable = true);

// A data block: named columns, one row per sample.
struct PlotData {
  std::string name;  // file name inside the temporary directory, e.g. "trajectory.dat"
  std::vector<std::vector<double>> rows;
};

// The script's "set output" line: gnuplot draws into the temporary directory, and the figure is
// installed at its path only once drawn (output_file.hpp).
std::string gnuplot_output();

// Runs `script` (gnuplot commands; data files are referred to by name, in the working
// directory; the output set by gnuplot_output()) after writing the data files, and installs the
// figure at `target`. Returns an empty string on success, else the reason. An interrupted gnuplot
// marks the run interrupted (progress.hpp); a figure that cannot be installed is an OutputError.
// With `keep_dir`, the script and data are also copied there (the script then writes the figure
// under the target's file name in that directory, so that `gnuplot plot.gp` there redraws it).
std::string run_gnuplot(const std::string& script, const std::vector<PlotData>& data, const std::string& target,
                        const std::string& keep_dir = "");

// The "set terminal" line for the figure's file name: a real PDF (pdfcairo) for .pdf, SVG for
// .svg, PNG (pngcairo) otherwise; the size in pixels at 100 per inch; UTF-8 text.
std::string gnuplot_terminal(const std::string& target, int width, int height);

// The page a figure is laid out on. PNG and SVG: `width` × `height` pixels with 11-pt text. PDF:
// the width PlotOptions::size names, its height `page_aspect` (7 in) or `column_aspect` (3.5 in,
// where the legend goes below) times that; laid out in the pixels
// of a PNG whose text is as large against the page (7 in at 9 pt: 616 px), so that margins
// given in pixels hold in every format.
struct Canvas {
  double width = 1500.0, height = 1100.0;  // layout pixels
  std::string terminal;                    // "set encoding ... set terminal ..." lines
  bool narrow = false;                     // a column: legends go below the panels
  double em = 8.4, line = 19.0;            // a character's width and a line's height, in layout pixels
  double x(double px) const { return px / width; }
  double y(double px) const { return px / height; }
};
// A legend row's height in lines of the canvas (Canvas::line) at "set key ... spacing 0.9", as
// measured on the column PDFs: a legend below the panels takes no more room than it needs.
constexpr double kKeyRow = 0.65;
Canvas figure_canvas(const std::string& target, int width, int height, const PlotOptions& po, double page_aspect,
                     double column_aspect);

// Stacked panels (rows × cols) under a title, in pixels of the canvas: the multiplot line, the
// legend's "set key" (right of the panels, or below them on a narrow canvas) and a panel's size.
struct PanelLayout {
  std::string multiplot, key;
  double panel_width_px = 0.0, panel_height_px = 0.0;
  bool key_below = false;
};
// `legend_chars` is the longest legend entry; `legend_rows` the entries a legend must hold (none: no room kept);
// `event_labels` leaves room above each panel for the rotated event labels.
PanelLayout panel_layout(const Canvas& c, int rows, int cols, const std::string& title, std::size_t legend_chars,
                         std::size_t legend_rows, bool event_labels);

// The line code of the figures: how each kind of line is drawn (gnuplot's dash type, its width
// and colour; an empty colour is the structure's), one table for the gnuplot scripts and for
// Python's figure helper (stickslip.plot). Dash types: 1 solid, 2 dashed, 3 dotted, 4 dash-dot,
// 5 dash-dot-dot, 6 long dashes (gnuplot_dash).
enum class LineCode {
  stable,          // a branch where its orbit is stable
  unstable,        // and where it is not
  sliding_event,   // an event line of Figs. 12-14 at a sliding bifurcation (SB)
  grazing_event,   // at a grazing one (GB)
  hopf_event,      // a Hopf point of steady sliding (the unforced diagram)
  unit_circle,     // |lambda| = 1 and Re lambda = +-1 in the eigenvalue panels
  sliding_curve,   // a region map's curve of a sliding bifurcation
  grazing_curve,   // and of a grazing one
  fold_curve,             // a region map's curve of folds (LP)
  period_doubling_curve,  // of period doublings (PD)
  neimark_sacker_curve,   // of Neimark-Sacker points (NS)
};
struct LineStyle {
  int dash = 1;
  double width = 1.5;
  const char* colour = "";
};
LineStyle line_style(LineCode code);
// gnuplot's dash type for a LineStyle's dash: its number, or the pattern of the long dashes (6).
std::string gnuplot_dash(int dash);

// The gnuplot string literal for a text (quotes and backslashes escaped).
std::string gnuplot_quote(const std::string& text);

}  // namespace stickslip::cli
