#include "scene.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <toml++/toml.h>

#include "numbers.hpp"
#include "output.hpp"
#include "stickslip/error.hpp"

namespace stickslip::cli {

namespace {

// What a key holds, and how that is said in a message.
enum class Kind { number, whole, text, pair, table };

std::string expected(Kind k) {
  switch (k) {
    case Kind::number: return "a number";
    case Kind::whole: return "a whole number";
    case Kind::text: return "a string in quotes";
    case Kind::pair: return "an array [x, phase] of two numbers";
    case Kind::table: return "a table";
  }
  return "?";
}

bool holds(const toml::node& n, Kind k) {
  switch (k) {
    case Kind::number: return n.is_number();
    case Kind::whole: return n.is_integer();
    case Kind::text: return n.is_string();
    case Kind::table: return n.is_table();
    case Kind::pair: {
      const toml::array* a = n.as_array();
      return a && a->size() == 2 && (*a)[0].is_number() && (*a)[1].is_number();
    }
  }
  return false;
}

double number(const toml::node& n) { return *n.value<double>(); }

// One key of a section: its kind and what reading it does.
struct Key {
  std::string name;
  Kind kind;
  std::function<void(Scene&, const toml::node&, const std::string& where)> read;
};

struct Section {
  std::string name;  // "" for the top level
  std::vector<Key> keys;
};

std::string where(const std::string& path, const toml::node& n) {
  return path + ":" + std::to_string(n.source().begin.line);
}

std::string shown(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  std::string s = os.str();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

const std::vector<Section>& sections() {
  static const std::vector<Section> table = [] {
    Section params{"parameters", {}};
    for (Param q : all_param_names())
      params.keys.push_back({std::string(param_name(q)), Kind::number,
                             [q](Scene& s, const toml::node& n, const std::string&) { s.params.set(q, number(n)); }});
    params.keys.push_back({"friction", Kind::text, [](Scene& s, const toml::node& n, const std::string& at) {
                             const std::string text = *n.value<std::string>();
                             const auto law = slip_law_from_name(text);
                             if (!law)
                               throw InputError("scene " + at + ": [parameters] friction = \"" + text +
                                                "\" must be one of \"coulomb\", \"exponential\", \"rational\"");
                             s.params.friction = *law;
                           }});
    Section flow{"flow",
                 {{"kind", Kind::text,
                   [](Scene& s, const toml::node& n, const std::string& at) {
                     const std::string text = *n.value<std::string>();
                     const auto kind = flow_kind_from_name(text);
                     if (!kind)
                       throw InputError("scene " + at + ": [flow] kind = \"" + text + "\" must be one of \"auto\", \"exact\", \"numeric\"");
                     s.params.flow.kind = *kind;
                   }},
                  {"rtol", Kind::number, [](Scene& s, const toml::node& n, const std::string&) { s.params.flow.rtol = number(n); }}}};
    Section orbit{"orbit",
                  {{"structure", Kind::text, [](Scene& s, const toml::node& n, const std::string&) { s.structure = *n.value<std::string>(); }},
                   {"periods", Kind::whole,
                    [](Scene& s, const toml::node& n, const std::string& at) {
                      const int64_t v = *n.value<int64_t>();
                      if (v < 1 || v > 4096)
                        throw InputError("scene " + at + ": [orbit] periods = " + std::to_string(v) + " must be a whole number from 1 to 4096");
                      s.periods = static_cast<int>(v);
                    }},
                   {"guess", Kind::pair, [](Scene& s, const toml::node& n, const std::string&) {
                      const toml::array& a = *n.as_array();
                      s.guess = std::vector<double>{number(a[0]), number(a[1])};
                    }}}};
    Section initial{"initial",
                    {{"x0", Kind::number, [](Scene& s, const toml::node& n, const std::string&) { s.x0 = number(n); }},
                     {"y0", Kind::number, [](Scene& s, const toml::node& n, const std::string&) { s.y0 = number(n); }},
                     {"phase0", Kind::number, [](Scene& s, const toml::node& n, const std::string&) { s.phase0 = number(n); }}}};
    Section top{"", {{"name", Kind::text, [](Scene& s, const toml::node& n, const std::string&) { s.name = *n.value<std::string>(); }}}};
    for (const Section* sub : {&params, &flow, &orbit, &initial}) top.keys.push_back({sub->name, Kind::table, nullptr});
    return std::vector<Section>{top, params, flow, orbit, initial};
  }();
  return table;
}

const Section& section(const std::string& name) {
  for (const Section& s : sections())
    if (s.name == name) return s;
  throw std::logic_error("no scene section " + name);
}

void read_section(const toml::table& t, const Section& sec, Scene& scene, const std::string& path) {
  const std::string label = sec.name.empty() ? "the scene" : "[" + sec.name + "]";
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    const Key* spec = nullptr;
    for (const Key& c : sec.keys)
      if (c.name == key) spec = &c;
    if (!spec) {
      std::string list;
      for (const Key& c : sec.keys) list += (list.empty() ? "" : ", ") + c.name;
      throw InputError("scene " + where(path, v) + ": unknown key '" + key + "' in " + label + "; allowed: " + list);
    }
    const std::string name = sec.name.empty() ? key : label + " " + key;
    if (!holds(v, spec->kind)) {
      if (spec->kind == Kind::table) throw InputError("scene " + where(path, v) + ": [" + key + "] must be a table, not " + key + " = " + shown(v));
      throw InputError("scene " + where(path, v) + ": " + name + " = " + shown(v) + " must be " + expected(spec->kind));
    }
    if (spec->kind == Kind::table) read_section(*v.as_table(), section(key), scene, path);
    else spec->read(scene, v, where(path, v));
  }
  if (sec.name != "parameters") return;
  for (const DerivedParam& d : derived_params()) {
    const std::string name(param_name(d.both)), one(param_name(d.first)), two(param_name(d.second));
    if (t.contains(name) && (t.contains(one) || t.contains(two)))
      throw InputError("scene " + where(path, *t.get(name)) + ": [parameters] " + name + " sets " + d.rule + "; it cannot be given with " +
                       (t.contains(one) ? one : two) + " (give " + one + " and " + two + ", or " + name + ")");
  }
}

std::string read_text(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError("scene " + path + ": is a directory, not a TOML file");
  // A FIFO or a device would block the read, or never end it.
  if (!std::filesystem::is_regular_file(path)) throw InputError("scene " + path + ": is not a regular file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  if (in) ss << in.rdbuf();
  if (!in || in.bad()) throw InputError("scene " + path + ": cannot be read: " + (errno ? std::strerror(errno) : "read error"));
  return ss.str();
}

}  // namespace

Scene load_scene(const std::string& path) {
  const std::string text = read_text(path);
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "scene " << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw InputError(os.str());
  }
  Scene s;
  read_section(doc, section(""), s, path);
  return s;
}

const std::vector<DerivedParam>& derived_params() {
  static const std::vector<DerivedParam> all{{Param::b, Param::b1, Param::b2, "b1 = b and b2 = -b"},
                                             {Param::s, Param::s1, Param::s2, "s1 = s and s2 = -s"},
                                             {Param::cubic, Param::cubic1, Param::cubic2, "cubic1 = cubic2 = cubic"}};
  return all;
}

bool overlaps(Param a, Param b) {
  if (a == b) return true;
  for (const DerivedParam& d : derived_params()) {
    auto part = [&](Param p) { return p == d.both || p == d.first || p == d.second; };
    if ((a == d.both || b == d.both) && part(a) && part(b)) return true;
  }
  return false;
}

void SceneOptions::add_to(CLI::App& app, bool with_omega) {
  app.add_option("--scene", scene_path_, "scene file (TOML); default: the paper's scene")->check(CLI::ExistingFile);
  app.add_flag("--json", json_, "write one JSON document on stdout instead of text");
  for (Param p : all_params()) {
    if (p == Param::omega && !with_omega) continue;
    const std::string name(param_name(p));
    options_[p] = add_number(app, "--" + name, values_[p], "override " + name);
  }
  for (const DerivedParam& d : derived_params())
    options_[d.both] = add_number(app, "--" + std::string(param_name(d.both)), values_[d.both], "sets " + d.rule);
  app.add_option("--friction", friction_, "slip law: coulomb, exponential or rational (MODELS.md)")
      ->check(CLI::IsMember({"coulomb", "exponential", "rational"}));
  app.add_option("--flow", flow_, "flows: auto (exact wherever a domain is linear), exact or numeric")
      ->check(CLI::IsMember({"auto", "exact", "numeric"}));
  rtol_option_ = add_number(app, "--rtol", rtol_, "relative tolerance of numeric flows, in (1e-14, 1e-2) (default 1e-10)");
}

Scene SceneOptions::resolve(const std::string& command, const std::vector<OwnedParam>& owned) const {
  auto given = [&](Param p) { return options_.count(p) && options_.at(p)->count() > 0; };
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
  Scene s = scene_path_.empty() ? Scene{} : load_scene(scene_path_);
  // The derived ones first, so that they cannot undo a part (they are refused together anyway).
  for (const DerivedParam& d : derived_params())
    if (given(d.both)) s.params.set(d.both, values_.at(d.both));
  for (const auto& [p, opt] : options_)
    if (p != Param::b && p != Param::s && p != Param::cubic && given(p)) s.params.set(p, values_.at(p));
  if (!friction_.empty()) s.params.friction = *slip_law_from_name(friction_);
  if (!flow_.empty()) s.params.flow.kind = *flow_kind_from_name(flow_);
  if (rtol_option_->count() > 0) s.params.flow.rtol = rtol_;
  s.params.validate();
  return s;
}

}  // namespace stickslip::cli
