// Plots are drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal): the program writes the
// data and a script to a temporary directory and runs gnuplot on it.
#pragma once

#include <string>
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

// The gnuplot string literal for a text (quotes and backslashes escaped).
std::string gnuplot_quote(const std::string& text);

}  // namespace stickslip::cli
