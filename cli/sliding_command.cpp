// stickslip sliding: steady sliding of an unforced scene, its eigenvalues and stability, and with
// --param its branch with the Hopf points located (the NM cycle born there) and their criticality.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "no_contact_output.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/sliding_branch.hpp"

namespace stickslip::cli {

namespace {

void print_branch(const Parameters& p, const SlidingBranch& br, double from, double to, bool json) {
  const std::string name(param_name(br.param));
  if (json) {
    nlohmann::json j;
    j["structure"] = "sliding";
    j["param"] = name;
    j["parameters"] = to_json(p);
    j["spacing"] = br.spacing;
    j["events"] = nlohmann::json::array();
    for (const SlidingEvent& e : br.events)
      j["events"].push_back({{"kind", sliding_event_name(e.kind)}, {"value", e.value}, {"bracket", e.bracket},
                             {"subcritical", e.subcritical}, {"beyond", e.beyond}, {"detail", e.detail}, {"at", sliding_json(e.at)}});
    j["points"] = nlohmann::json::array();
    for (const SlidingPoint& q : br.points)
      j["points"].push_back(q.sliding ? nlohmann::json{{"value", q.value}, {"sliding", sliding_json(*q.sliding)}}
                                      : nlohmann::json{{"value", q.value}, {"sliding", nullptr}});
    std::cout << with_provenance(j, p, {{"from", from}, {"to", to}, {"points", br.points.size()}}).dump(2) << '\n';
    return;
  }
  std::cout << "steady sliding in " << name << " from " << num(from, 12) << " to " << num(to, 12) << " (" << br.points.size()
            << " values, spacing " << num(br.spacing, 4) << "; crossings closer than that can pair up unseen)\n"
            << "parameters at the start: " << parameters_text(p) << '\n';
  for (const SlidingEvent& e : br.events)
    std::cout << "  " << sliding_event_name(e.kind) << " at " << name << " = " << num(e.value, 15) << " ("
              << located_to(e.value, e.bracket) << "); " << e.detail << (e.beyond.empty() ? "" : "; beyond: " + e.beyond) << '\n';
  if (br.events.empty()) std::cout << "  no event in the range\n";
  NumberTable t({{"", 0, 8, 12}, {"x", 17, 8, 15}, {"damping", 13, 6, 13}});
  const std::size_t every = std::max<std::size_t>(1, br.points.size() / 10);
  for (std::size_t i = 0; i < br.points.size(); i += every) {
    const SlidingPoint& q = br.points[i];
    if (q.sliding) t.add("  ", {q.value, q.sliding->x, q.sliding->damping}, std::string("    ") + sliding_stability_name(*q.sliding));
    else t.add("  ", {q.value}, "    none");
  }
  std::cout << t.str("  " + name, "    stability");
}

class Sliding : public Command {
 public:
  explicit Sliding(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    sub_->add_option("--param", param_, "continue it in this parameter: " + param_names());
    add_number(*sub_, "--from", from_, "start value of --param");
    add_number(*sub_, "--to", to_, "end value of --param");
    add_integer(*sub_, "--points", points_, "evaluated values of --param, ends included (default " + std::to_string(SlidingOptions{}.points) + ")", 2, 1000000);
    add_number(*sub_, "--tol", tol_, "event location tolerance in the parameter (default " + num(SlidingOptions{}.tolerance) + ")");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    if (param_.empty()) return one_point();
    if (!sub_->count("--from") || !sub_->count("--to")) throw InputError("sliding: --param needs --from and --to");
    SlidingOptions o;
    o.param = parameter_option("sliding", "--param", param_);
    o.from = from_;
    o.to = to_;
    o.points = points_;
    o.tolerance = tol_;
    const Scene scene = scene_.resolve("sliding", {{o.param, "--param " + param_}});
    return sliding_branch_command("sliding", scene, scene_.json(), o);
  }

 private:
  int one_point() const { return solve_sliding_command(scene_.resolve("sliding"), scene_.json()); }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  std::string param_;
  double from_ = 0.0, to_ = 0.0, tol_ = SlidingOptions{}.tolerance;
  int points_ = SlidingOptions{}.points;
};

}  // namespace

int sliding_branch_command(const char* command, const Scene& scene, bool json, SlidingOptions o) {
  ProgressReport progress(command);
  o.progress = progress.callback();
  const SlidingBranch br = continue_sliding(scene.params, o);
  progress.finish();
  if (br.end == SlidingEnd::observer) return report_interrupted(command, "after " + std::to_string(br.points.size()) + " values");
  print_branch(scene.params, br, o.from, o.to, json);
  return 0;
}

int continue_sliding_command(const Scene& scene, bool json, const ContinuationOptions& c) {
  const std::optional<double> to = c.upper_bound ? c.upper_bound : c.lower_bound;
  if (!to || (c.lower_bound && c.upper_bound))
    throw InputError("continue --structure sliding: give one --to (steady sliding is evaluated from --from to --to, as `stickslip sliding --param P --from A --to B`)");
  SlidingOptions o;
  o.param = c.param;
  o.from = scene.params.get(c.param);
  o.to = *to;
  o.tolerance = c.tolerance;
  return sliding_branch_command("continue", scene, json, o);
}

std::unique_ptr<Command> make_sliding(CLI::App& sub) { return std::make_unique<Sliding>(sub); }

}  // namespace stickslip::cli
