// Plots are drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal): the program writes the
// data and a script to a temporary directory and runs gnuplot on it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace stickslip::cli {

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
std::string run_gnuplot(const std::string& script, const std::vector<PlotData>& data, const std::string& target);

// The "set terminal" line for the figure's file name: a real PDF (pdfcairo) for .pdf, SVG for
// .svg, PNG (pngcairo) otherwise; the size in pixels at 100 per inch.
std::string gnuplot_terminal(const std::string& target, int width, int height);

// One colour per structure, the same in every figure and every command: the structure's canonical
// text picks a slot of a 24-colour palette by its hash, so `21` is the same colour in an atlas's
// figures and in a continue plot. Two structures of one figure whose slots collide are told apart:
// the later one takes the next free slot (the figure's own structures only).
class StructureColours {
 public:
  // "#rrggbb" for lines; fill() a light version of the same hue for region maps.
  std::string line(const std::string& structure);
  unsigned fill(const std::string& structure);

 private:
  std::size_t slot(const std::string& structure);
  std::vector<std::pair<std::string, std::size_t>> taken_;
};

// The gnuplot string literal for a text (quotes and backslashes escaped).
std::string gnuplot_quote(const std::string& text);

}  // namespace stickslip::cli
