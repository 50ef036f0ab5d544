#include "plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <sstream>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sys/wait.h>

#include <CLI/CLI.hpp>

#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "plot_text.hpp"
#include "progress.hpp"
#include "stickslip/error.hpp"
#include "stickslip/scene.hpp"

namespace stickslip::cli {

std::string gnuplot_quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n') {  // a line break in a title
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

namespace {
constexpr const char* kFigure = "figure.out";
// The tags of the event labels and their leaders (others' labels take tags below).
constexpr int kEventTags = 5000;
// The grid's style for the vector formats, where a figure sets one: PNG's thin antialiased black
// dots read light grey, but a viewer strokes a PDF's or SVG's hairline at full colour (a dark grid).
constexpr const char* kLightGrid = "set grid lt 0 lw 0.5 lc rgb '#c0c0c0'\nunset grid\n";

bool ends_with(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (std::size_t i = 0; i < tail.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i]) return false;
  return true;
}
}  // namespace

std::string gnuplot_terminal(const std::string& target, int width, int height) {
  std::ostringstream os;
  os << "set encoding utf8\n";  // Ω, λ, φ as Unicode: SVG viewers map no Symbol font
  if (ends_with(target, ".pdf")) os << "set terminal pdfcairo size " << width / 100.0 << "in," << height / 100.0 << "in font 'Sans,7'\n";
  else if (ends_with(target, ".svg")) os << "set terminal svg size " << width << "," << height << " dynamic font 'Sans,11'\n";
  else os << "set terminal pngcairo size " << width << "," << height << " font 'Sans,11'\n";
  if (ends_with(target, ".pdf") || ends_with(target, ".svg")) os << kLightGrid;
  return os.str();
}

Canvas figure_canvas(const std::string& target, int width, int height, const PlotOptions& po, double page_aspect,
                     double column_aspect) {
  Canvas c;
  if (!ends_with(target, ".pdf")) {
    c.width = width;
    c.height = height;
    c.terminal = gnuplot_terminal(target, width, height) + "small = ',9'\n";  // annotations' font
    return c;
  }
  c.narrow = po.size == "column";
  const double inches = c.narrow ? 3.5 : 7.0, points = c.narrow ? 8.0 : 9.0;
  c.width = inches * 72.0 * 11.0 / points;
  c.em = 5.2;  // Sans at its own size, in pixels of 11/points pt (as measured on the figures)
  c.line = 13.5;
  const double aspect = c.narrow ? column_aspect : page_aspect;
  c.height = c.width * aspect;
  std::ostringstream os;
  os << "set encoding utf8\nset terminal pdfcairo size " << inches << "in," << inches * aspect << "in font 'Sans," << points
     << "' linewidth " << (c.narrow ? 0.6 : 0.8) << " pointscale " << (c.narrow ? 0.45 : 0.55) << "\n"  // markers as large against the text as in a PNG
     << "small = '," << (c.narrow ? 7 : 8) << "'\n"  // annotations' font
     << kLightGrid;
  c.terminal = os.str();
  return c;
}

