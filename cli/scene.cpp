#include "scene.hpp"

#include <CLI/CLI.hpp>
#include <functional>

#include "numbers.hpp"
#include "output.hpp"
#include "stickslip/error.hpp"

namespace stickslip::cli {

void SceneOptions::add_to(CLI::App& app, bool with_omega) {
  command_ = app.get_name();
  app.add_option("--scene", scene_path_, "scene file (TOML); default: the paper's scene")->check(CLI::ExistingFile);
  app.add_flag("--json", json_, "write one JSON document on stdout instead of text");
  for (Param p : all_params()) {
    if (p == Param::omega && !with_omega) continue;
    const std::string name(param_name(p));
    options_[p] = add_number(app, "--" + name, values_[p], "override " + name);
  }
  for (const DerivedParam& d : derived_params())
    options_[d.both] = add_number(app, "--" + std::string(param_name(d.both)), values_[d.both], "sets " + d.rule);
  app.add_option("--friction", friction_, "slip law: coulomb, exponential or rational (docs/models.md)")
      ->check(CLI::IsMember({"coulomb", "exponential", "rational"}));
  app.add_option("--flow", flow_, "flows: auto (exact wherever a domain is linear), exact or numeric")
      ->check(CLI::IsMember({"auto", "exact", "numeric"}));
  rtol_option_ = add_number(app, "--rtol", rtol_, "relative tolerance of numeric flows, in (1e-14, 1e-2) (default " + num(FlowOptions{}.rtol) + ")");
}

std::string SceneOptions::first_given() const {
  if (!scene_path_.empty()) return "--scene";
  return first_override();
}

std::string SceneOptions::first_override() const {
  for (const auto& [p, opt] : options_)
    if (opt->count() > 0) return "--" + std::string(param_name(p));
  if (!friction_.empty()) return "--friction";
  if (!flow_.empty()) return "--flow";
  if (rtol_option_->count() > 0) return "--rtol";
  return "";
}

Scene SceneOptions::read(bool several) const {
  if (scene_path_.empty()) return Scene{};
  Scene s = read_scene(scene_path_);
  if (s.several && !several)
    throw InputError(command_ + ": the scene " + scene_path_ + " has several masses ([system]); " + command_ +
                     " does not take several masses yet (simulate does)");
  return s;
}

namespace {

// "scene PATH:LINE: [parameters] " when `why` (Parameters::is_valid's "parameter NAME = ...")
// refuses a value the file gave and the command line did not override; "" otherwise.
std::string file_line_of(const Scene& s, std::string& why, const std::function<bool(Param)>& given) {
  const std::string lead = "parameter ";
  if (why.rfind(lead, 0) != 0) return "";
  const std::string name = why.substr(lead.size(), why.find(' ', lead.size()) - lead.size());
  auto names = [&](Param p) {
    if (param_name(p) == name) return true;
    for (const DerivedParam& d : derived_params())
      if (d.both == p && (param_name(d.first) == name || param_name(d.second) == name)) return true;
    return false;
  };
  for (const auto& [p, at] : s.given_at)
    if (names(p) && !given(p) && !(param_from_name(name) && given(*param_from_name(name)))) {
      why.erase(0, lead.size());
      return "scene " + at + ": [parameters] ";
    }
  return "";
}

}  // namespace

Scene SceneOptions::resolve(const std::string& command, const std::vector<OwnedParam>& owned, const Scene* base) const {
  const std::function<bool(Param)> given = [&](Param p) { return options_.count(p) && options_.at(p)->count() > 0; };
  auto flag = [&](Param p) { return "--" + std::string(param_name(p)) + " " + num(values_.at(p), 17); };
  for (const DerivedParam& d : derived_params())
    for (Param part : {d.first, d.second})
      if (given(d.both) && given(part))
        throw InputError(command + ": " + flag(d.both) + " sets " + d.rule + "; it cannot be combined with " + flag(part) +
                         " (give --" + std::string(param_name(d.first)) + " and --" + std::string(param_name(d.second)) + ", or --" +
                         std::string(param_name(d.both)) + ")");
  for (const OwnedParam& o : owned)
    for (const auto& [p, opt] : options_)
      if (given(p) && overlaps(p, o.param))
        throw InputError(command + ": " + flag(p) + " conflicts with " + o.by + ", which sets " + std::string(param_name(o.param)) +
                         " itself (leave out " + "--" + std::string(param_name(p)) + ")");
  Scene s = base ? *base : read();
  // The derived ones first, so that they cannot undo a part (they are refused together anyway).
  for (const DerivedParam& d : derived_params())
    if (given(d.both)) s.params.set(d.both, values_.at(d.both));
  for (const auto& [p, opt] : options_)
    if (p != Param::b && p != Param::s && p != Param::cubic && given(p)) s.params.set(p, values_.at(p));
  if (!friction_.empty()) s.params.friction = *slip_law_from_name(friction_);
  if (!flow_.empty()) s.params.flow.kind = *flow_kind_from_name(flow_);
  if (rtol_option_->count() > 0) s.params.flow.rtol = rtol_;
  std::string why;
  if (!s.params.is_valid(&why)) {
    const std::string at = file_line_of(s, why, given);
    throw InputError(at + why);
  }
  return s;
}

}  // namespace stickslip::cli
