#include "plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

namespace stickslip::cli {

std::string gnuplot_quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string run_gnuplot(const std::string& script, const std::vector<PlotData>& data) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path(ec) / ("stickslip-plot-" + std::to_string(rd()));
  if (ec || !fs::create_directories(dir, ec)) return "cannot create a temporary directory for the plot";
  for (const PlotData& d : data) {
    std::ofstream out(dir / d.name);
    out.precision(12);
    for (const auto& row : d.rows) {
      if (row.empty()) {
        out << '\n';  // a blank line separates curves
        continue;
      }
      for (std::size_t k = 0; k < row.size(); ++k) out << (k ? " " : "") << row[k];
      out << '\n';
    }
  }
  {
    std::ofstream s(dir / "plot.gp");
    s << script;
  }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot plot.gp > gnuplot.log 2>&1";
  const int rc = std::system(cmd.c_str());
  std::string reason;
  if (rc != 0) {
    std::ifstream log(dir / "gnuplot.log");
    // gnuplot echoes the offending script line, then '"plot.gp" line N: what went wrong'.
    std::string first, line;
    while (first.empty() && std::getline(log, line)) {
      const std::size_t at = line.find("plot.gp\" line ");
      const std::size_t colon = at == std::string::npos ? at : line.find(": ", at);
      if (colon != std::string::npos) first = line.substr(colon + 2);
    }
    reason = std::system("command -v gnuplot > /dev/null 2>&1") != 0
                 ? "gnuplot is not installed (Debian package gnuplot-nox)"
                 : "gnuplot failed: " + (first.empty() ? "exit status " + std::to_string(rc) : first);
  }
  fs::remove_all(dir, ec);
  return reason;
}

}  // namespace stickslip::cli
