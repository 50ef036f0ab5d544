#include "atlas_output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "output.hpp"
#include "output_file.hpp"
#include "numbers.hpp"
#include "progress.hpp"
#include "stickslip/error.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip::cli {

namespace {

struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

// The data rows of a reference CSV: '#' comments and blank lines skipped, the header dropped.
std::vector<CsvRow> csv_rows(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError("--compare " + path + ": is a directory, not a CSV file");
  if (std::filesystem::exists(path) && !std::filesystem::is_regular_file(path))
    throw InputError("--compare " + path + ": is not a regular file");
  errno = 0;
  std::ifstream in(path);
  if (!in) throw InputError("--compare " + path + ": cannot be read: " + (errno ? std::strerror(errno) : "open failed"));
  std::vector<CsvRow> rows;
  std::string line;
  bool header = true;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    CsvRow r{n, {}};
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) r.fields.push_back(x);
    rows.push_back(r);
  }
  if (in.bad()) throw InputError("--compare " + path + ": cannot be read: " + std::strerror(errno));
  if (header) throw InputError("--compare " + path + ": no header line (an empty file?)");
  return rows;
}

// Field k of a row as a number; InputError naming the file, the line and the field.
double field_number(const std::string& path, const CsvRow& r, std::size_t k, const char* column) {
  const std::string& t = r.fields.at(k);
  const std::string why = not_a_number(t);
  if (!why.empty()) throw InputError("--compare " + path + ":" + std::to_string(r.line) + ": " + column + ": " + why);
  const double v = std::strtod(t.c_str(), nullptr);
  if (!std::isfinite(v)) throw InputError("--compare " + path + ":" + std::to_string(r.line) + ": " + column + " " + t + " must be finite");
  return v;
}

void need_columns(const std::string& path, const CsvRow& r, std::size_t n, const char* columns) {
  if (r.fields.size() < n)
    throw InputError("--compare " + path + ":" + std::to_string(r.line) + ": " + std::to_string(r.fields.size()) +
                     " columns; " + std::to_string(n) + " are needed (" + columns + ")");
}

}  // namespace

PaperTable read_paper_table(const std::string& table1, const std::string& events) {
  PaperTable t;
  for (const CsvRow& r : csv_rows(table1)) {
    need_columns(table1, r, 3, "structure, omega_low, omega_high");
    PaperInterval i{r.fields[0], r.fields[1], r.fields[2], 0.0, 0.0};
    i.low = field_number(table1, r, 1, "omega_low");
    i.high = field_number(table1, r, 2, "omega_high");
    if (i.structure.find('k') == std::string::npos) {
      try {
        (void)Structure::parse(i.structure);
      } catch (const std::exception& e) {
        throw InputError("--compare " + table1 + ":" + std::to_string(r.line) + ": " + e.what());
      }
    }
    t.intervals.push_back(i);
  }
  for (const CsvRow& r : csv_rows(events)) {
    need_columns(events, r, 4, "kind, omega_low, omega_high, between");
    PaperEvent e{r.fields[0], r.fields[1], r.fields[2], r.fields[3], 0.0, 0.0};
    if (e.kind != "SB" && e.kind != "GB")
      throw InputError("--compare " + events + ":" + std::to_string(r.line) + ": kind \"" + e.kind + "\" must be SB or GB");
    e.low = field_number(events, r, 1, "omega_low");
    e.high = field_number(events, r, 2, "omega_high");
    t.events.push_back(e);
  }
  return t;
}

namespace {

const BranchEnd* end_at(const Branch& b, double v) {
  for (const BranchEnd& e : b.ends)
    if (std::abs(e.event.value - v) <= 1e-9 * (1 + std::abs(v))) return &e;
  return nullptr;
}

// What bounds the branch's interval at its low or high value: the end there (end_name), or the
// local bifurcation passed there, where the branch turns back (a fold; on a doubled branch the
// period doubling it was born at).
std::string end_kind(const Branch& b, bool low) {
  const double v = low ? b.low() : b.high();
  if (const BranchEnd* e = end_at(b, v)) return std::string(end_name(*e));
  for (const Event& e : b.events)
    if (!is_terminal(e.kind) && std::abs(e.value - v) <= 1e-9 * (1 + std::abs(v))) return std::string(event_kind_name(e.kind));
  return "not named";
}

// What the simulator settles on at v (from rest).
std::string simulated_at(const Atlas& a, double v) {
  Parameters p = a.params;
  p.set(a.param, v);
  SimulateOptions o;
  o.periods = 800;
  o.stop_when_settled = true;
  o.progress = interrupt_observer();
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  if (r.stop == SimulationStop::observer) throw Interrupted();
  if (r.steady.kind == SteadyKind::periodic) return Structure::from_maps(r.steady.maps, r.steady.periods).str();
  return r.steady.kind == SteadyKind::no_contact ? "no contact" : "not settled";
}

}  // namespace

