#include "system_solve.hpp"

#include <fstream>
#include <iostream>
#include <numbers>
#include <nlohmann/json.hpp>

#include "output.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "stickslip/provenance.hpp"
#include "plot_text.hpp"
#include "system_plot.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/system_continuation.hpp"
#include "stickslip/system_orbit.hpp"
#include "stickslip/system_orbit_measures.hpp"

namespace stickslip::cli {

namespace {
std::vector<double> values(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

nlohmann::json system_points_json(const LinearSystem& sys, const std::vector<SystemSwitchingPoint>& points) {
  const bool one = sys.contacts.size() == 1;  // one contact: maps 0, 1, 2 as for one mass
  nlohmann::json pts = nlohmann::json::array();
  for (const SystemSwitchingPoint& q : points)
    pts.push_back({{"map", one ? nlohmann::json(q.domain[0]) : nlohmann::json(joint_domain_text(q.domain))},
                   {"contact", q.contact + 1}, {"x", values(q.x)}, {"v", values(q.v)},
                   {"phase", reduced_phase(q.phase)}, {"duration", q.duration}});
  return pts;
}

namespace {

std::string multiplier_text(std::complex<double> l) {
  std::string s = num(l.real(), 8);
  if (l.imag() != 0.0) s += (l.imag() > 0 ? " + " : " - ") + num(std::abs(l.imag()), 8) + "i";
  return s;
}

nlohmann::json points_json(const LinearSystem& sys, const SystemOrbit& o) { return system_points_json(sys, o.points); }

nlohmann::json eigenvalues_json(const SystemOrbit& o) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& l : o.eigenvalues) j.push_back({{"re", l.real()}, {"im", l.imag()}});
  return j;
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) j.push_back(values(m.row(r).transpose()));
  return j;
}

}  // namespace

nlohmann::json system_json(const LinearSystem& sys) {
  nlohmann::json j{{"mass", matrix_json(sys.mass)}, {"damping1", matrix_json(sys.damping[0])}, {"damping2", matrix_json(sys.damping[1])},
                   {"stiffness1", matrix_json(sys.stiffness[0])}, {"stiffness2", matrix_json(sys.stiffness[1])},
                   {"forcing", values(sys.forcing)}, {"omega", sys.omega}, {"contacts", nlohmann::json::array()}};
  for (const Contact& c : sys.contacts)
    j["contacts"].push_back({{"dof", c.dof + 1}, {"V", c.V}, {"b", c.b}, {"s", c.s}, {"friction", std::string(slip_law_name(c.friction))}});
  return j;
}

namespace {

Eigen::MatrixXd matrix_from_json(const nlohmann::json& j) {
  const auto rows = j.get<std::vector<std::vector<double>>>();
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows.front().size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != static_cast<std::size_t>(m.cols())) throw InputError("a ragged matrix");
    for (std::size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c];
  }
  return m;
}

LinearSystem system_from_json(const nlohmann::json& j) {
  LinearSystem s;
  s.mass = matrix_from_json(j.at("mass"));
  s.damping = {matrix_from_json(j.at("damping1")), matrix_from_json(j.at("damping2"))};
  s.stiffness = {matrix_from_json(j.at("stiffness1")), matrix_from_json(j.at("stiffness2"))};
  const auto a = j.at("forcing").get<std::vector<double>>();
  s.forcing = Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
  s.omega = j.at("omega").get<double>();
  for (const nlohmann::json& c : j.at("contacts")) {
    const auto law = slip_law_from_name(c.at("friction").get<std::string>());
    if (!law) throw InputError("an unknown slip law " + c.at("friction").dump());
    s.contacts.push_back(Contact{c.at("dof").get<int>() - 1, c.at("V").get<double>(), c.at("b").get<double>(), c.at("s").get<double>(), *law});
  }
  return s;
}

