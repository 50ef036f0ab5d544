#include "no_contact_output.hpp"

#include <iostream>

#include "numbers.hpp"
#include "output.hpp"
#include "stickslip/error.hpp"

namespace stickslip::cli {

namespace {

nlohmann::json stability_json(const Stability& st) {
  nlohmann::json e = nlohmann::json::array();
  for (int i = 0; i < st.count; ++i) e.push_back({{"re", st.eigenvalues[i].real()}, {"im", st.eigenvalues[i].imag()}});
  return e;
}

std::string multipliers_text(const Stability& st) {
  std::string s;
  for (int i = 0; i < st.count; ++i) {
    const auto l = st.eigenvalues[i];
    s += (i ? ", " : "") + num(l.real(), 8);
    if (l.imag() != 0.0) s += (l.imag() > 0 ? " + " : " - ") + num(std::abs(l.imag()), 8) + "i";
  }
  if (st.trivial) s += "; trivial multiplier of the time shift: " + num(*st.trivial, 12);
  return s;
}

NoContactOptions options_from(const std::vector<double>& guess, int periods) {
  NoContactOptions o;
  o.periods = periods;
  if (guess.size() == 2) o.guess = Eigen::Vector2d(guess[0], guess[1]);
  return o;
}

void print_orbit(const NoContactOrbit& o, const Parameters& p) {
  const bool unforced = p.A0 == 0.0;
  std::cout << "structure NM (never reaches y = V) in domain " << o.domain << ": "
            << (o.neutral ? "neutral (multipliers on the unit circle)" : o.stability.stable ? "stable" : "unstable")
            << "\nparameters: " << p.str() << '\n'
            << "solver: newton, " << o.solver.brief_report() << '\n'
            << (unforced ? "section y = 0 at the largest displacement: x0 = " + num(o.start[0], 12)
                         : "stroboscopic section phase = 0: x0 = " + num(o.start[0], 12) + ", y0 = " + num(o.start[1], 12))
            << '\n'
            << "period T = " << num(o.period, 12) << (unforced ? " (unforced: an unknown)" : " (2πN/Ω)")
            << ", velocity amplitude " << num(o.amplitude, 8) << '\n'
            << "closest approach to y = V: " << num(o.closest.g, 10) << " at t = " << num(o.closest.t, 8) << '\n'
            << (unforced ? "Floquet multiplier: " : "eigenvalues of the monodromy matrix: ") << multipliers_text(o.stability) << '\n';
}

}  // namespace

std::string no_contact_end_accuracy(const NoContactSystem& sys, const NoContactBranch& b, std::size_t end) {
  const NoContactEnd& e = b.ends[end];
  if (e.without_flow) return located_to(e.value, e.bracket);
  const double tight = relocation_rtol(sys.parameters());
  const std::optional<double> moved = tight > 0.0 ? no_contact_end_flow_error(sys, b, end, tight) : std::nullopt;
  return located_to(e.value, e.bracket, sys.parameters(), moved, tight);
}

nlohmann::json sliding_json(const SteadySliding& e) {
  nlohmann::json eig = nlohmann::json::array();
  for (const auto& l : e.eigenvalues) eig.push_back({{"re", l.real()}, {"im", l.imag()}});
  return {{"domain", e.domain}, {"x", e.x}, {"friction", e.friction}, {"slope", e.slope}, {"damping", e.damping},
          {"stiffness", e.stiffness}, {"eigenvalues", eig}, {"stable", e.stable}, {"neutral", e.neutral}, {"lyapunov", e.lyapunov}};
}

nlohmann::json no_contact_json(const NoContactOrbit& o, const Parameters& p) {
  nlohmann::json j;
  j["structure"] = "NM";
  j["domain"] = o.domain;
  j["autonomous"] = p.A0 == 0.0;
  j["status"] = no_contact_status_name(o.status);
  j["x0"] = o.start[0];
  j["y0"] = o.start[1];
  j["period"] = o.period;
  j["amplitude"] = o.amplitude;
  j["closest_approach"] = {{"g", o.closest.g}, {"t", o.closest.t}, {"x", o.closest.x}, {"y", o.closest.y}};
  j["eigenvalues"] = stability_json(o.stability);
  if (o.stability.trivial) j["trivial_multiplier"] = *o.stability.trivial;
  j["stable"] = o.stability.stable;
  j["neutral"] = o.neutral;
  j["residual"] = o.residual;
  return j;
}

int solve_no_contact_command(const Scene& scene, bool json, const std::vector<double>& guess, int periods, double tolerance) {
  const Parameters& p = scene.params;
  NoContactOptions no = options_from(guess, periods);
  no.tolerance = tolerance;
  const NoContactOrbit o = solve_no_contact(p, no);
  // Only an orbit (NM, or one that crosses y = V) has a period and a verdict to show.
  const bool orbit = o.status == NoContactStatus::found || o.status == NoContactStatus::touches;
  if (json) {
    nlohmann::json j = orbit ? no_contact_json(o, p) : nlohmann::json{{"structure", "NM"}, {"status", no_contact_status_name(o.status)}};
    j["parameters"] = to_json(p);
    j["flows"] = flows_json(p);
    if (!o.ok()) j["reason"] = o.reason;
    std::cout << with_provenance(j, p, {{"tolerance", tolerance}, {"periods", periods}}).dump(2) << '\n';
  } else if (orbit) {
    print_orbit(o, p);
  }
  if (!o.ok()) {
    std::cerr << "stickslip solve: no NM orbit: " << o.reason << '\n';
    return 1;
  }
  return 0;
}

int solve_sliding_command(const Scene& scene, bool json) {
  const SteadySliding e = steady_sliding(scene.params);
  if (json) {
    nlohmann::json j = sliding_json(e);
    j["structure"] = "sliding";
    j["parameters"] = to_json(scene.params);
    std::cout << with_provenance(j, scene.params, nullptr).dump(2) << '\n';
    return 0;
  }
  std::string eig;
  for (const auto& l : e.eigenvalues) {
    eig += (eig.empty() ? "" : ", ") + num(l.real(), 8);
    if (l.imag() != 0.0) eig += (l.imag() > 0 ? " + " : " - ") + num(std::abs(l.imag()), 8) + "i";
  }
  std::cout << "steady sliding in domain " << e.domain << " (y = 0, w = -V): " << sliding_stability_name(e) << (e.neutral ? " (a centre: no effective damping)" : "") << '\n'
            << "parameters: " << parameters_text(scene.params) << '\n'
            << "x = " << num(e.x, 12) << ", friction b(-V) = " << num(e.friction, 10) << ", slope b'(-V) = " << num(e.slope, 10) << '\n'
            << "effective damping 2d + b' = " << num(e.damping, 10) << ", stiffness c + 3 cubic x^2 = " << num(e.stiffness, 10) << '\n'
            << "eigenvalues: " << eig << '\n'
            << "first Lyapunov coefficient -b'''/16 = " << num(e.lyapunov, 8) << " (decides a Hopf point where the damping vanishes)\n";
  return 0;
}

std::vector<NoContactLabel> no_contact_labels(const NoContactBranch& b, std::map<std::string, int>* numbers) {
  std::map<std::string, int> own;
  std::map<std::string, int>& n = numbers ? *numbers : own;
  std::vector<NoContactLabel> out;
  if (b.points.empty()) return out;
  auto add = [&](std::size_t point, std::size_t end) {
    out.push_back({"EP" + std::to_string(++n["EP"]), point, end < b.ends.size() ? no_contact_end_name(b.ends[end].kind) : ""});
  };
  add(0, 0);
  if (b.points.size() > 1) add(b.points.size() - 1, 1);
  return out;
}

nlohmann::json no_contact_branch_json(const NoContactBranch& b, const Parameters& p, int periods, std::map<std::string, int>* numbers) {
  nlohmann::json j{{"structure", "NM"}, {"domain", b.domain}, {"periods", periods}, {"param", std::string(param_name(b.param))}};
  j["ends"] = nlohmann::json::array();
  for (const NoContactEnd& e : b.ends)
    j["ends"].push_back({{"kind", no_contact_end_name(e.kind)}, {"value", e.value}, {"bracket", e.bracket}, {"beyond", e.beyond},
                         {"detail", e.detail}});
  j["points"] = nlohmann::json::array();
  for (const NoContactPoint& q : b.points) {
    nlohmann::json pj = no_contact_json(q.orbit, p);
    pj["value"] = q.value;
    j["points"].push_back(pj);
  }
  j["labels"] = nlohmann::json::array();
  for (const NoContactLabel& l : no_contact_labels(b, numbers)) {
    const NoContactPoint& q = b.points[l.point];
    j["labels"].push_back({{"label", l.label},
                           {"event", l.event.empty() ? nlohmann::json(nullptr) : nlohmann::json(l.event)},
                           {"value", q.value},
                           {"point", l.point},
                           {"word", "NM"},
                           {"unknowns", {q.orbit.z[0], q.orbit.z[1]}}});
    j["points"][l.point]["label"] = l.label;
  }
  return j;
}

int continue_no_contact_command(const Scene& scene, bool json, Param param, double from, std::optional<double> lower,
                                std::optional<double> upper, double tol, const std::vector<double>& guess, int periods) {
  Parameters p = scene.params;
  p.set(param, from);
  p.validate();
  const NoContactOrbit o = solve_no_contact(p, options_from(guess, periods));
  if (!o.ok()) {
    std::cerr << "stickslip continue: no NM orbit at " << param_name(param) << " = " << num(from) << ": " << o.reason << '\n';
    return 1;
  }
  return continue_no_contact_from(p, json, param, o.domain, periods, o.z, lower, upper, tol);
}

int continue_no_contact_from(const Parameters& p, bool json, Param param, int domain, int periods, const Eigen::Vector2d& z,
                             std::optional<double> lower, std::optional<double> upper, double tol) {
  NoContactBranchOptions bo;
  bo.param = param;
  bo.lower_bound = lower;
  bo.upper_bound = upper;
  bo.tolerance = tol;
  const NoContactSystem sys(p, domain, periods);
  const NoContactBranch b = continue_no_contact(sys, z, bo);
  if (!b.ok) {
    std::cerr << "stickslip continue: " << b.reason << '\n';
    return 1;
  }
  const std::string name(param_name(param));
  if (json) {
    nlohmann::json j = no_contact_branch_json(b, p, periods, nullptr);
    const double tight = relocation_rtol(p);
    for (std::size_t i = 0; i < b.ends.size(); ++i) {
      const bool measured = !b.ends[i].without_flow && tight > 0.0;
      const std::optional<double> moved = measured ? no_contact_end_flow_error(sys, b, i, tight) : std::nullopt;
      add_accuracy(j["ends"][i], b.ends[i].value, b.ends[i].bracket, p, moved, tight, b.ends[i].without_flow);
    }
    j["parameters"] = to_json(p);
    j["flows"] = flows_json(p);
    std::cout << with_provenance(j, p, {{"tolerance", tol}, {"periods", periods}}).dump(2) << '\n';
    return 0;
  }
  std::cout << "branch of NM (domain " << b.domain << ") in " << name << "\nparameters at the start: " << parameters_text(p) << '\n'
            << "range covered: " << name << " in [" << num(b.points.front().value, 15) << ", " << num(b.points.back().value, 15) << "]\n";
  const std::vector<NoContactLabel> labels = no_contact_labels(b, nullptr);
  for (std::size_t i = 0; i < b.ends.size(); ++i) {
    const NoContactEnd& e = b.ends[i];
    const std::string label = i < labels.size() ? " (" + labels[i].label + ")" : "";
    std::cout << "  " << (i == 0 ? "down end" + label + ": " : "up end" + label + ":   ") << no_contact_end_name(e.kind) << " at " << name << " = "
              << num(e.value, 15) << " (" << no_contact_end_accuracy(sys, b, i) << ")" << (e.detail.empty() ? "" : "; " + e.detail)
              << "; beyond: " << (e.beyond.empty() ? "not named" : e.beyond) << '\n';
  }
  NumberTable t({{"", 0, 8, 12}, {"period", 17, 8, 15}, {"amplitude", 15, 8, 15}});
  const std::size_t every = std::max<std::size_t>(1, b.points.size() / 10);
  for (std::size_t i = 0; i < b.points.size(); i += every) {
    const NoContactPoint& q = b.points[i];
    t.add("  ", {q.value, q.orbit.period, q.orbit.amplitude},
          std::string("    ") + (q.orbit.neutral ? "neutral" : q.orbit.stability.stable ? "stable" : "unstable"));
  }
  std::cout << t.str("  " + name, "    stability");
  std::cout << b.points.size() << " branch points\n";
  return 0;
}

}  // namespace stickslip::cli
