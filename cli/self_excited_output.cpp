#include "self_excited_output.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "branch_output.hpp"
#include "no_contact_output.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "progress.hpp"

namespace stickslip::cli {

namespace {

// One curve of the figure: (value, amplitude, period) rows split where the stability changes.
struct Curve {
  std::string label;
  std::vector<std::vector<double>> rows;  // value, amplitude, period, stable
};

Curve sliding_curve(const SlidingBranch& b) {
  Curve c{"steady sliding", {}};
  for (const SlidingPoint& q : b.points)
    if (q.sliding) c.rows.push_back({q.value, 0.0, NAN, q.sliding->stable ? 1.0 : 0.0});
  return c;
}

Curve cycle_curve(const NoContactBranch& b) {
  Curve c{"NM (pure slip)", {}};
  for (const NoContactPoint& q : b.points)
    c.rows.push_back({q.value, q.orbit.displacement_amplitude, q.orbit.period, q.orbit.stability.stable ? 1.0 : 0.0});
  return c;
}

Curve stick_slip_curve(const Branch& b) {
  Curve c{"stick-slip " + b.structure.str(), {}};
  for (const BranchPoint& q : b.points) {
    Parameters p = b.params;
    p.set(b.param, q.value);
    c.rows.push_back({q.value, displacement_amplitude(b.structure, p, q.unknowns), q.period, q.stability.stable ? 1.0 : 0.0});
  }
  return c;
}

std::vector<Curve> curves(const SelfExcitedAtlas& a) {
  std::vector<Curve> cs{sliding_curve(a.sliding)};
  for (const NoContactBranch& b : a.cycles) cs.push_back(cycle_curve(b));
  for (const Branch& b : a.stick_slip) cs.push_back(stick_slip_curve(b));
  return cs;
}

// The colour of a curve: steady sliding black, NM grey, a stick-slip structure its own colour
// (the same as in every other figure, plot.hpp).
std::string curve_colour(const Curve& c, StructureColours& colours) {
  if (c.label == "steady sliding") return "#000000";
  if (c.label.rfind("NM", 0) == 0) return "#606060";
  return colours.line(c.label.substr(std::string("stick-slip ").size()));
}

// A curve's legend entry: a stick-slip structure with its exponents braced (plot_text.hpp).
std::string curve_text(const Curve& c) {
  const std::string prefix = "stick-slip ";
  if (c.label.rfind(prefix, 0) != 0) return enhanced_escape(c.label);
  return prefix + structure_text(c.label.substr(prefix.size()));
}

// The diagram's events: Hopf points of steady sliding and the grazings that end NM branches.
std::vector<EventMark> marks(const SelfExcitedAtlas& a) {
  std::vector<EventMark> out;
  for (const SlidingEvent& e : a.sliding.events)
    if (e.kind == SlidingEventKind::hopf) out.push_back({e.value, false, true});
  for (const NoContactBranch& b : a.cycles)
    for (const NoContactEnd& e : b.ends)
      if (e.kind == NoContactEndKind::grazing) out.push_back({e.value, true, false});
  return out;
}

// Stable and unstable stretches as separate data blocks (gnuplot breaks lines at blank rows),
// the amplitude above, the period below. --xrange sets the parameter axis, --yrange the amplitude's.
std::string draw(const std::string& path, const std::vector<Curve>& cs, const std::string& param, const std::string& title,
                 const PlotOptions& po, const std::vector<EventMark>& marks = {}) {
  std::vector<PlotData> data;
  std::ostringstream amp, per;
  StructureColours colours;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    bool titled = false;  // one legend entry per curve, on its first drawn block
    const std::string colour = curve_colour(cs[i], colours);
    for (int stable = 1; stable >= 0; --stable) {
      PlotData d{"curve" + std::to_string(i) + (stable ? "s" : "u") + ".dat", {}};
      for (std::size_t r = 0; r < cs[i].rows.size(); ++r) {
        lo = std::min(lo, cs[i].rows[r][0]);
        hi = std::max(hi, cs[i].rows[r][0]);
        const bool here = (cs[i].rows[r][3] == 1.0) == (stable == 1);
        const bool next = r + 1 < cs[i].rows.size() && (cs[i].rows[r + 1][3] == 1.0) == (stable == 1);
        if (here || next) d.rows.push_back(cs[i].rows[r]);
        else if (!d.rows.empty() && !d.rows.back().empty()) d.rows.push_back({});
      }
      if (d.rows.empty()) continue;
      const std::string style = " with lines lw 2 lc rgb '" + colour + "' dt " + (stable ? "1" : "2");
      const std::string t = titled ? "''" : gnuplot_quote(curve_text(cs[i]));
      titled = true;
      amp << (amp.tellp() ? ", " : "plot ") << "'" << d.name << "' using 1:2" << style << " title " << t;
      if (cs[i].label != "steady sliding") per << (per.tellp() ? ", " : "plot ") << "'" << d.name << "' using 1:3" << style << " notitle";
      data.push_back(std::move(d));
    }
  }
  if (data.empty()) return "nothing to plot";
  const Axis x = plot_axis(lo, hi, po.xrange);
  std::string keys = line_code_keys(false, true);
  for (const auto& [on, entry] : {std::pair{std::any_of(marks.begin(), marks.end(), [](const EventMark& m) { return m.hopf; }),
                                            ", 1/0 w l lw 1.2 dt 3 lc rgb 'gray20' t 'Hopf'"},
                                  std::pair{std::any_of(marks.begin(), marks.end(), [](const EventMark& m) { return m.grazing; }),
                                            ", 1/0 w l lw 1.2 dt 4 lc rgb 'gray20' t 'GB (grazing)'"}})
    if (on) keys += entry;
  const Canvas canvas = figure_canvas(path, 900, 900, po, 0.9, 1.3);
  const PanelLayout layout = panel_layout(canvas, 2, 1, title, 0, 0, !marks.empty());
  const EventMarksScript events = event_marks_script(marks, x, layout.panel_width_px);
  std::ostringstream script;
  script << canvas.terminal << gnuplot_output() << layout.multiplot << axis_script("x", x) << events.lines << events.labels
         // Steady sliding's amplitude 0 off the frame, so that its line code shows its stability.
         << "set offsets 0, 0, graph 0.05, graph 0.05\nset grid\nset xlabel " << gnuplot_quote(param_text(param))
         << "\nset ylabel 'displacement amplitude'\nset key top left\n"  // inside: the diagram leaves that corner free
         << range_script("y", po.yrange, "") << amp.str() << keys << "\n" << events.unset_labels << "set autoscale y\nset ylabel 'period T'\n"
         << (per.tellp() ? per.str() : std::string("plot 1/0 notitle")) << "\nunset multiplot\n";
  return run_gnuplot(script.str(), data, path, po.keep_dir);
}

void print(const SelfExcitedAtlas& a, const std::string& param, const Parameters& p) {
  std::cout << "steady sliding over " << param << " in [" << num(a.sliding.points.front().value, 10) << ", "
            << num(a.sliding.points.back().value, 10) << "] (" << a.sliding.points.size() << " values)\n";
  for (const SlidingEvent& e : a.sliding.events)
    std::cout << "  " << sliding_event_name(e.kind) << " at " << param << " = " << num(e.value, 15) << "; " << e.detail
              << (e.beyond.empty() ? "" : "; beyond: " + e.beyond) << '\n';
  // The labels of the JSON (atlas_json): stick-slip first, then NM.
  std::map<std::string, int> numbers;
  for (const Branch& b : a.stick_slip) branch_labels(b, &numbers);
  for (const NoContactBranch& b : a.cycles) {
    const std::vector<NoContactLabel> labels = no_contact_labels(b, &numbers);
    std::cout << "NM (pure-slip cycle, domain " << b.domain << ") on [" << num(b.points.front().value, 12) << ", "
              << num(b.points.back().value, 12) << "], " << (b.points[b.points.size() / 2].orbit.stability.stable ? "stable" : "unstable")
              << ", period " << num(b.points.front().orbit.period, 8) << " .. " << num(b.points.back().orbit.period, 8) << '\n';
    for (std::size_t i = 0; i < b.ends.size(); ++i) {
      const NoContactEnd& e = b.ends[i];
      std::cout << "  " << (i < labels.size() ? labels[i].label + ": " : "") << no_contact_end_name(e.kind) << " at " << param << " = " << num(e.value, 15) << " ("
                << no_contact_end_accuracy(NoContactSystem(p, b.domain), b, i) << "); " << e.detail
                << (e.beyond.empty() ? "" : "; beyond: " + e.beyond) << '\n';
    }
  }
  for (std::size_t i = 0; i < a.stick_slip.size(); ++i) {
    const Branch& b = a.stick_slip[i];
    std::cout << "stick-slip " << b.structure.str() << " (" << a.origins[i] << "), period " << num(b.points.front().period, 8) << " .. "
              << num(b.points.back().period, 8) << ":\n";
    std::ostringstream os;
    print_branch(os, b);
    std::cout << os.str();
  }
  for (const std::string& n : a.notes) std::cout << "note: " << n << '\n';
}

nlohmann::json atlas_json(const SelfExcitedAtlas& a, const Parameters& p, const std::string& param) {
  nlohmann::json j;
  j["param"] = param;
  j["parameters"] = to_json(p);
  j["flows"] = flows_json(p);
  j["sliding"] = {{"events", nlohmann::json::array()}, {"points", nlohmann::json::array()}};
  for (const SlidingEvent& e : a.sliding.events)
    j["sliding"]["events"].push_back({{"kind", sliding_event_name(e.kind)}, {"value", e.value}, {"bracket", e.bracket},
                                      {"subcritical", e.subcritical}, {"beyond", e.beyond}, {"at", sliding_json(e.at)}});
  for (const SlidingPoint& q : a.sliding.points)
    if (q.sliding) j["sliding"]["points"].push_back({{"value", q.value}, {"x", q.sliding->x}, {"stable", q.sliding->stable}, {"neutral", q.sliding->neutral}});
  // Labels numbered across the document, so that each names one point: stick-slip first, then NM.
  std::map<std::string, int> numbers;
  j["stick_slip"] = nlohmann::json::array();
  for (std::size_t i = 0; i < a.stick_slip.size(); ++i) {
    nlohmann::json bj = branch_json(a.stick_slip[i], &numbers);
    bj["origin"] = a.origins[i];
    j["stick_slip"].push_back(bj);
  }
  j["NM"] = nlohmann::json::array();
  for (const NoContactBranch& b : a.cycles) j["NM"].push_back(no_contact_branch_json(b, p, 1, &numbers));
  j["notes"] = a.notes;
  return j;
}

}  // namespace

