#include "scene.hpp"

#include <CLI/CLI.hpp>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "stickslip/error.hpp"

namespace stickslip::cli {

namespace {

std::string where(const std::string& path, const toml::source_region& r) {
  return path + ":" + std::to_string(r.begin.line);
}

double number(const toml::node& n, const std::string& path, const std::string& key) {
  if (auto v = n.value<double>()) return *v;
  throw InputError("scene " + where(path, n.source()) + ": " + key + " must be a number");
}

// The slip law named by a text key: coulomb, exponential or rational.
SlipLaw slip_law(const toml::node& n, const std::string& path) {
  const auto text = n.value<std::string>();
  const auto law = text ? slip_law_from_name(*text) : std::nullopt;
  if (!law)
    throw InputError("scene " + where(path, n.source()) + ": friction" + (text ? " = \"" + *text + "\"" : std::string()) +
                     " must be one of \"coulomb\", \"exponential\", \"rational\"");
  return *law;
}

void check_keys(const toml::table& t, const std::set<std::string>& allowed, const std::string& path,
                const std::string& section) {
  for (const auto& [k, v] : t) {
    if (!allowed.count(std::string(k.str()))) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError("scene " + where(path, v.source()) + ": unknown key '" + std::string(k.str()) + "' in " +
                       section + "; allowed: " + list);
    }
  }
}

}  // namespace

Scene load_scene(const std::string& path) {
  toml::table doc;
  try {
    doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "scene " << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw InputError(os.str());
  }
  Scene s;
  check_keys(doc, {"name", "parameters", "flow", "orbit", "initial"}, path, "the scene");
  if (auto n = doc["name"].value<std::string>()) s.name = *n;
  if (auto* p = doc["parameters"].as_table()) {
    std::set<std::string> names;
    for (Param q : all_param_names()) names.insert(std::string(param_name(q)));
    names.insert("friction");
    check_keys(*p, names, path, "[parameters]");
    for (const auto& [k, v] : *p) {
      if (k.str() == "friction") {
        s.params.friction = slip_law(v, path);
        continue;
      }
      s.params.set(*param_from_name(k.str()), number(v, path, std::string(k.str())));
    }
  } else if (doc.contains("parameters")) {
    throw InputError("scene " + path + ": [parameters] must be a table");
  }
  if (auto* f = doc["flow"].as_table()) {
    check_keys(*f, {"kind", "rtol"}, path, "[flow]");
    if (const toml::node* k = f->get("kind")) {
      const auto text = k->value<std::string>();
      const auto kind = text ? flow_kind_from_name(*text) : std::nullopt;
      if (!kind)
        throw InputError("scene " + where(path, k->source()) + ": [flow] kind" + (text ? " = \"" + *text + "\"" : std::string()) +
                         " must be one of \"auto\", \"exact\", \"numeric\"");
      s.params.flow.kind = *kind;
    }
    if (const toml::node* r = f->get("rtol")) s.params.flow.rtol = number(*r, path, "[flow] rtol");
  } else if (doc.contains("flow")) {
    throw InputError("scene " + path + ": [flow] must be a table");
  }
  if (auto* o = doc["orbit"].as_table()) {
    check_keys(*o, {"structure", "periods", "guess"}, path, "[orbit]");
    if (o->contains("structure")) {
      auto st = (*o)["structure"].value<std::string>();
      if (!st) throw InputError("scene " + where(path, (*o)["structure"].node()->source()) + ": [orbit] structure must be a string such as \"201\"");
      s.structure = *st;
    }
    if (o->contains("periods")) {
      auto n = (*o)["periods"].value<int64_t>();
      if (!n || *n < 1 || *n > 4096)
        throw InputError("scene " + where(path, (*o)["periods"].node()->source()) + ": [orbit] periods" +
                         (n ? " = " + std::to_string(*n) : std::string()) + " must be a whole number from 1 to 4096");
      s.periods = static_cast<int>(*n);
    }
    if (auto* g = (*o)["guess"].as_array()) {
      std::vector<double> v;
      for (const auto& e : *g) v.push_back(number(e, path, "[orbit] guess"));
      if (v.size() != 2)
        throw InputError("scene " + where(path, g->source()) + ": [orbit] guess has " + std::to_string(v.size()) +
                         " values; it must be [x, phase]");
      s.guess = v;
    }
  }
  if (auto* i = doc["initial"].as_table()) {
    check_keys(*i, {"x0", "y0", "phase0"}, path, "[initial]");
    if (i->contains("x0")) s.x0 = number(*i->get("x0"), path, "x0");
    if (i->contains("y0")) s.y0 = number(*i->get("y0"), path, "y0");
    if (i->contains("phase0")) s.phase0 = number(*i->get("phase0"), path, "phase0");
  }
  return s;
}

void SceneOptions::add_to(CLI::App& app, bool with_omega) {
  app.add_option("--scene", scene_path_, "scene file (TOML); default: the paper's scene")->check(CLI::ExistingFile);
  app.add_flag("--json", json_, "write one JSON document on stdout instead of text");
  for (Param p : all_param_names()) {
    if (p == Param::omega && !with_omega) continue;
    const std::string name(param_name(p));
    std::string help = "override " + name;
    if (p == Param::b) help = "symmetric friction: b1 = b, b2 = -b";
    if (p == Param::s) help = "symmetric static limit: s1 = s, s2 = -s";
    if (p == Param::cubic) help = "cubic stiffness of both domains: cubic1 = cubic2 = cubic";
    options_[p] = app.add_option("--" + name, values_[p], help);
  }
  app.add_option("--friction", friction_, "slip law: coulomb, exponential or rational (MODELS.md)")
      ->check(CLI::IsMember({"coulomb", "exponential", "rational"}));
  app.add_option("--flow", flow_, "flows: auto (exact wherever a domain is linear), exact or numeric")
      ->check(CLI::IsMember({"auto", "exact", "numeric"}));
  rtol_option_ = app.add_option("--rtol", rtol_, "relative tolerance of numeric flows, in (1e-14, 1e-2) (default 1e-10)");
}

Scene SceneOptions::resolve() const {
  Scene s = scene_path_.empty() ? Scene{} : load_scene(scene_path_);
  if (!friction_.empty()) s.params.friction = *slip_law_from_name(friction_);
  if (!flow_.empty()) s.params.flow.kind = *flow_kind_from_name(flow_);
  if (static_cast<CLI::Option*>(rtol_option_)->count() > 0) s.params.flow.rtol = rtol_;
  for (const auto& [p, opt] : options_)
    if (static_cast<CLI::Option*>(opt)->count() > 0) s.params.set(p, values_.at(p));
  s.params.validate();
  return s;
}

}  // namespace stickslip::cli
