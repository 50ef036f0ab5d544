#include "plot.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sys/wait.h>

#include "output_file.hpp"
#include "progress.hpp"

namespace stickslip::cli {

std::string gnuplot_quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

namespace {
constexpr const char* kFigure = "figure.out";
}

std::string gnuplot_output() { return std::string("set output '") + kFigure + "'\n"; }

std::string run_gnuplot(const std::string& script, const std::vector<PlotData>& data, const std::string& target) {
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
    out.close();
    if (!out) {
      const std::string why = cannot_write((dir / d.name).string(), errno);
      fs::remove_all(dir, ec);
      return why + " (the plot's data)";
    }
  }
  {
    std::ofstream s(dir / "plot.gp");
    s << script;
    s.close();
    if (!s) {
      const std::string why = cannot_write((dir / "plot.gp").string(), errno);
      fs::remove_all(dir, ec);
      return why + " (the plot's script)";
    }
  }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot plot.gp > gnuplot.log 2>&1";
  const int rc = std::system(cmd.c_str());
  // std::system ignores SIGINT while gnuplot runs: a Ctrl-C shows in how gnuplot (or its shell) ended.
  if ((WIFSIGNALED(rc) && WTERMSIG(rc) == SIGINT) || (WIFEXITED(rc) && WEXITSTATUS(rc) == 128 + SIGINT)) mark_interrupted();
  std::string reason;
  if (interrupted()) {
    reason = "interrupted";
  } else if (rc != 0) {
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
  if (reason.empty()) {
    try {
      install_file((dir / kFigure).string(), target);
    } catch (...) {
      fs::remove_all(dir, ec);
      throw;
    }
  }
  fs::remove_all(dir, ec);
  return reason;
}

}  // namespace stickslip::cli