std::string paper_kind(const Structure& s, const Event& e) { return sliding_or_grazing(s, e); }

std::string ratio_text(double ratio, double error) {
  // As many decimals as the error leaves certain, and the error's bound itself.
  const int decimals = std::clamp(static_cast<int>(std::floor(-std::log10(std::max(error, 1e-15)))), 0, 10);
  return fixed(ratio, decimals) + " (±" + num(error, 1) + ")";
}

namespace {

// A cascade in three lines: its doublings, their Feigenbaum ratios, and where it was left.
void print_cascade(std::ostream& os, const Cascade& c, const std::string& p) {
  os << "  period-doubling cascade from " << c.first.describe() << ", doublings at " << p << " =";
  for (std::size_t k = 0; k < c.doublings.size(); ++k) {
    const Doubling& d = c.doublings[k];
    os << (k ? "," : "") << " " << num(d.value, 12) << " (" << d.structure.describe() << (d.on_own_branch ? "" : "; at the doubled branch's birth") << ")";
  }
  os << "\n    Feigenbaum ratios (v_k - v_(k-1)) / (v_(k+1) - v_k):";
  if (c.ratios.empty()) os << " none (three doublings are needed, " << c.doublings.size() << " located)";
  for (std::size_t k = 0; k < c.ratios.size(); ++k) os << (k ? "," : "") << " δ_" << k + 1 << " = " << ratio_text(c.ratios[k], c.ratio_errors[k]);
  os << "\n    left: " << c.left << " (" << c.why << ")\n";
}

nlohmann::json cascade_json(const Cascade& c) {
  nlohmann::json d = nlohmann::json::array(), r = nlohmann::json::array();
  for (const Doubling& x : c.doublings)
    d.push_back({{"structure", x.structure.str()}, {"periods", x.structure.periods()}, {"value", x.value}, {"bracket", x.bracket},
                 {"on_own_branch", x.on_own_branch}});
  for (std::size_t k = 0; k < c.ratios.size(); ++k) r.push_back({{"k", k + 1}, {"delta", c.ratios[k]}, {"error", c.ratio_errors[k]}});
  return {{"first", c.first.str()}, {"first_periods", c.first.periods()}, {"doublings", d}, {"feigenbaum_ratios", r},
          {"left", c.left}, {"end", cascade_end_name(c.end)}, {"why", c.why}};
}

}  // namespace

nlohmann::json atlas_json(const Atlas& a) {
  nlohmann::json j;
  j["param"] = std::string(param_name(a.param));
  j["range"] = {a.from, a.to};
  j["parameters"] = to_json(a.params);
  j["flows"] = flows_json(a.params);
  j["branches"] = nlohmann::json::array();
  std::map<std::string, int> numbers;  // labels numbered across the atlas, so each names one point
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    nlohmann::json labels = nlohmann::json::array();
    const std::vector<BranchLabel> ls = branch_labels(br, &numbers);
    for (const BranchLabel& l : ls) {
      labels.push_back(label_json(br, l));
      // An end label names its end as the summary does (a corrector failure is no range-end).
      const BranchEnd* e = l.point == 0 ? br.end(Direction::down) : l.point + 1 == br.points.size() ? br.end(Direction::up) : nullptr;
      if (e && l.kind == e->event.kind) labels.back()["event"] = std::string(end_name(*e));
    }
    // Every point, as continue writes them: the data behind Figs. 13 and 14.
    nlohmann::json points = nlohmann::json::array();
    for (const BranchPoint& p : br.points) points.push_back(point_json(br, p));
    for (const BranchLabel& l : ls) points[l.point]["label"] = l.label;
    j["branches"].push_back({{"structure", br.structure.str()},
                             {"periods", br.structure.periods()},
                             {"low", br.low()},
                             {"high", br.high()},
                             {"low_event", end_kind(br, true)},
                             {"high_event", end_kind(br, false)},
                             {"stable", br.unstable.empty()},
                             {"unstable", br.unstable},
                             {"origin", b.origin},
                             {"labels", labels},
                             {"points", points}});
  }
  j["events"] = nlohmann::json::array();
  for (const Event& e : a.events)
    j["events"].push_back({{"event", std::string(event_kind_name(e.kind))},
                           {"value", e.value},
                           {"next_structure", e.next ? nlohmann::json(e.next->str()) : nlohmann::json(nullptr)},
                           {"detail", e.detail}});
  j["unresolved"] = nlohmann::json::array();
  for (const Unresolved& u : a.unresolved)
    j["unresolved"].push_back({{"low", u.low}, {"high", u.high}, {"kind", unresolved_kind_name(u.kind)}, {"what", u.what},
                               {"evidence", u.evidence}});
  j["no_contact"] = a.no_contact;
  j["NM"] = nlohmann::json::array();
  for (const NoContactBranch& b : a.no_contact_branches) {
    nlohmann::json bj{{"domain", b.domain}, {"range", {b.points.front().value, b.points.back().value}}, {"ends", nlohmann::json::array()}};
    for (const NoContactEnd& e : b.ends)
      bj["ends"].push_back({{"kind", no_contact_end_name(e.kind)}, {"value", e.value}, {"bracket", e.bracket}, {"beyond", e.beyond}, {"detail", e.detail}});
    bj["stable"] = b.points[b.points.size() / 2].orbit.stability.stable;
    bj["neutral"] = b.points[b.points.size() / 2].orbit.neutral;
    j["NM"].push_back(bj);
  }
  j["cascades"] = nlohmann::json::array();
  for (const Cascade& c : a.cascades) j["cascades"].push_back(cascade_json(c));
  j["notes"] = a.notes;
  j["end"] = atlas_end_name(a.end);
  j["time_ms"] = a.time_ms;
  j["simulations"] = a.simulations;
  j["simulated_periods"] = a.simulated_periods;
  return j;
}

