#include "stickslip/provenance.hpp"

#include "stickslip/version.hpp"  // generated at build time (io/CMakeLists.txt)

namespace stickslip {

namespace {

const char* direction_name(Direction d) { return d == Direction::up ? "up" : d == Direction::down ? "down" : "both"; }
const char* solver_name(SolverKind k) { return k == SolverKind::ceres ? "ceres" : "newton"; }
nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
std::string name(Param p) { return std::string(param_name(p)); }

nlohmann::json newton_json(const NewtonOptions& o) {
  return {{"max_iterations", o.max_iterations}, {"tolerance", o.tolerance}, {"step_tolerance", o.step_tolerance},
          {"min_damping", o.min_damping}, {"singular_rcond", o.singular_rcond}, {"min_iterations", o.min_iterations}};
}

nlohmann::json ceres_json(const CeresOptions& o) {
  return {{"trust_region", o.trust_region == CeresOptions::TrustRegion::dogleg ? "dogleg" : "levenberg_marquardt"},
          {"max_iterations", o.max_iterations}, {"function_tolerance", o.function_tolerance},
          {"gradient_tolerance", o.gradient_tolerance}, {"parameter_tolerance", o.parameter_tolerance},
          {"initial_trust_region_radius", o.initial_trust_region_radius}};
}

nlohmann::json curve_options_json(const EventCurveOptions& o) {
  return {{"initial_step", o.initial_step}, {"min_step", o.min_step}, {"max_step", o.max_step}, {"max_angle", o.max_angle},
          {"tolerance", o.tolerance}, {"max_points", o.max_points}, {"max_corrector_iterations", o.max_corrector_iterations},
          {"target_iterations", o.target_iterations}};
}

}  // namespace

std::string_view version() { return kVersion; }
std::string_view git_commit() { return kGitCommit; }

nlohmann::json parameters_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (Param q : all_params()) j[name(q)] = p.get(q);
  j["friction"] = std::string(slip_law_name(p.friction));
  return j;
}

nlohmann::json flows_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  bool numeric = false;
  for (int a = 1; a <= 2; ++a) {
    j[std::to_string(a)] = p.numeric(a) ? "numeric" : "exact";
    numeric = numeric || p.numeric(a);
  }
  if (numeric) j["rtol"] = p.flow.rtol;
  return j;
}

nlohmann::json options_json(const SolveOptions& o) {
  nlohmann::json j = {{"solver", solver_name(o.solver)}, {"tolerance", o.tolerance}, {"newton", newton_json(o.newton)},
                      {"ceres", ceres_json(o.ceres)}, {"use_simulation", o.use_simulation}, {"use_search", o.use_search},
                      {"simulate_periods", o.simulate_periods}, {"search_evaluations", o.search_evaluations},
                      {"search_candidates", o.search_candidates}};
  j["guess"] = o.guess ? nlohmann::json{(*o.guess)[0], (*o.guess)[1]} : nlohmann::json(nullptr);
  j["unknowns"] = o.unknowns ? nlohmann::json(std::vector<double>(o.unknowns->begin(), o.unknowns->end())) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json options_json(const ContinuationOptions& o) {
  return {{"param", name(o.param)}, {"direction", direction_name(o.direction)}, {"tolerance", o.tolerance},
          {"corrector_tolerance", o.corrector_tolerance}, {"initial_step", o.initial_step}, {"min_step", o.min_step},
          {"max_step", o.max_step}, {"max_angle", o.max_angle}, {"max_corrector_iterations", o.max_corrector_iterations},
          {"target_iterations", o.target_iterations}, {"max_steps", o.max_steps}, {"lower_bound", optional_json(o.lower_bound)},
          {"upper_bound", optional_json(o.upper_bound)}, {"corrector", solver_name(o.corrector)}, {"ceres", ceres_json(o.ceres)}};
}

nlohmann::json options_json(const SimulateOptions& o) {
  return {{"periods", o.periods}, {"samples_per_period", o.samples_per_period}, {"tolerance", o.tolerance},
          {"max_word", o.max_word}, {"max_switches", o.max_switches}, {"stop_when_settled", o.stop_when_settled},
          {"min_quiet_periods", o.min_quiet_periods}};
}

nlohmann::json options_json(const AtlasOptions& o) {
  return {{"param", name(o.param)}, {"continuation", options_json(o.continuation)}, {"max_word", o.max_word},
          {"simulate_periods", o.simulate_periods}, {"max_branches", o.max_branches}, {"gap_rounds", o.gap_rounds},
          {"min_gap", o.min_gap}, {"follow_period_doubling", o.follow_period_doubling}, {"resolution", o.resolution},
          {"longer_tries", o.longer_tries}, {"max_simulation_steps", o.max_simulation_steps}};
}

nlohmann::json options_json(const SweepOptions& o) {
  return {{"param", name(o.param)}, {"points", o.points}, {"threads", o.threads}, {"periods", o.periods},
          {"log_spaced", o.log_spaced}, {"simulation", options_json(o.simulation)}};
}

nlohmann::json options_json(const RegionsOptions& o) {
  const Window& w = o.window;
  return {{"window", {{"x", name(w.x)}, {"y", name(w.y)}, {"x0", w.x0}, {"x1", w.x1}, {"y0", w.y0}, {"y1", w.y1}}},
          {"lines", o.lines}, {"columns", o.columns}, {"scene_line", o.scene_line}, {"atlas", options_json(o.atlas)},
          {"curves", curve_options_json(o.curves)}, {"check_points", o.check_points}, {"seed", o.seed}};
}

nlohmann::json provenance_json(const Parameters& p, const nlohmann::json& options, const std::string& command) {
  return {{"program", "stickslip"}, {"version", std::string(version())}, {"commit", std::string(git_commit())},
          {"command", command}, {"parameters", parameters_json(p)}, {"flows", flows_json(p)}, {"options", options}};
}

}  // namespace stickslip