nlohmann::json orbit_json(const LinearSystem& sys, const SystemOrbit& o, const SystemSeed& seed) {
  nlohmann::json j;
  j["structure"] = joint_word(o.word);
  j["periods"] = o.periods;
  j["dofs"] = sys.dofs();
  j["contacts"] = sys.contacts.size();
  j["converged"] = o.converged;
  j["admissible"] = o.converged && o.admissible;
  j["transversal"] = o.transversal;
  j["stable"] = o.converged && o.transversal ? nlohmann::json(o.stable) : nlohmann::json(nullptr);  // no multipliers, no claim
  j["reason"] = o.reason;
  j["seed"] = seed.detail;
  j["solver"] = {{"method", "newton"}, {"jacobian", "closed form"}, {"iterations", o.iterations}, {"residual", o.residual}};
  j["points"] = points_json(sys, o);
  j["eigenvalues"] = eigenvalues_json(o);
  j["spectral_radius"] = o.converged && o.transversal ? nlohmann::json(o.spectral_radius) : nlohmann::json(nullptr);
  j["admissibility"] = nlohmann::json::array();
  for (const SystemOrbitCheck& c : o.checks)
    j["admissibility"].push_back({{"segment", c.segment + 1}, {"condition", c.condition}, {"detail", c.detail}, {"margin", c.margin}, {"ok", c.ok}});
  j["time_ms"] = o.time_ms;
  return j;
}

void print_text(const LinearSystem& sys, const SystemOrbit& o, const SystemSeed& seed) {
  std::cout << "system: " << sys.dofs() << " DOFs, " << sys.contacts.size() << " contact" << (sys.contacts.size() > 1 ? "s" : "")
            << ", omega = " << num(sys.omega) << '\n'
            << "structure " << joint_describe(o.word, o.periods) << ": "
            << (!o.converged ? "not converged" : o.admissible ? "admissible" : "not admissible");
  if (o.converged) std::cout << ", " << (!o.transversal ? "stability not computed" : o.stable ? "stable" : "unstable") << (o.admissible ? "" : " root");
  std::cout << "\nseed: " << seed.detail << '\n'
            << "solver: newton (closed-form Jacobian), " << o.iterations << " Newton step" << (o.iterations == 1 ? "" : "s") << ", residual " << num(o.residual, 2) << "; "
            << fixed(o.time_ms, 2) << " ms\n";
  if (!o.converged) return;
  std::cout << "switching points (application order; phase = Ωt mod 2π; duration in phase; c: the contact that switched):\n";
  for (const SystemSwitchingPoint& q : o.points) {
    std::cout << "  " << joint_domain_text(q.domain) << "  c" << q.contact + 1 << "  phase " << fixed(reduced_phase(q.phase), 10, 13)
              << "  duration " << fixed(q.duration, 6, 9) << "  x = [";
    for (int i = 0; i < q.x.size(); ++i) std::cout << (i ? ", " : "") << num(q.x[i], 10);
    std::cout << "]  v = [";
    for (int i = 0; i < q.v.size(); ++i) std::cout << (i ? ", " : "") << num(q.v[i], 10);
    std::cout << "]\n";
  }
  std::cout << "period T = " << num(2.0 * std::numbers::pi * o.periods / sys.omega, 12) << " (2πN/Ω)\n";
  if (!o.transversal) std::cout << "multipliers: none (" << o.reason << ")\n";
  else {
    std::cout << "multipliers (eigenvalues of the monodromy, " << o.eigenvalues.size() << "): ";
    for (std::size_t i = 0; i < o.eigenvalues.size(); ++i) std::cout << (i ? ", " : "") << multiplier_text(o.eigenvalues[i]);
    std::cout << "  (|λ|max = " << num(o.spectral_radius, 6) << ")\n";
  }
  std::size_t met = 0;
  for (const auto& c : o.checks) met += c.ok;
  std::cout << "admissibility: " << met << " of " << o.checks.size() << " conditions met";
  if (const SystemOrbitCheck* f = o.first_failure())
    std::cout << "; first broken: " << f->condition << " at segment " << f->segment + 1 << ": " << f->detail << " (margin " << num(f->margin, 4) << ")";
  else if (const SystemOrbitCheck* t = o.tightest())
    std::cout << "; closest to failing: " << t->condition << " at segment " << t->segment + 1 << ": " << t->detail << " (margin "
              << num(t->margin, 4) << ")";
  std::cout << '\n';
}

// The ends as AUTO labels them, EP1 the lower (first point), EP2 the upper (last): each with its
// parameter value, its end's event (null: the start of a one-way branch), its letters in
// application order and its unknowns, what `continue --restart FILE:EP2` starts from.
nlohmann::json branch_labels(const LinearSystem& sys, const SystemBranch& b) {
  nlohmann::json labels = nlohmann::json::array();
  for (const bool upper : {false, true}) {
    const SystemBranchPoint& p = upper ? b.points.back() : b.points.front();
    nlohmann::json event = nullptr;
    for (const SystemBranchEnd& e : b.ends)
      if ((e.direction == Direction::up) == upper) event = e.event;
    LinearSystem at = sys;
    b.param.set(at, p.value);
    const SystemOrbitEquations eq(at, p.orbit.word, p.orbit.periods);
    labels.push_back({{"label", upper ? "EP2" : "EP1"}, {"point", upper ? b.points.size() - 1 : 0}, {"value", p.value}, {"event", event},
                      {"letters", p.orbit.word}, {"unknowns", values(eq.unknowns(p.orbit.points))}});
  }
  return labels;
}