std::string atlas_end_name(AtlasEnd e) {
  switch (e) {
    case AtlasEnd::complete: return "complete";
    case AtlasEnd::stopped: return "stopped";
    case AtlasEnd::branch_limit: return "branch limit";
  }
  return "?";
}

void write_atlas_csv(const std::string& path, const Atlas& a, const nlohmann::json& provenance) {
  OutputFile f(path);
  std::ostream& out = f.stream();
  out.precision(15);
  out << "structure,N,low,high,low_event,high_event,stable\n";
  for (const AtlasBranch& b : a.branches)
    out << '"' << b.branch.structure.str() << "\"," << b.branch.structure.periods() << ',' << b.branch.low() << ','
        << b.branch.high() << ',' << end_kind(b.branch, true) << ',' << end_kind(b.branch, false) << ','
        << (b.branch.unstable.empty() ? "yes" : "no") << '\n';
  f.commit();
  write_csv_provenance(path, provenance);
}

std::string atlas_markdown(const Atlas& a) {
  std::ostringstream md;
  const std::string p(param_name(a.param));
  md << "| Mapping structure | N | " << p << " interval | lower end | upper end | stable |\n|---|---|---|---|---|---|\n";
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    md << "| P_{" << br.structure.str() << "} | " << br.structure.periods() << " | (" << num(br.low(), 10) << ", "
       << num(br.high(), 10) << ") | " << end_kind(br, true) << " | " << end_kind(br, false) << " | "
       << (br.unstable.empty() ? "yes" : "no") << " |\n";
  }
  for (const Unresolved& u : a.unresolved)
    md << "| unresolved: " << u.what << " | | (" << num(u.low, 10) << ", " << num(u.high, 10) << ") | " << u.evidence << " | | |\n";
  for (const auto& [lo, hi] : a.no_contact) md << "| no motion reaches y = V (NM) | | (" << num(lo, 10) << ", " << num(hi, 10) << ") | | | |\n";
  md << "\n| " << p << " | event | SB/GB | beyond |\n|---|---|---|---|\n";
  for (const Event& e : a.events) {
    std::string kind = "SB";
    for (const AtlasBranch& b : a.branches)
      if (end_at(b.branch, e.value) && paper_kind(b.branch.structure, end_at(b.branch, e.value)->event) == "GB") kind = "GB";
    md << "| " << num(e.value, 12) << " | " << event_kind_name(e.kind) << " (" << e.detail << ") | " << kind << " | "
       << (e.next ? e.next->str() : "-") << " |\n";
  }
  return md.str();
}

