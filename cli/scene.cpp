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
    for (Param q : all_params())
      params.keys.push_back({std::string(param_name(q)), Kind::number,
                             [q](Scene& s, const toml::node& n, const std::string&) { s.params.set(q, number(n)); }});
    params.keys.push_back({"b", Kind::number, [](Scene& s, const toml::node& n, const std::string&) { s.params.set(Param::b, number(n)); }});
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
    for (const Section* sub : {&params, &orbit, &initial}) top.keys.push_back({sub->name, Kind::table, nullptr});
    return std::vector<Section>{top, params, orbit, initial};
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
  if (sec.name == "parameters" && t.contains("b") && (t.contains("b1") || t.contains("b2")))
    throw InputError("scene " + where(path, *t.get("b")) + ": [parameters] b sets b1 = b and b2 = -b; it cannot be given with " +
                     (t.contains("b1") ? "b1" : "b2") + " (give b1 and b2, or b)");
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

bool overlaps(Param a, Param b) {
  auto part_of_b = [](Param p) { return p == Param::b || p == Param::b1 || p == Param::b2; };
  return a == b || ((a == Param::b || b == Param::b) && part_of_b(a) && part_of_b(b));
}

void SceneOptions::add_to(CLI::App& app, bool with_omega) {
  app.add_option("--scene", scene_path_, "scene file (TOML); default: the paper's scene")->check(CLI::ExistingFile);
  app.add_flag("--json", json_, "write one JSON document on stdout instead of text");
  for (Param p : all_params()) {
    if (p == Param::omega && !with_omega) continue;
    const std::string name(param_name(p));
    options_[p] = add_number(app, "--" + name, values_[p], "override " + name);
  }
  options_[Param::b] = add_number(app, "--b", values_[Param::b], "symmetric friction: b1 = b, b2 = -b");
}

Scene SceneOptions::resolve(const std::string& command, const std::vector<OwnedParam>& owned) const {
  auto given = [&](Param p) { return options_.count(p) && options_.at(p)->count() > 0; };
  auto flag = [&](Param p) { return "--" + std::string(param_name(p)) + " " + num(values_.at(p), 17); };
  for (Param part : {Param::b1, Param::b2})
    if (given(Param::b) && given(part))
      throw InputError(command + ": " + flag(Param::b) + " sets b1 = b and b2 = -b; it cannot be combined with " + flag(part) +
                       " (give --b1 and --b2, or --b)");
  for (const OwnedParam& o : owned)
    for (const auto& [p, opt] : options_)
      if (given(p) && overlaps(p, o.param))
        throw InputError(command + ": " + flag(p) + " conflicts with " + o.by + ", which sets " + std::string(param_name(o.param)) +
                         " itself (leave out " + "--" + std::string(param_name(p)) + ")");
  Scene s = scene_path_.empty() ? Scene{} : load_scene(scene_path_);
  // --b first, so that it cannot undo a --b1 or --b2 (they are refused together anyway).
  if (given(Param::b)) s.params.set(Param::b, values_.at(Param::b));
  for (const auto& [p, opt] : options_)
    if (p != Param::b && given(p)) s.params.set(p, values_.at(p));
  s.params.validate();
  return s;
}

}  // namespace stickslip::cli