PanelLayout panel_layout(const Canvas& c, int rows, int cols, const std::string& title, std::size_t legend_chars,
                         std::size_t legend_rows, bool event_labels) {
  PanelLayout l;
  l.key_below = c.narrow;
  const double title_px = c.line * (1.5 + std::count(title.begin(), title.end(), '\n'));
  // Rotated event values (7 characters of the annotations' smaller font) and their leaders.
  const double labels_px = event_labels ? 6.0 * c.em + 0.8 * c.line : 0.7 * c.line;
  const double xlabel_px = 3.0 * c.line, left_px = 6.5 * c.em + 1.5 * c.line;  // tick labels as wide as "-0.15"
  const double entry_px = c.em * (legend_chars + 7.0);  // its text and its sample
  const double legend_px = l.key_below || legend_rows == 0 ? 2.0 * c.em : entry_px + c.em;  // no legend: no room for one
  const int per_row = std::max(1, static_cast<int>((c.width - 4.0 * c.em) / entry_px));
  const double below_px = l.key_below && legend_rows > 0 ? kKeyRow * c.line * std::ceil(double(legend_rows) / per_row) + 0.8 * c.line : 0.0;
  const double hgap_px = cols > 1 ? left_px + 2.0 * c.em : 0.0, vgap_px = xlabel_px + 0.6 * c.line;  // event labels over the top row only
  const double left = c.x(left_px), right = 1.0 - c.x(legend_px), top = 1.0 - c.y(title_px + labels_px),
               bottom = c.y(xlabel_px + below_px);
  l.panel_width_px = (c.width * (right - left) - hgap_px * (cols - 1)) / cols;
  l.panel_height_px = (c.height * (top - bottom) - vgap_px * (rows - 1)) / rows;
  std::ostringstream os;
  os << "set multiplot layout " << rows << "," << cols << " title " << gnuplot_quote(title) << " margins " << left << "," << right << ","
     << bottom << "," << top << " spacing " << c.x(hgap_px) << "," << c.y(vgap_px) << "\n";
  l.multiplot = os.str();
  std::ostringstream key;
  if (l.key_below)
    key << "set key at screen 0.5, screen " << c.y(below_px) << " center top horizontal maxcols " << per_row << " spacing 0.9\n";
  else
    key << "set key outside right top\n";
  l.key = key.str();
  return l;
}

LineStyle line_style(LineCode code) {
  switch (code) {
    case LineCode::stable: return {1, 1.5, ""};
    case LineCode::unstable: return {2, 1.5, ""};
    case LineCode::sliding_event: return {2, 1.2, "#333333"};  // gnuplot's gray20
    case LineCode::grazing_event: return {4, 1.2, "#333333"};
    case LineCode::hopf_event: return {3, 1.2, "#333333"};
    case LineCode::unit_circle: return {3, 1.0, "#000000"};
    case LineCode::sliding_curve: return {2, 1.6, "#1f4e9c"};
    case LineCode::grazing_curve: return {4, 1.6, "#c0392b"};
    case LineCode::fold_curve: return {3, 1.8, "#1e8449"};
    case LineCode::period_doubling_curve: return {5, 1.6, "#7d3c98"};
    case LineCode::neimark_sacker_curve: return {6, 1.6, "#b9770e"};
  }
  return {};
}

std::string gnuplot_dash(int dash) { return dash == 6 ? "(14,6)" : std::to_string(dash); }

bool PlotOptions::is_valid(std::string* why) const {
  if (size != "page" && size != "column") {
    if (why) *why = "--size " + size + ": a PDF figure is page (7 in) or column (3.5 in) wide";
    return false;
  }
  for (const auto& [name, r] : {std::pair{"--xrange", xrange}, std::pair{"--yrange", yrange}}) {
    if (!r) continue;
    const std::string text = std::string(name) + " " + num((*r)[0]) + "," + num((*r)[1]);
    if (!std::isfinite((*r)[0]) || !std::isfinite((*r)[1])) {
      if (why) *why = text + ": both ends must be finite numbers";
      return false;
    }
    if (!((*r)[0] < (*r)[1])) {
      if (why) *why = text + ": the first value must be below the second (A,B with A < B)";
      return false;
    }
  }
  return true;
}

void PlotFlags::add_to(CLI::App& app, const std::string& xwhat, const std::string& ywhat, bool ranges) {
  if (ranges) {
    add_numbers(app, "--xrange", x_, 2, "A,B: the plot's horizontal range (" + xwhat + ")");
    add_numbers(app, "--yrange", y_, 2, "C,D: the plot's vertical range (" + ywhat + ")");
  }
  app.add_option("--keep-plot-data", keep_, "keep the gnuplot script and data of --plot in this directory");
  app.add_option("--size", size_, "a PDF figure's width: page (7 in, 9-pt text; the default) or column (3.5 in, 8-pt)");
}