// The orbit measures of a branch point (per DOF and per contact), from its flows at its value.
SystemOrbitMeasures point_measures(const LinearSystem& sys, const SystemBranch& b, const SystemBranchPoint& p) {
  LinearSystem at = sys;
  b.param.set(at, p.value);
  return system_orbit_measures(SystemOrbitEquations(at, b.word, b.periods), p.orbit);
}

// The one-mass "measures" names, each a list per DOF (max_x, max_v, amplitude) or per contact.
nlohmann::json measures_json(const SystemOrbitMeasures& m) {
  const auto list = [](const Eigen::VectorXd& v) { return std::vector<double>(v.begin(), v.end()); };
  return {{"period", m.period}, {"max_x", list(m.max_x)}, {"max_v", list(m.max_v)}, {"amplitude", list(m.amplitude)},
          {"max_force", list(m.max_force)}, {"dissipated", list(m.dissipated)}, {"stick_fraction", list(m.stick_fraction)}};
}

// One row per branch point: the parameter, the period 2πN/Ω, each switching point's phase
// (mod 2π), x's and v's, the stability (1, 0; empty where not transversal) and the multipliers'
// moduli (empty where not transversal). Its header and rows alone, as every CSV: the provenance
// beside it (FILE.provenance.json).
void write_branch_csv(const std::string& path, const LinearSystem& sys, const SystemBranch& b, const nlohmann::json& provenance) {
  OutputFile f(path);
  std::ostream& out = f.stream();
  out.precision(17);
  const int n = sys.dofs(), M = static_cast<int>(b.word.size());
  out << "value,period";
  for (int j = 1; j <= M; ++j) {
    const std::string p = "p" + std::to_string(j) + "_";
    out << ',' << p << "phase";
    for (const char* q : {"x", "v"})
      for (int i = 1; i <= n; ++i) out << ',' << p << q << i;
  }
  out << ",stable";
  for (int k = 1; k <= 2 * n; ++k) out << ",mu" << k << "_abs";
  const int nc = static_cast<int>(sys.contacts.size());
  for (const char* q : {"max_x", "max_v", "amplitude"})
    for (int i = 1; i <= n; ++i) out << ',' << q << i;
  for (const char* q : {"max_force", "dissipated", "stick_fraction"})
    for (int i = 1; i <= nc; ++i) out << ',' << q << i;
  out << '\n';
  for (const SystemBranchPoint& bp : b.points) {
    LinearSystem at = sys;
    b.param.set(at, bp.value);
    out << bp.value << ',' << 2.0 * std::numbers::pi * bp.orbit.periods / at.omega;
    for (const SystemSwitchingPoint& q : bp.orbit.points) {
      out << ',' << reduced_phase(q.phase);
      for (int i = 0; i < n; ++i) out << ',' << q.x[i];
      for (int i = 0; i < n; ++i) out << ',' << q.v[i];
    }
    out << ',' << (bp.orbit.transversal ? (bp.orbit.stable ? "1" : "0") : "");
    for (int k = 0; k < 2 * n; ++k) {
      out << ',';
      if (bp.orbit.transversal && k < static_cast<int>(bp.orbit.eigenvalues.size())) out << std::abs(bp.orbit.eigenvalues[k]);
    }
    const SystemOrbitMeasures m = point_measures(sys, b, bp);
    for (const Eigen::VectorXd* v : {&m.max_x, &m.max_v, &m.amplitude, &m.max_force, &m.dissipated, &m.stick_fraction})
      for (double q : *v) out << ',' << q;
    out << '\n';
  }
  f.commit();
  write_csv_provenance(path, provenance);
}

nlohmann::json branch_provenance(const LinearSystem& sys, const SystemBranch& b, const SystemContinueRequest& rq) {
  return {{"program", "stickslip"}, {"version", std::string(version())}, {"commit", std::string(git_commit())}, {"command", command_line()},
          {"options", {{"system", system_json(sys)}, {"param", b.param.name()}, {"tolerance", rq.tolerance}}}};
}

}  // namespace