std::string plot_unforced_branch(const std::string& path, const Branch& b, const std::string& title, const PlotOptions& plot) {
  return draw(path, {stick_slip_curve(b)}, std::string(param_name(b.param)), title, plot);
}

int self_excited_atlas_command(const Scene& scene, bool json, const SelfExcitedOptions& options, const std::string& plot_dir,
                               const PlotOptions& plot, const std::string& format) {
  SelfExcitedOptions o = options;
  ProgressReport progress("atlas");
  o.progress = progress.callback();
  const SelfExcitedAtlas a = map_self_excited(scene.params, o);
  progress.finish();
  if (a.stopped || interrupted()) return report_interrupted("atlas", "while mapping the self-excited diagram");
  const std::string param(param_name(o.param));
  if (!plot_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(plot_dir, ec);
    if (ec) throw OutputError("cannot write " + plot_dir + ": " + ec.message());
    const std::string title = "self-excited stick-slip: amplitude and period against " + param + "\n" + scene_title(scene.params, {o.param});
    const std::string why = draw((std::filesystem::path(plot_dir) / ("diagram." + format)).string(), curves(a), param, title, plot, marks(a));
    if (!why.empty()) {
      std::cerr << "stickslip atlas: --plot " << plot_dir << ": " << why << '\n';
      return 1;
    }
  }
  if (json) std::cout << with_provenance(atlas_json(a, scene.params, param), scene.params, nullptr).dump(2) << '\n';
  else print(a, param, scene.params);
  return 0;
}

}  // namespace stickslip::cli