PlotOptions PlotFlags::resolve(const std::string& command) const {
  PlotOptions o;
  if (x_.size() == 2) o.xrange = std::array<double, 2>{x_[0], x_[1]};
  if (y_.size() == 2) o.yrange = std::array<double, 2>{y_[0], y_[1]};
  o.keep_dir = keep_;
  o.size = size_;
  std::string why;
  if (!o.is_valid(&why)) throw InputError(command + ": " + why);
  return o;
}

Axis plot_axis(double lo, double hi, const std::optional<std::array<double, 2>>& user, double margin, double log_ratio) {
  if (user) return Axis{(*user)[0], (*user)[1], (*user)[0] > 0.0 && (*user)[1] / (*user)[0] > log_ratio};
  if (!(std::isfinite(lo) && std::isfinite(hi))) return Axis{0.0, 1.0, false};
  if (hi <= lo) {  // one value: a small window around it
    const double d = lo == 0.0 ? 1.0 : 0.05 * std::abs(lo);
    return Axis{lo - d, hi + d, false};
  }
  Axis a{lo, hi, lo > 0.0 && hi / lo > log_ratio};
  if (a.log) {
    const double f = std::pow(hi / lo, margin);
    return Axis{lo / f, hi * f, true};
  }
  const double d = margin * (hi - lo);
  return Axis{lo - d, hi + d, false};
}

std::string range_script(const char* axis, const std::optional<std::array<double, 2>>& range, const std::string& otherwise) {
  if (!range) return otherwise;
  return "set " + std::string(axis) + "range [" + num((*range)[0], 17) + ":" + num((*range)[1], 17) + "]\n";
}

std::string axis_script(const char* axis, const Axis& a) {
  std::ostringstream os;
  os.precision(12);
  os << (a.log ? log_ticks(axis, a) : "unset logscale " + std::string(axis) + "\nset " + axis + "tics autofreq\n");
  os << "set " << axis << "range [" << a.lo << ":" << a.hi << "]\n";
  return os.str();
}

std::string scene_title(const Parameters& p, const std::vector<Param>& varied) {
  std::istringstream in(p.str());
  std::string out, word;
  int depth = 0;  // inside "(flows: ...)": how the flows are computed is no part of a figure's scene
  while (in >> word) {
    const int opened = depth;
    depth += static_cast<int>(std::count(word.begin(), word.end(), '(')) - static_cast<int>(std::count(word.begin(), word.end(), ')'));
    if (opened > 0 || depth > 0) continue;
    const std::optional<Param> q = param_from_name(word.substr(0, word.find('=')));
    bool skip = false;
    for (Param v : varied) skip = skip || (q && (*q == v || overlaps(*q, v)));
    skip = skip || (q == Param::omega && p.A0 == 0.0);  // unforced: Ω means nothing
    if (skip) continue;
    const std::size_t line = out.size() - (out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1);
    const std::size_t eq = word.find('=');
    out += (out.empty() ? "" : line + word.size() > 100 ? "\n" : "  ") +
           (q && eq != std::string::npos ? param_text(word.substr(0, eq)) + enhanced_escape(word.substr(eq)) : enhanced_escape(word));
  }
  return out;
}