void print_atlas(std::ostream& os, const Atlas& a) {
  const std::string p(param_name(a.param));
  os << "atlas of " << p << " over [" << num(a.from) << ", " << num(a.to) << "]: " << a.branches.size() << " branches, "
     << a.events.size() << " events, " << a.simulations << " simulations, " << fixed(a.time_ms, 1) << " ms\n";
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    os << "  " << br.structure.describe() << "  (" << num(br.low(), 12) << ", " << num(br.high(), 12) << ")  "
       << end_kind(br, true) << " .. " << end_kind(br, false) << (br.unstable.empty() ? "" : "  [unstable in parts]") << '\n';
  }
  for (const Unresolved& u : a.unresolved)
    os << "  unresolved: " << u.what << " on (" << num(u.low, 10) << ", " << num(u.high, 10) << "): " << u.evidence << '\n';
  for (const auto& [lo, hi] : a.no_contact)
    os << "  no motion reaches y = V on (" << num(lo, 10) << ", " << num(hi, 10) << ") (samples at most "
       << num(100.0 * a.resolution, 3) << "% of the " << (a.from > 0.0 ? "log-" : "") << "range apart)\n";
  for (const NoContactBranch& b : a.no_contact_branches) {
    const NoContactOrbit& mid = b.points[b.points.size() / 2].orbit;
    os << "  NM (domain " << b.domain << ") on (" << num(b.points.front().value, 12) << ", " << num(b.points.back().value, 12) << ")  "
       << (mid.neutral ? "neutral" : mid.stability.stable ? "stable" : "unstable");
    for (const NoContactEnd& e : b.ends)
      os << "; " << no_contact_end_name(e.kind) << " at " << num(e.value, 12) << (e.beyond.empty() ? "" : " (beyond: " + e.beyond + ")");
    os << '\n';
  }
  for (const Cascade& c : a.cascades) print_cascade(os, c, p);
  if (a.end == AtlasEnd::branch_limit) os << "  stopped at the limit of branches: the map is incomplete\n";
}

std::string compare_with_paper(const Atlas& a, const PaperTable& paper) {
  std::ostringstream md;
  md << "| structure | paper interval | ours | agrees (±0.001) | evidence where not |\n|---|---|---|---|---|\n";
  for (const PaperInterval& row : paper.intervals) {
    const std::string& name = row.structure;
    const double lo = row.low, hi = row.high;
    std::string ours = "not found", agree = "no", evidence;
    if (name.find('k') != std::string::npos) {
      ours = "outside the range mapped";
      agree = "-";
      for (const Unresolved& u : a.unresolved) ours = u.what + " on (" + num(u.low, 7) + ", " + num(u.high, 7) + ")";
    } else {
      const Structure s = Structure::parse(name);
      for (const AtlasBranch& b : a.branches) {
        const Branch& br = b.branch;
        if (!(br.structure == s) || br.high() < lo - 0.01 || br.low() > hi + 0.01) continue;
        ours = "(" + num(br.low(), 10) + ", " + num(br.high(), 10) + ")";
        const bool ok_lo = std::abs(br.low() - lo) <= 1e-3 + 1e-12 || (lo <= a.from && br.low() <= a.from + 1e-9);
        const bool ok_hi = std::abs(br.high() - hi) <= 1e-3 + 1e-12 || (hi >= a.to && br.high() >= a.to - 1e-9);
        agree = ok_lo && ok_hi ? "yes" : "no";
        auto explain = [&](double paper, double mine) {
          const double mid = 0.5 * (paper + mine);
          return "between the paper's " + num(paper, 6) + " and ours " + num(mine, 9) + " (at " + num(mid, 8) +
                 ") the simulator shows " + simulated_at(a, mid);
        };
        if (!ok_lo) evidence += explain(lo, br.low());
        if (!ok_hi) evidence += (evidence.empty() ? "" : "; ") + explain(hi, br.high());
        break;
      }
    }
    md << "| P_{" << name << "} | (" << row.low_text << ", " << row.high_text << ") | " << ours << " | " << agree << " | " << evidence << " |\n";
  }
  md << "\n| paper event | kind | between | ours | kind | agrees |\n|---|---|---|---|---|---|\n";
  for (const PaperEvent& row : paper.events) {
    const double lo = row.low, hi = row.high;
    const Event* best = nullptr;
    for (const Event& e : a.events)
      if (!best || std::abs(e.value - 0.5 * (lo + hi)) < std::abs(best->value - 0.5 * (lo + hi))) best = &e;
    std::string ours = "-", kind = "-", agree = "-";
    if (best && std::abs(best->value - 0.5 * (lo + hi)) < 5e-3) {
      ours = num(best->value, 10);
      kind = "SB";
      for (const AtlasBranch& b : a.branches)
        if (const BranchEnd* e = end_at(b.branch, best->value); e && paper_kind(b.branch.structure, e->event) == "GB") kind = "GB";
      const bool in = best->value >= lo - 1e-3 && best->value <= hi + 1e-3;
      agree = std::string(kind == row.kind ? "kind yes" : "kind no") + (in ? ", value yes" : ", value no");
    } else if (0.5 * (lo + hi) < a.from || 0.5 * (lo + hi) > a.to) {
      agree = "outside the range mapped";
    }
    std::string between = row.between;  // "201|21": a table cell cannot hold a bare '|'
    for (std::size_t i = between.find('|'); i != std::string::npos; i = between.find('|', i + 4)) between.replace(i, 1, " \\| ");
    md << "| " << row.low_text << "-" << row.high_text << " | " << row.kind << " | " << between << " | " << ours << " | " << kind
       << " | " << agree << " |\n";
  }
  return md.str();
}

}  // namespace stickslip::cli
