#include "system_atlas.hpp"

#include <cmath>
#include <iostream>
#include <map>

#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "plot_text.hpp"
#include "progress.hpp"
#include "sweep_output.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/system_atlas.hpp"
#include "stickslip/system_sweep.hpp"
#include "system_solve.hpp"

namespace stickslip::cli {

namespace {

std::size_t start_index(const SystemAtlasBranch& b) {
  std::size_t s0 = 0;
  for (std::size_t i = 0; i < b.branch.points.size(); ++i)
    if (b.branch.points[i].value == b.start) s0 = i;
  return s0;
}

nlohmann::json atlas_json(const LinearSystem& sys, const SystemAtlas& a, const SystemParameter& p) {
  nlohmann::json j{{"param", p.name()}, {"dofs", sys.dofs()}, {"contacts", sys.contacts.size()}, {"range", {a.range.first, a.range.second}},
                   {"covered", {a.range.first, a.covered}}, {"stopped", a.stopped.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.stopped)},
                   {"gaps", nlohmann::json::array()}, {"branches", nlohmann::json::array()}};
  for (const auto& [lo, hi] : a.gaps) j["gaps"].push_back({lo, hi});
  for (const SystemAtlasBranch& b : a.branches) {
    LinearSystem at = sys;
    p.set(at, b.start);
    j["branches"].push_back({{"seeded", b.seeded}, {"start_value", b.start}, {"branch", branch_json(at, b.branch, start_index(b))}});
  }
  return j;
}

void print_atlas(const LinearSystem& sys, const SystemAtlas& a, const SystemParameter& p) {
  std::cout << "atlas of " << p.name() << " over [" << num(a.range.first) << ", " << num(a.range.second) << "]: " << a.branches.size() << " branch"
            << (a.branches.size() == 1 ? "" : "es") << "\nsystem: " << sys.dofs() << " DOFs, " << sys.contacts.size() << " contact"
            << (sys.contacts.size() > 1 ? "s" : "") << '\n';
  for (std::size_t k = 0; k < a.branches.size(); ++k) {
    const SystemBranch& b = a.branches[k].branch;
    std::cout << "branch " << k + 1 << ": " << joint_describe(b.word, b.periods) << " over [" << num(b.points.front().value, 12) << ", "
              << num(b.points.back().value, 12) << "], seeded at " << p.name() << " = " << num(a.branches[k].start, 12) << " by "
              << a.branches[k].seeded << (b.unstable.empty() ? "" : "; partly unstable or not transversal") << '\n';
    print_branch_ends(std::cout, b);
  }
  for (const auto& [lo, hi] : a.gaps)
    std::cout << "on no branch: " << p.name() << " in (" << num(lo, 12) << ", " << num(hi, 12)
              << ") (a branch ends and the next begins apart: a jump; simulate there)\n";
  if (a.stopped.empty()) std::cout << "range covered" << (a.gaps.empty() ? "" : " but for the above") << ": " << p.name() << " in [" << num(a.range.first) << ", " << num(a.range.second) << "]\n";
  else std::cout << "range covered: " << p.name() << " in [" << num(a.range.first) << ", " << num(a.covered, 12) << "] only; " << a.stopped << '\n';
}

// One row per switching point of every branch point: the branch (1-based), its word and N,
// the value, the point (1-based), the joint domain it enters, phase mod 2π, x's, v's, and the
// orbit's stability (1, 0; empty where not transversal). To 17 digits; the provenance beside it.
void write_csv(const std::string& path, const LinearSystem& sys, const SystemAtlas& a, const SystemParameter& p) {
  OutputFile f(path);
  std::ostream& out = f.stream();
  out.precision(17);
  const int n = sys.dofs();
  out << "branch,structure,N," << p.name() << ",point,map,phase";
  for (const char* q : {"x", "v"})
    for (int i = 1; i <= n; ++i) out << ',' << q << i;
  out << ",stable\n";
  for (std::size_t k = 0; k < a.branches.size(); ++k) {
    const SystemBranch& b = a.branches[k].branch;
    for (const SystemBranchPoint& q : b.points)
      for (std::size_t j = 0; j < q.orbit.points.size(); ++j) {
        const SystemSwitchingPoint& sp = q.orbit.points[j];
        out << k + 1 << ",\"" << joint_word(b.word) << "\"," << b.periods << ',' << q.value << ',' << j + 1 << ",\""
            << joint_domain_text(sp.domain) << "\"," << reduced_phase(sp.phase);
        for (int i = 0; i < n; ++i) out << ',' << sp.x[i];
        for (int i = 0; i < n; ++i) out << ',' << sp.v[i];
        out << ',' << (q.orbit.transversal ? (q.orbit.stable ? "1" : "0") : "") << '\n';
      }
  }
  f.commit();
  write_csv_provenance(path, {{"program", "stickslip"}, {"version", std::string(version())}, {"commit", std::string(git_commit())},
                              {"command", command_line()}, {"options", {{"system", system_json(sys)}, {"param", p.name()}}}});
}

// Each branch's points as sweep dots (the switching phases, each DOF's stroboscopic x from the
// orbit by its exact flows), a colour per word: the sweep figure's shape (plot_sweep_panels).
std::string draw(const LinearSystem& sys, const SystemAtlas& a, const SystemParameter& p, const SystemAtlasRequest& rq) {
  const int n = sys.dofs();
  std::map<std::string, SweepDots> by;
  for (const SystemAtlasBranch& ab : a.branches) {
    const SystemBranch& b = ab.branch;
    const std::string key = joint_word(b.word) + (b.periods != 1 ? " N=" + std::to_string(b.periods) : "");
    SweepDots& d = by[key];
    d.key = key;
    d.legend = structure_text(joint_describe(b.word, b.periods));
    for (const SystemBranchPoint& q : b.points) {
      LinearSystem at = sys;
      p.set(at, q.value);
      for (const SystemSwitchingPoint& sp : q.orbit.points) {
        std::vector<double> row{q.value, reduced_phase(sp.phase)};
        row.resize(2 + n, NAN);
        d.rows.push_back(row);
      }
      for (const SystemState& z : stroboscopic_states(at, q.orbit.points)) {
        std::vector<double> row{q.value, NAN};
        for (int i = 0; i < n; ++i) row.push_back(z.x[i]);
        d.rows.push_back(row);
      }
    }
  }
  std::vector<SweepDots> words;
  for (auto& [k, d] : by) words.push_back(std::move(d));
  std::vector<std::string> ylabels;
  for (int i = 1; i <= n; ++i) ylabels.push_back("x_" + std::to_string(i) + " at Ωt ≡ 0 mod 2π (DOF " + std::to_string(i) + ")");
  const std::string title = "atlas: " + std::to_string(a.branches.size()) + " branches, " + std::to_string(n) + " DOFs, " +
                            std::to_string(sys.contacts.size()) + " contact(s)";
  return plot_sweep_panels(rq.plot, words, {}, ylabels, p.name(), title, a.range, rq.plot_options);
}

}  // namespace