EventMarksScript event_marks_script(const std::vector<EventMark>& marks, const Axis& x, double plot_width_px) {
  std::vector<EventMark> shown;
  for (const EventMark& m : marks)
    if (const double f = x.fraction(m.value); f >= 0.0 && f <= 1.0) shown.push_back(m);
  std::sort(shown.begin(), shown.end(), [](const EventMark& a, const EventMark& b) { return a.value < b.value; });
  std::ostringstream lines, labels, unset;
  lines.precision(12);
  labels.precision(12);
  // Every event its line; one label per value as printed (5 digits), over the lines it names.
  std::vector<std::string> texts;
  std::vector<std::vector<double>> under;
  for (const EventMark& m : shown) {
    lines << "set arrow from " << m.value << ", graph 0 to " << m.value << ", graph 1 nohead back lw 1.2 lc rgb 'gray20' dt "
          << line_style(m.hopf ? LineCode::hopf_event : m.grazing ? LineCode::grazing_event : LineCode::sliding_event).dash << "\n";
    const std::string text = (m.hopf ? "Hopf " : "") + num(m.value, 5);
    if (texts.empty() || texts.back() != text) {
      texts.push_back(text);
      under.emplace_back();
    }
    under.back().push_back(m.value);
  }
  std::vector<double> at;
  for (const auto& values : under) at.push_back(0.5 * (x.fraction(values.front()) + x.fraction(values.back())));
  const std::vector<double> pos = spread_labels(at, 13.0 / plot_width_px);
  int tag = kEventTags;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    for (double v : under[i]) {
      labels << "set arrow " << tag << " from " << v << ", graph 1 to graph " << pos[i] << ", graph 1.035 nohead lw 0.5 lc rgb 'gray35'\n";
      unset << "unset arrow " << tag++ << "\n";
    }
    labels << "set label " << tag << " " << gnuplot_quote(texts[i]) << " at graph " << pos[i]
           << ", graph 1.04 left rotate by 90 offset 0.35,0 font small tc rgb 'black'\n";
    unset << "unset label " << tag++ << "\n";
  }
  return {lines.str(), labels.str(), unset.str()};
}

std::string line_code_keys(bool events, bool stability, bool unstable) {
  std::string s;
  const auto dt = [](LineCode c) { return std::to_string(line_style(c).dash); };
  if (stability) s += ", 1/0 w l lw 1.5 dt " + dt(LineCode::stable) + " lc rgb 'black' t 'stable'";
  if (stability && unstable) s += ", 1/0 w l lw 1.5 dt " + dt(LineCode::unstable) + " lc rgb 'black' t 'unstable'";
  if (events)
    s += ", 1/0 w l lw 1.2 dt " + dt(LineCode::sliding_event) + " lc rgb 'gray20' t 'SB (sliding)', 1/0 w l lw 1.2 dt " +
         dt(LineCode::grazing_event) + " lc rgb 'gray20' t 'GB (grazing)'";
  return s;
}

std::string gnuplot_output() { return std::string("set output '") + kFigure + "'\n"; }

namespace {
// Copies the plot's files into `keep`, the script set to write the target's file name there.
std::string keep_plot_data(const std::filesystem::path& dir, const std::vector<PlotData>& data, const std::string& script,
                           const std::string& target, const std::string& keep) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(keep, ec);
  if (ec) return "--keep-plot-data " + keep + ": cannot create the directory: " + ec.message();
  for (const PlotData& d : data) {
    fs::copy_file(dir / d.name, fs::path(keep) / d.name, fs::copy_options::overwrite_existing, ec);
    if (ec) return "--keep-plot-data " + keep + ": cannot write " + d.name + ": " + ec.message();
  }
  std::string kept = script;
  const std::string from = gnuplot_output(), to = "set output " + gnuplot_quote(fs::path(target).filename().string()) + "\n";
  if (const std::size_t at = kept.find(from); at != std::string::npos) kept.replace(at, from.size(), to);
  std::ofstream s(fs::path(keep) / "plot.gp");
  s << kept;
  s.close();
  if (!s) return cannot_write((fs::path(keep) / "plot.gp").string(), errno) + " (--keep-plot-data)";
  return "";
}
}  // namespace

std::string run_gnuplot(const std::string& script, const std::vector<PlotData>& data, const std::string& target,
                        const std::string& keep_dir) {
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
  if (reason.empty() && !keep_dir.empty()) reason = keep_plot_data(dir, data, script, target, keep_dir);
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