void print_branch_ends(std::ostream& out, const SystemBranch& b) {
  const std::string p = b.param.name();
  for (const SystemBranchEnd& e : b.ends) {
    out << "  " << (e.direction == Direction::up ? "up end:   " : "down end: ") << e.event << " at " << p << " = " << num(e.value, 15);
    if (e.event != "step-limit" && e.event != "min-step" && e.event != "corrector-failure") out << " (located to " << num(e.bracket, 2) << ")";
    if (!e.detail.empty()) out << "; " << e.detail;
    if (!e.beyond.empty()) out << "; beyond: " << e.beyond;
    out << '\n';
  }
}

nlohmann::json branch_json(const LinearSystem& sys, const SystemBranch& b, std::size_t start) {
  nlohmann::json j;
  j["structure"] = joint_word(b.word);
  j["periods"] = b.periods;
  j["param"] = b.param.name();
  j["dofs"] = sys.dofs();
  j["contacts"] = sys.contacts.size();
  j["range"] = {b.points.front().value, b.points.back().value};
  j["start"] = start;
  j["ends"] = nlohmann::json::array();
  for (const SystemBranchEnd& e : b.ends)
    j["ends"].push_back({{"direction", e.direction == Direction::up ? "up" : "down"}, {"event", e.event}, {"value", e.value},
                         {"bracket", e.bracket}, {"detail", e.detail}, {"beyond", e.beyond}});
  j["unstable"] = nlohmann::json::array();
  for (const auto& [lo, hi] : b.unstable) j["unstable"].push_back({lo, hi});
  j["points"] = nlohmann::json::array();
  for (const SystemBranchPoint& p : b.points)
    j["points"].push_back({{"value", p.value}, {"transversal", p.orbit.transversal},
                           {"stable", p.orbit.transversal ? nlohmann::json(p.orbit.stable) : nlohmann::json(nullptr)},
                           {"spectral_radius", p.orbit.transversal ? nlohmann::json(p.orbit.spectral_radius) : nlohmann::json(nullptr)},
                           {"eigenvalues", eigenvalues_json(p.orbit)}, {"points", points_json(sys, p.orbit)},
                           {"measures", measures_json(point_measures(sys, b, p))}});
  j["summary"] = {{"steps", b.steps}, {"rejected", b.rejected}, {"event_solves", b.event_solves}, {"time_ms", b.time_ms}};
  j["labels"] = branch_labels(sys, b);
  j["system"] = system_json(sys);
  return j;
}

namespace {

void print_branch(const LinearSystem& sys, const SystemBranch& b) {
  const std::string p = b.param.name();
  std::cout << "branch of " << joint_word(b.word) << " (N = " << b.periods << ") in " << p << '\n'
            << "system: " << sys.dofs() << " DOFs, " << sys.contacts.size() << " contact" << (sys.contacts.size() > 1 ? "s" : "")
            << "; " << p << " = " << num(b.param.get(sys), 15) << " at the start\n"
            << "range covered: " << p << " in [" << num(b.points.front().value, 15) << ", " << num(b.points.back().value, 15) << "]\n";
  print_branch_ends(std::cout, b);
  bool all = true;
  for (const SystemBranchPoint& q : b.points) all = all && q.orbit.transversal;
  if (b.unstable.empty() && b.points.size() > 1 && all) std::cout << "stable along the whole branch\n";
  for (const auto& [lo, hi] : b.unstable) std::cout << "unstable (or not transversal) for " << p << " in [" << num(lo, 12) << ", " << num(hi, 12) << "]\n";
  std::cout << b.points.size() << " branch points; " << b.steps << " steps (" << b.rejected << " rejected), " << b.event_solves
            << " event solves; " << fixed(b.time_ms, 1) << " ms\n";
}

// The branch as text or JSON, its CSV and its figure; 1 when it was not continued.
int report_branch(const LinearSystem& sys, const SystemBranch& b, double at, const SystemContinueRequest& rq, bool json) {
  if (!b.ok()) {
    std::cerr << "stickslip continue: " << b.reason << '\n';
    return 1;
  }
  std::size_t s0 = 0;
  for (std::size_t i = 0; i < b.points.size(); ++i)
    if (b.points[i].value == at) s0 = i;
  if (!rq.csv.empty()) write_branch_csv(rq.csv, sys, b, branch_provenance(sys, b, rq));
  if (!rq.plot.empty())
    if (const std::string why = draw_system_branch(sys, b, rq.plot, rq.plot_options); !why.empty()) {
      std::cerr << "stickslip continue: --plot " << rq.plot << ": " << why << '\n';
      return 1;
    }
  if (json) std::cout << branch_json(sys, b, s0).dump(2) << '\n';
  else print_branch(sys, b);
  return 0;
}

}  // namespace

