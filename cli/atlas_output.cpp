#include "atlas_output.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "output.hpp"
#include "stickslip/error.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip::cli {

namespace {

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--compare: cannot read " + path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

const BranchEnd* end_at(const Branch& b, double v) {
  for (const BranchEnd& e : b.ends)
    if (std::abs(e.event.value - v) <= 1e-9 * (1 + std::abs(v))) return &e;
  return nullptr;
}

std::string end_kind(const Branch& b, bool low) {
  const double v = low ? b.low() : b.high();
  const BranchEnd* e = end_at(b, v);
  return e ? std::string(event_kind_name(e->event.kind)) : "range-end";
}

// What the simulator settles on at v (from rest).
std::string simulated_at(const Atlas& a, double v) {
  Parameters p = a.params;
  p.set(a.param, v);
  SimulateOptions o;
  o.periods = 800;
  o.stop_when_settled = true;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  if (r.steady.kind == SteadyKind::periodic) return Structure::from_maps(r.steady.maps, r.steady.periods).str();
  return r.steady.kind == SteadyKind::no_contact ? "no contact" : "not settled";
}

}  // namespace

std::string paper_kind(const Structure& s, const Event& e) { return sliding_or_grazing(s, e); }

nlohmann::json atlas_json(const Atlas& a) {
  nlohmann::json j;
  j["param"] = std::string(param_name(a.param));
  j["range"] = {a.from, a.to};
  j["parameters"] = to_json(a.params);
  j["flows"] = flows_json(a.params);
  j["branches"] = nlohmann::json::array();
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    j["branches"].push_back({{"structure", br.structure.str()},
                             {"periods", br.structure.periods()},
                             {"low", br.low()},
                             {"high", br.high()},
                             {"low_event", end_kind(br, true)},
                             {"high_event", end_kind(br, false)},
                             {"stable", br.unstable.empty()},
                             {"unstable", br.unstable},
                             {"origin", b.origin}});
  }
  j["events"] = nlohmann::json::array();
  for (const Event& e : a.events)
    j["events"].push_back({{"event", std::string(event_kind_name(e.kind))},
                           {"value", e.value},
                           {"next_structure", e.next ? nlohmann::json(e.next->str()) : nlohmann::json(nullptr)},
                           {"detail", e.detail}});
  j["unresolved"] = nlohmann::json::array();
  for (const Unresolved& u : a.unresolved)
    j["unresolved"].push_back({{"low", u.low}, {"high", u.high}, {"what", u.what}, {"evidence", u.evidence}});
  j["no_contact"] = a.no_contact;
  j["notes"] = a.notes;
  j["time_ms"] = a.time_ms;
  j["simulations"] = a.simulations;
  return j;
}

void write_atlas_csv(const std::string& path, const Atlas& a) {
  std::ofstream out(path);
  if (!out) throw InputError("--csv " + path + ": cannot write the file");
  out.precision(15);
  out << "structure,N,low,high,low_event,high_event,stable\n";
  for (const AtlasBranch& b : a.branches)
    out << '"' << b.branch.structure.str() << "\"," << b.branch.structure.periods() << ',' << b.branch.low() << ','
        << b.branch.high() << ',' << end_kind(b.branch, true) << ',' << end_kind(b.branch, false) << ','
        << (b.branch.unstable.empty() ? "yes" : "no") << '\n';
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
    md << "| " << u.what << " | | (" << num(u.low, 10) << ", " << num(u.high, 10) << ") | unresolved | | |\n";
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
  for (const auto& [lo, hi] : a.no_contact) os << "  no motion reaches y = V on (" << num(lo, 10) << ", " << num(hi, 10) << ")\n";
}

std::string compare_with_paper(const Atlas& a, const std::string& table1, const std::string& events) {
  std::ostringstream md;
  md << "| structure | paper interval | ours | agrees (±0.001) | evidence where not |\n|---|---|---|---|---|\n";
  for (const auto& row : csv_rows(table1)) {
    const std::string name = row.at(0);
    const double lo = std::stod(row.at(1)), hi = std::stod(row.at(2));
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
    md << "| P_{" << name << "} | (" << row.at(1) << ", " << row.at(2) << ") | " << ours << " | " << agree << " | " << evidence << " |\n";
  }
  md << "\n| paper event | kind | between | ours | kind | agrees |\n|---|---|---|---|---|---|\n";
  for (const auto& row : csv_rows(events)) {
    const double lo = std::stod(row.at(1)), hi = std::stod(row.at(2));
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
      agree = std::string(kind == row.at(0) ? "kind yes" : "kind no") + (in ? ", value yes" : ", value no");
    } else if (0.5 * (lo + hi) < a.from || 0.5 * (lo + hi) > a.to) {
      agree = "outside the range mapped";
    }
    std::string between = row.at(3);  // "201|21": a table cell cannot hold a bare '|'
    for (std::size_t i = between.find('|'); i != std::string::npos; i = between.find('|', i + 4)) between.replace(i, 1, " \\| ");
    md << "| " << row.at(1) << "-" << row.at(2) << " | " << row.at(0) << " | " << between << " | " << ours << " | " << kind
       << " | " << agree << " |\n";
  }
  return md.str();
}

}  // namespace stickslip::cli
