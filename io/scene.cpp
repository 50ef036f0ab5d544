#include "stickslip/scene.hpp"

#include <cerrno>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <toml++/toml.h>

#include "stickslip/atlas.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/error.hpp"
#include "system_scene.hpp"
#include "toml_text.hpp"

namespace stickslip {

namespace {

using scene_detail::shown;

// What a key holds, and how that is said in a message.
enum class Kind { number, whole, text, pair, range, table };

std::string expected(Kind k) {
  switch (k) {
    case Kind::number: return "a number";
    case Kind::whole: return "a whole number";
    case Kind::text: return "a string in quotes";
    case Kind::pair: return "an array [x, phase] of two numbers";
    case Kind::range: return "an array [low, high] of two numbers";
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
    case Kind::range:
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


// The value of a text key that must be one of `allowed`.
std::string one_of(const toml::node& n, const std::string& at, const std::string& key, const std::vector<std::string>& allowed) {
  const std::string text = *n.value<std::string>();
  std::string list;
  for (const std::string& a : allowed) {
    if (a == text) return text;
    list += (list.empty() ? "\"" : ", \"") + a + "\"";
  }
  throw InputError("scene " + at + ": " + key + " = \"" + text + "\" must be one of " + list);
}

Param param_value(const toml::node& n, const std::string& at, const std::string& key) {
  const std::string text = *n.value<std::string>();
  const auto p = param_from_name(text);
  if (!p) throw InputError("scene " + at + ": " + key + " = \"" + text + "\" is not a parameter; allowed: " + param_names());
  return *p;
}

// A whole number in [lo, hi] (the options' is_valid checks the range that makes sense).
int whole_in(const toml::node& n, const std::string& at, const std::string& key, int64_t lo, int64_t hi) {
  const int64_t v = *n.value<int64_t>();
  if (v < lo || v > hi)
    throw InputError("scene " + at + ": " + key + " = " + std::to_string(v) + " must be a whole number " +
                     (hi == INT32_MAX ? ">= " + std::to_string(lo) : "from " + std::to_string(lo) + " to " + std::to_string(hi)));
  return static_cast<int>(v);
}

double finite(const toml::node& n, const std::string& at, const std::string& key) {
  const double v = number(n);
  if (!std::isfinite(v)) throw InputError("scene " + at + ": " + key + " = " + shown(n) + " must be finite");
  return v;
}

// A value the options accept (`o` holds it, and valid defaults elsewhere), checked here so that
// the message names the file and line.
template <class Options>
void accepted(const Options& o, const std::string& at, const std::string& key) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError("scene " + at + ": " + key + ": " + why);
}

double event_tolerance(const toml::node& n, const std::string& at, const std::string& key) {
  ContinuationOptions o;
  o.tolerance = number(n);
  accepted(o, at, key);
  return o.tolerance;
}

// RegionsOptions with one setting changed, in a window that is valid.
template <class Set>
void regions_accept(const std::string& at, const std::string& key, Set set) {
  RegionsOptions o;
  o.window = Window{Param::omega, Param::A0, 0.0, 1.0, 0.0, 1.0};
  set(o);
  accepted(o, at, key);
}

std::array<double, 2> range_value(const toml::node& n, const std::string& at, const std::string& key) {
  const toml::array& a = *n.as_array();
  const std::array<double, 2> r{finite(a[0], at, key), finite(a[1], at, key)};
  if (!(r[0] < r[1])) throw InputError("scene " + at + ": " + key + " = " + shown(n) + " must be [low, high] with low < high");
  return r;
}

Section continue_section() {
  auto c = [](Scene& s) -> ContinueSettings& { return s.continuation ? *s.continuation : s.continuation.emplace(); };
  return {"continue",
          {{"param", Kind::text, [c](Scene& s, const toml::node& n, const std::string& at) { c(s).param = param_value(n, at, "[continue] param"); }},
           {"to", Kind::number, [c](Scene& s, const toml::node& n, const std::string& at) { c(s).to = finite(n, at, "[continue] to"); }},
           {"direction", Kind::text,
            [c](Scene& s, const toml::node& n, const std::string& at) {
              const std::string d = one_of(n, at, "[continue] direction", {"up", "down", "both"});
              c(s).direction = d == "up" ? Direction::up : d == "down" ? Direction::down : Direction::both;
            }},
           {"tol", Kind::number, [c](Scene& s, const toml::node& n, const std::string& at) { c(s).tol = event_tolerance(n, at, "[continue] tol"); }},
           {"solver", Kind::text, [c](Scene& s, const toml::node& n, const std::string& at) {
              c(s).solver = one_of(n, at, "[continue] solver", {"newton", "ceres"}) == "ceres" ? SolverKind::ceres : SolverKind::newton;
            }}}};
}

Section atlas_section() {
  auto a = [](Scene& s) -> AtlasSettings& { return s.atlas ? *s.atlas : s.atlas.emplace(); };
  return {"atlas",
          {{"param", Kind::text, [a](Scene& s, const toml::node& n, const std::string& at) { a(s).param = param_value(n, at, "[atlas] param"); }},
           {"from", Kind::number, [a](Scene& s, const toml::node& n, const std::string& at) { a(s).from = finite(n, at, "[atlas] from"); }},
           {"to", Kind::number, [a](Scene& s, const toml::node& n, const std::string& at) { a(s).to = finite(n, at, "[atlas] to"); }},
           {"structure", Kind::text, [a](Scene& s, const toml::node& n, const std::string&) { a(s).structure = *n.value<std::string>(); }},
           {"max_word", Kind::whole, [a](Scene& s, const toml::node& n, const std::string& at) {
             AtlasOptions o;
             o.max_word = static_cast<std::size_t>(whole_in(n, at, "[atlas] max_word", 0, INT32_MAX));
             accepted(o, at, "[atlas] max_word = " + shown(n));
             a(s).max_word = static_cast<int>(o.max_word);
           }},
           {"tol", Kind::number, [a](Scene& s, const toml::node& n, const std::string& at) { a(s).tol = event_tolerance(n, at, "[atlas] tol"); }}}};
}

Section regions_section() {
  auto r = [](Scene& s) -> RegionsSettings& { return s.regions ? *s.regions : s.regions.emplace(); };
  return {"regions",
          {{"x", Kind::text, [r](Scene& s, const toml::node& n, const std::string& at) { r(s).x = param_value(n, at, "[regions] x"); }},
           {"y", Kind::text, [r](Scene& s, const toml::node& n, const std::string& at) { r(s).y = param_value(n, at, "[regions] y"); }},
           {"xrange", Kind::range, [r](Scene& s, const toml::node& n, const std::string& at) { r(s).xrange = range_value(n, at, "[regions] xrange"); }},
           {"yrange", Kind::range, [r](Scene& s, const toml::node& n, const std::string& at) { r(s).yrange = range_value(n, at, "[regions] yrange"); }},
           {"lines", Kind::whole, [r](Scene& s, const toml::node& n, const std::string& at) {
             r(s).lines = whole_in(n, at, "[regions] lines", 0, INT32_MAX);
             regions_accept(at, "[regions] lines = " + shown(n), [&](RegionsOptions& o) { o.lines = *r(s).lines; });
           }},
           {"columns", Kind::whole, [r](Scene& s, const toml::node& n, const std::string& at) {
             r(s).columns = whole_in(n, at, "[regions] columns", 0, INT32_MAX);
             regions_accept(at, "[regions] columns = " + shown(n), [&](RegionsOptions& o) { o.columns = *r(s).columns; });
           }},
           {"check", Kind::whole, [r](Scene& s, const toml::node& n, const std::string& at) {
             r(s).check = whole_in(n, at, "[regions] check", 0, INT32_MAX);
             regions_accept(at, "[regions] check = " + shown(n), [&](RegionsOptions& o) { o.check_points = *r(s).check; });
           }},
           {"seed", Kind::whole, [r](Scene& s, const toml::node& n, const std::string& at) {
              r(s).seed = static_cast<unsigned>(whole_in(n, at, "[regions] seed", 0, INT32_MAX));
            }}}};
}

const std::vector<Section>& sections() {
  static const std::vector<Section> table = [] {
    Section params{"parameters", {}};
    for (Param q : all_param_names())
      params.keys.push_back({std::string(param_name(q)), Kind::number,
                             [q](Scene& s, const toml::node& n, const std::string& at) {
                               s.params.set(q, number(n));
                               s.given_at.emplace_back(q, at);
                             }});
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
    const Section cont = continue_section(), atlas = atlas_section(), regions = regions_section();
    for (const Section* sub : std::initializer_list<const Section*>{&params, &flow, &orbit, &initial, &cont, &atlas, &regions})
      top.keys.push_back({sub->name, Kind::table, nullptr});
    return std::vector<Section>{top, params, flow, orbit, initial, cont, atlas, regions};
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
      // The start of a branch is the scene's own value of the parameter (one place for it).
      const std::string hint = sec.name == "continue" && key == "from" ? " (the start is the continued parameter's value in [parameters])" : "";
      throw InputError("scene " + where(path, v) + ": unknown key '" + key + "' in " + label + "; allowed: " + list + hint);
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
  if (!std::filesystem::exists(path)) throw InputError("scene " + path + ": no such file");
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

const char* direction_word(Direction d) { return d == Direction::up ? "up" : d == Direction::down ? "down" : "both"; }

// The [continue], [atlas] and [regions] tables, each key only where it is set.
void insert_settings(toml::table& doc, const Scene& scene) {
  auto put = [](toml::table& t, const char* key, const auto& v) {
    if (v) t.insert(key, *v);
  };
  auto param = [](toml::table& t, const char* key, const std::optional<Param>& p) {
    if (p) t.insert(key, std::string(param_name(*p)));
  };
  auto range = [](toml::table& t, const char* key, const std::optional<std::array<double, 2>>& r) {
    if (r) t.insert(key, toml::array{(*r)[0], (*r)[1]});
  };
  if (const auto& c = scene.continuation) {
    toml::table t;
    param(t, "param", c->param);
    put(t, "to", c->to);
    if (c->direction) t.insert("direction", std::string(direction_word(*c->direction)));
    put(t, "tol", c->tol);
    if (c->solver) t.insert("solver", std::string(*c->solver == SolverKind::ceres ? "ceres" : "newton"));
    doc.insert("continue", std::move(t));
  }
  if (const auto& a = scene.atlas) {
    toml::table t;
    param(t, "param", a->param);
    put(t, "from", a->from);
    put(t, "to", a->to);
    put(t, "structure", a->structure);
    put(t, "max_word", a->max_word);
    put(t, "tol", a->tol);
    doc.insert("atlas", std::move(t));
  }
  if (const auto& r = scene.regions) {
    toml::table t;
    param(t, "x", r->x);
    param(t, "y", r->y);
    range(t, "xrange", r->xrange);
    range(t, "yrange", r->yrange);
    put(t, "lines", r->lines);
    put(t, "columns", r->columns);
    put(t, "check", r->check);
    if (r->seed) t.insert("seed", static_cast<int64_t>(*r->seed));
    doc.insert("regions", std::move(t));
  }
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& path) {
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "scene " << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw InputError(os.str());
  }
  Scene s;
  if (scene_detail::has_several(doc)) scene_detail::read_several(doc, path, s);
  else read_section(doc, section(""), s, path);
  return s;
}

Scene read_scene(const std::string& path) { return parse_scene(read_text(path), path); }

std::string scene_toml(const Scene& scene) {
  toml::table doc;
  if (!scene.name.empty()) doc.insert("name", scene.name);
  if (scene.several) {
    scene_detail::insert_several(doc, *scene.several);
    std::ostringstream os;
    os << doc << '\n';
    return os.str();
  }
  toml::table params;
  const Parameters& p = scene.params;
  for (Param q : all_params()) {
    // An unset static limit follows b; writing it would pin it.
    if ((q == Param::s1 && !p.domain[0].s) || (q == Param::s2 && !p.domain[1].s)) continue;
    params.insert(std::string(param_name(q)), p.get(q));
  }
  params.insert("friction", std::string(slip_law_name(p.friction)));
  doc.insert("parameters", std::move(params));
  doc.insert("flow", toml::table{{"kind", std::string(flow_kind_name(p.flow.kind))}, {"rtol", p.flow.rtol}});
  toml::table orbit;
  if (scene.structure) orbit.insert("structure", *scene.structure);
  orbit.insert("periods", scene.periods);
  if (scene.guess) {
    toml::array g;
    for (double v : *scene.guess) g.push_back(v);
    orbit.insert("guess", std::move(g));
  }
  doc.insert("orbit", std::move(orbit));
  toml::table initial;
  if (scene.x0) initial.insert("x0", *scene.x0);
  if (scene.y0) initial.insert("y0", *scene.y0);
  if (scene.phase0) initial.insert("phase0", *scene.phase0);
  if (!initial.empty()) doc.insert("initial", std::move(initial));
  insert_settings(doc, scene);
  std::ostringstream os;
  os << doc << '\n';
  return os.str();
}

void write_scene(std::ostream& os, const Scene& scene) { os << scene_toml(scene); }

void write_scene(const std::string& path, const Scene& scene) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out << scene_toml(scene);
  if (out) out.close();
  if (!out) throw InputError("cannot write " + path + ": " + (errno ? std::strerror(errno) : "write error"));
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

}  // namespace stickslip