namespace {
// The continuation's options from the request: --tol checked, --direction, and --to on one side
// of `at` (`what` names that value in the message).
SystemContinuationOptions continuation_options(const SystemContinueRequest& rq, const SystemParameter& param, double at,
                                               const std::string& what) {
  if (!(rq.tolerance >= 1e-13 && rq.tolerance < 1e-2)) throw InputError("continue: --tol " + num(rq.tolerance) + " must be in [1e-13, 0.01)");
  SystemContinuationOptions o;
  o.tolerance = rq.tolerance;
  o.direction = rq.direction;
  if (rq.to) {
    if (*rq.to == at) throw InputError("continue: --to " + num(*rq.to, 17) + " is " + what + " of " + param.name() + "; it must lie on one side of it");
    (*rq.to > at ? o.upper_bound : o.lower_bound) = *rq.to;
  }
  return o;
}
}  // namespace

int continue_several(const SystemScene& sc, const std::string& path, const SystemContinueRequest& rq, bool json) {
  LinearSystem sys = sc.system;
  sys.validate();
  if (sys.forcing.isZero())
    throw InputError("continue: the scene " + path + " is unforced (forcing = 0); continue takes forced scenes of several masses yet");
  const SystemParameter param = system_parameter(rq.param.empty() ? "omega" : rq.param, sys);
  if (rq.from) {
    param.set(sys, *rq.from);
    try {
      sys.validate();
    } catch (const InputError& e) {
      throw InputError("continue: --from " + num(*rq.from, 17) + " for " + param.name() + ": " + e.what());
    }
  }
  const double at = param.get(sys);
  const SystemContinuationOptions o = continuation_options(rq, param, at, "the start value");
  const int nc = static_cast<int>(sys.contacts.size());
  const std::vector<JointDomain> word = rq.structure.empty() ? std::vector<JointDomain>{} : joint_parse(rq.structure, nc);
  if (!word.empty()) switching_contacts(sys, word);
  ProgressReport progress("continue");
  SimulateOptions so;
  so.progress = progress.callback();
  const SystemSeed seed = seed_by_simulation(sys, sc.initial(), word, rq.periods.value_or(1), so);
  progress.finish();
  if (interrupted()) return report_interrupted("continue", "before an orbit was found");
  if (seed.points.empty()) {
    std::cerr << "stickslip continue: no seed" << (rq.structure.empty() ? "" : " for " + joint_describe(word, rq.periods.value_or(1))) << ": " << seed.why << '\n';
    return 1;
  }
  const SystemOrbit start = solve_system_orbit(sys, seed.word, seed.periods, seed.points);
  return report_branch(sys, continue_system_orbit(sys, start, param, o), at, rq, json);
}

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// The label's point on the branch's system; throws InputError naming the file and what is wrong.
SystemOrbit restart_orbit(const nlohmann::json& doc, const std::string& file, const std::string& label, LinearSystem& sys,
                          SystemParameter& param) {
  std::string known;
  for (const nlohmann::json& l : doc.at("labels")) {
    known += (known.empty() ? "" : ", ") + l.at("label").get<std::string>();
    if (l.at("label") != label) continue;
    sys = system_from_json(doc.at("system"));
    sys.validate();
    param = system_parameter(doc.at("param").get<std::string>(), sys);
    param.set(sys, l.at("value").get<double>());
    sys.validate();
    const SystemOrbitEquations eq(sys, l.at("letters").get<std::vector<JointDomain>>(), doc.at("periods").get<int>());
    const auto u = l.at("unknowns").get<std::vector<double>>();
    if (static_cast<int>(u.size()) != eq.size())
      throw InputError(file + ": label " + label + " holds " + std::to_string(u.size()) + " unknowns, not the " + std::to_string(eq.size()) + " of its word");
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
    Eigen::VectorXd F, size;
    eq.evaluate(z, F, nullptr, &size);
    const double res = (F.array().abs() / (1.0 + size.array())).maxCoeff();
    if (!(res <= 1e-8))
      throw InputError(file + ": label " + label + "'s orbit does not solve its equations there (scaled residual " + num(res, 3) + ", above 1e-08)");
    return system_orbit_at(eq, z);
  }
  throw InputError(file + ": no label '" + label + "'; the labels are " + known);
}

}  // namespace

