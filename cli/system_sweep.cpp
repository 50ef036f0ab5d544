#include "system_sweep.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>

#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "plot_text.hpp"
#include "progress.hpp"
#include "simulation_output.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/system_sweep.hpp"
#include "sweep_output.hpp"
#include "system_solve.hpp"

namespace stickslip::cli {

namespace {

std::vector<double> values(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

bool periodic(const SystemSweepSample& s) { return s.steady.kind == SteadyKind::periodic; }

// "[22][21][22][12], N = 1", or "unsettled", "stuck", "NM".
std::string label(const SystemSweepSample& s) {
  if (periodic(s)) return joint_describe(s.steady.maps, s.steady.periods);
  SteadyState one;
  one.kind = s.steady.kind;
  return steady_label(one);
}

nlohmann::json sweep_json(const LinearSystem& sys, const SystemSweepResult& r, const std::string& param) {
  nlohmann::json j{{"param", param}, {"dofs", sys.dofs()}, {"contacts", sys.contacts.size()}, {"samples", nlohmann::json::array()}};
  for (const SystemSweepSample& s : r.samples) {
    nlohmann::json section = nlohmann::json::array();
    for (const SystemState& q : s.section) section.push_back({{"x", values(q.x)}, {"v", values(q.v)}});
    nlohmann::json e{{"value", s.value},
                     {"structure", periodic(s) ? nlohmann::json(joint_word(s.steady.maps)) : nlohmann::json(nullptr)},
                     {"periods", periodic(s) ? nlohmann::json(s.steady.periods) : nlohmann::json(nullptr)},
                     {"steady", steady_kind_name(s.steady.kind)},
                     {"simulated_periods", s.simulated_periods},
                     {"points", system_points_json(sys, canonical_points(s.steady))},
                     {"section", section}};
    if (!periodic(s)) e["reason"] = s.steady.reason;
    j["samples"].push_back(e);
  }
  return j;
}

// One row per switching point and per section point: value, structure, N, what the row is
// ("switching" or "section"), the joint domain entered (switching points), phase mod 2π, x's, v's.
void write_csv(const std::string& path, const LinearSystem& sys, const SystemSweepResult& r, const std::string& param,
               const nlohmann::json& provenance) {
  OutputFile f(path);
  std::ostream& out = f.stream();
  out.precision(17);
  const int n = sys.dofs();
  out << param << ",structure,N,point,map,phase";
  for (const char* q : {"x", "v"})
    for (int i = 1; i <= n; ++i) out << ',' << q << i;
  out << '\n';
  auto state = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    for (int i = 0; i < n; ++i) out << ',' << x[i];
    for (int i = 0; i < n; ++i) out << ',' << v[i];
    out << '\n';
  };
  for (const SystemSweepSample& s : r.samples) {
    const std::string lead = [&] {
      std::ostringstream os;
      os.precision(17);
      os << s.value << ",\"" << (periodic(s) ? joint_word(s.steady.maps) : label(s)) << "\"," << (periodic(s) ? std::to_string(s.steady.periods) : "");
      return os.str();
    }();
    if (s.steady.points.empty() && s.section.empty()) out << lead << ",,," << std::string(2 * n, ',') << '\n';
    for (const SystemSwitchingPoint& q : canonical_points(s.steady)) {
      out << lead << ",switching,\"" << joint_domain_text(q.domain) << "\"," << reduced_phase(q.phase);
      state(q.x, q.v);
    }
    for (const SystemState& q : s.section) {
      out << lead << ",section,," << reduced_phase(q.phase);
      state(q.x, q.v);
    }
  }
  f.commit();
  write_csv_provenance(path, provenance);
}

// Per word its dots (value, switching phase, then the measure of each DOF at the section
// points), and the unsettled samples' section points as the cloud.
std::string draw(const LinearSystem& sys, const SystemSweepResult& r, const SystemSweepRequest& rq) {
  const int n = sys.dofs();
  const bool v = rq.measure == "v";
  std::map<std::string, SweepDots> by;
  std::vector<std::vector<double>> cloud;
  for (const SystemSweepSample& s : r.samples) {
    if (!periodic(s)) {
      for (const SystemState& q : s.section) {
        std::vector<double> row{s.value};
        for (int i = 0; i < n; ++i) row.push_back(v ? q.v[i] : q.x[i]);
        cloud.push_back(row);
      }
      continue;
    }
    const std::string key = joint_word(s.steady.maps) + (s.steady.periods != 1 ? " N=" + std::to_string(s.steady.periods) : "");
    SweepDots& d = by[key];
    d.key = key;
    d.legend = structure_text(joint_describe(s.steady.maps, s.steady.periods));
    for (const SystemSwitchingPoint& q : s.steady.points) {
      std::vector<double> row{s.value, reduced_phase(q.phase)};
      row.resize(2 + n, NAN);
      d.rows.push_back(row);
    }
    for (const SystemState& q : s.section) {
      std::vector<double> row{s.value, NAN};
      for (int i = 0; i < n; ++i) row.push_back(v ? q.v[i] : q.x[i]);
      d.rows.push_back(row);
    }
  }
  std::vector<SweepDots> words;
  for (auto& [k, d] : by) words.push_back(std::move(d));
  std::vector<std::string> ylabels;
  for (int i = 1; i <= n; ++i)
    ylabels.push_back((v ? "v_" : "x_") + std::to_string(i) + " at Ωt ≡ 0 mod 2π (DOF " + std::to_string(i) + ")");
  const std::string title = "brute-force simulation (" + std::to_string(r.samples.size()) + " values): " + std::to_string(n) + " DOFs, " +
                            std::to_string(sys.contacts.size()) + " contact(s)";
  return plot_sweep_panels(rq.plot, words, cloud, ylabels, rq.param, title, {rq.from, rq.to}, rq.plot_options);
}

}  // namespace

int sweep_several(const SystemScene& sc, const std::string& path, const SystemSweepRequest& rq, bool json) {
  const LinearSystem& sys = sc.system;
  sys.validate();
  const SystemParameter param = system_parameter(rq.param, sys, "sweep");
  if (rq.measure != "x" && rq.measure != "v") throw InputError("sweep: --measure " + rq.measure + " must be x or v (the section's displacements or velocities)");
  SweepOptions o = rq.options;
  const auto t0 = std::chrono::steady_clock::now();
  ProgressReport progress("sweep");
  o.progress = progress.callback();
  const SystemStart start = scene_start(sc);
  const SystemSweepResult r = sweep_system(sys, param, {rq.from, rq.to}, start, o);
  progress.finish();
  if (r.end == SweepEnd::stopped)
    return report_interrupted("sweep", "after " + std::to_string(r.simulated) + " of " + std::to_string(o.points) + " values");
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json options{{"system", system_json(sys)}, {"scene", path}, {"param", param.name()}, {"points", o.points},
                               {"periods", o.periods}, {"cloud", o.cloud}};
  if (!rq.csv.empty())
    write_csv(rq.csv, sys, r, param.name(),
              {{"program", "stickslip"}, {"version", std::string(version())}, {"commit", std::string(git_commit())}, {"command", command_line()},
               {"options", options}});
  if (!rq.plot.empty())
    if (const std::string why = draw(sys, r, rq); !why.empty()) {
      std::cerr << "stickslip sweep: --plot " << rq.plot << ": " << why << '\n';
      return 1;
    }
  if (json) {
    std::cout << sweep_json(sys, r, param.name()).dump(2) << '\n';
  } else {
    std::vector<std::pair<double, std::string>> labelled;
    for (const SystemSweepSample& s : r.samples) labelled.emplace_back(s.value, label(s));
    std::cout << "system: " << sys.dofs() << " DOFs, " << sys.contacts.size() << " contact" << (sys.contacts.size() > 1 ? "s" : "") << '\n';
    print_sweep_runs(std::cout, param.name(), rq.from, rq.to, r.samples.size(), ms, label_runs(labelled));
  }
  for (const SystemSweepSample& s : r.samples)
    if (s.steady.kind != SteadyKind::unsettled) return 0;
  std::cerr << "stickslip sweep: none of the " << r.samples.size() << " simulations settled within " << num(o.periods)
            << " periods (--periods sets the length)\n";
  return 1;
}

}  // namespace stickslip::cli