int atlas_several(const SystemScene& sc, const std::string& path, const SystemAtlasRequest& rq, bool json) {
  const LinearSystem& sys = sc.system;
  sys.validate();
  (void)path;
  const SystemParameter param = system_parameter(rq.param, sys, "atlas");
  if (!(rq.tolerance >= 1e-13 && rq.tolerance < 1e-2)) throw InputError("atlas: --tol " + num(rq.tolerance) + " must be in [1e-13, 0.01)");
  SystemAtlasOptions o;
  o.continuation.tolerance = rq.tolerance;
  ProgressReport progress("atlas");
  o.simulation.progress = progress.callback();
  const SystemStart start = scene_start(sc);
  const SystemAtlas a = atlas_system(sys, param, {rq.from, rq.to}, start, o);
  progress.finish();
  if (interrupted()) return report_interrupted("atlas", "after " + std::to_string(a.branches.size()) + " branches");
  if (!rq.csv.empty()) write_csv(rq.csv, sys, a, param);
  if (!rq.plot.empty())
    if (const std::string why = draw(sys, a, param, rq); !why.empty()) {
      std::cerr << "stickslip atlas: --plot " << rq.plot << ": " << why << '\n';
      return 1;
    }
  if (json) std::cout << atlas_json(sys, a, param).dump(2) << '\n';
  else print_atlas(sys, a, param);
  if (a.stopped.empty()) return 0;
  std::cerr << "stickslip atlas: the range is covered to " << param.name() << " = " << num(a.covered, 12) << " only: " << a.stopped << '\n';
  return 1;
}

}  // namespace stickslip::cli