bool is_system_branch(const std::string& path) {
  const nlohmann::json doc = read_json(path);
  return doc.is_object() && doc.contains("system") && doc.contains("labels");
}

int restart_several(const std::string& path, const std::string& label, const SystemContinueRequest& rq, bool json) {
  const std::string file = "restart " + path;
  LinearSystem sys;
  SystemParameter param;
  SystemOrbit start;
  try {
    start = restart_orbit(read_json(path), file, label, sys, param);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a branch output of several masses (" + e.what() + ")");
  } catch (const InputError& e) {
    const std::string what = e.what();
    throw InputError(what.rfind(file, 0) == 0 ? what : file + ": " + what);
  }
  const double at = param.get(sys);
  const SystemContinuationOptions o = continuation_options(rq, param, at, "the restart's value");
  return report_branch(sys, continue_system_orbit(sys, start, param, o), at, rq, json);
}

int solve_several(const SystemScene& sc, const std::string& path, const std::string& structure, std::optional<int> periods,
                  double tolerance, bool json, const std::string& plot, const PlotOptions& po) {
  const LinearSystem& sys = sc.system;
  sys.validate();
  if (sys.forcing.isZero())
    throw InputError("solve: the scene " + path + " is unforced (forcing = 0); solve takes forced scenes of several masses yet");
  if (!(tolerance > 0.0 && tolerance < 1e-2)) throw InputError("solve: --tol " + num(tolerance) + " must be in (0, 0.01)");
  if (periods && structure.empty())
    throw InputError("solve: --periods " + std::to_string(*periods) + " needs --structure (without it the simulated steady state gives N)");
  const int nc = static_cast<int>(sys.contacts.size());
  const std::vector<JointDomain> word = structure.empty() ? std::vector<JointDomain>{} : joint_parse(structure, nc);
  if (!word.empty()) switching_contacts(sys, word);  // a bad word before the simulation
  const SystemState init = sc.initial();
  ProgressReport progress("solve");
  SimulateOptions so;
  so.progress = progress.callback();
  const SystemSeed seed = seed_by_simulation(sys, init, word, periods.value_or(1), so);
  progress.finish();
  if (interrupted()) return report_interrupted("solve", "before an orbit was found");
  if (seed.points.empty()) {
    std::cerr << "stickslip solve: no seed" << (structure.empty() ? "" : " for " + joint_describe(word, periods.value_or(1))) << ": " << seed.why << '\n';
    return 1;
  }
  SystemOrbitOptions oo;
  oo.tolerance = tolerance;
  const SystemOrbit o = solve_system_orbit(sys, seed.word, seed.periods, seed.points, oo);
  if (!plot.empty() && o.converged) {
    const SystemMotion m = orbit_motion(sys, o, 200, 2);
    const double t0 = o.points.front().phase / sys.omega, T = 2.0 * std::numbers::pi * o.periods / sys.omega;
    const std::string title = "orbit " + structure_text(joint_describe(o.word, o.periods)) + " at Ω = " + num(sys.omega) + ": " + std::to_string(sys.dofs()) +
                              " DOFs, " + std::to_string(sys.contacts.size()) + " contact(s); two periods";
    if (const std::string why = draw_system_motion(sys, m, po.xrange ? (*po.xrange)[0] : t0, po.xrange ? (*po.xrange)[1] : t0 + 2.0 * T, title, plot, po);
        !why.empty()) {
      std::cerr << "stickslip solve: --plot " << plot << ": " << why << '\n';
      return 1;
    }
  }
  if (json) std::cout << orbit_json(sys, o, seed).dump(2) << '\n';
  else print_text(sys, o, seed);
  if (!o.converged || !o.admissible) {
    std::cerr << "stickslip solve: no admissible orbit of " << joint_describe(o.word, o.periods) << " at omega = " << num(sys.omega) << ": "
              << o.reason << '\n';
    return 1;
  }
  return 0;
}

SystemStart scene_start(const SystemScene& scene) {
  return [scene](const LinearSystem& at) {
    SystemScene here = scene;
    here.system = at;
    return here.initial();
  };
}

}  // namespace stickslip::cli
