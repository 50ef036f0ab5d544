#include "plot.hpp"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <sstream>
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

// 24 distinct hues (Kelly's and Tableau's, dark enough on white), and their light fills.
constexpr unsigned kLines[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x17becf,
                               0x000000, 0xbcbd22, 0x393b79, 0x637939, 0x8c6d31, 0x843c39, 0x7b4173, 0x3182bd,
                               0xe6550d, 0x31a354, 0x756bb1, 0x636363, 0xad494a, 0x6b6ecf, 0xb5cf6b, 0xde9ed6};

bool ends_with(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (std::size_t i = 0; i < tail.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i]) return false;
  return true;
}
}  // namespace

std::string gnuplot_terminal(const std::string& target, int width, int height) {
  std::ostringstream os;
  if (ends_with(target, ".pdf")) os << "set terminal pdfcairo size " << width / 100.0 << "in," << height / 100.0 << "in font 'Sans,7'\n";
  else if (ends_with(target, ".svg")) os << "set terminal svg size " << width << "," << height << " dynamic font 'Sans,11'\n";
  else os << "set terminal pngcairo size " << width << "," << height << " font 'Sans,11'\n";
  return os.str();
}

std::size_t StructureColours::slot(const std::string& structure) {
  for (const auto& [name, k] : taken_)
    if (name == structure) return k;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: fixed across runs and machines
  for (unsigned char c : structure) h = (h ^ c) * 1099511628211ull;
  const std::size_t n = std::size(kLines);
  std::size_t k = h % n;
  for (std::size_t tries = 0; tries < n; ++tries, k = (k + 1) % n) {
    bool used = false;
    for (const auto& t : taken_) used = used || t.second == k;
    if (!used) break;
  }
  taken_.emplace_back(structure, k);
  return k;
}

std::string StructureColours::line(const std::string& structure) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%06x", kLines[slot(structure)]);
  return buf;
}

unsigned StructureColours::fill(const std::string& structure) {
  const unsigned c = kLines[slot(structure)];
  unsigned out = 0;
  for (int shift : {16, 8, 0}) out |= (((c >> shift & 0xff) + 3u * 255u) / 4u) << shift;  // a quarter of the hue on white
  return out;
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
