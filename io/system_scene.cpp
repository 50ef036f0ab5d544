#include "system_scene.hpp"
#include "toml_text.hpp"

#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"

namespace stickslip::scene_detail {

namespace {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

[[noreturn]] void fail(const std::string& path, const toml::node& n, const std::string& what) {
  throw InputError("scene " + path + ":" + std::to_string(line_of(n)) + ": " + what);
}


double finite_number(const std::string& path, const toml::node& n, const std::string& key) {
  if (!n.is_number()) fail(path, n, key + " = " + shown(n) + " must be a number");
  const double v = *n.value<double>();
  if (!std::isfinite(v)) fail(path, n, key + " = " + shown(n) + " must be finite");
  return v;
}

std::vector<double> numbers(const std::string& path, const toml::node& n, const std::string& key, int size) {
  const toml::array* a = n.as_array();
  const std::string want = "a list of " + std::to_string(size) + " numbers";
  if (!a || static_cast<int>(a->size()) != size) fail(path, n, key + " = " + shown(n) + " must be " + want + " (one per DOF)");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (!e.is_number()) fail(path, n, key + " = " + shown(n) + " must be " + want);
    out.push_back(finite_number(path, e, key));
  }
  return out;
}

// A matrix key: a list of n numbers (the diagonal) or a list of n lists of n numbers; n = -1
// takes the size from the value (the mass matrix, which sets it).
Eigen::MatrixXd matrix(const std::string& path, const toml::node& n, const std::string& key, int size) {
  const std::string allowed = "a list of numbers (the diagonal) or a list of lists (the rows)" +
                              (size > 0 ? std::string(", " + std::to_string(size) + " by " + std::to_string(size) + " (the size of mass)") : std::string());
  const toml::array* a = n.as_array();
  if (!a || a->empty()) fail(path, n, key + " = " + shown(n) + " must be " + allowed);
  const int rows = static_cast<int>(a->size());
  if (size > 0 && rows != size) fail(path, n, key + " has " + std::to_string(rows) + " rows, must have " + std::to_string(size) + " (the size of mass)");
  const bool diagonal = (*a)[0].is_number();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, rows);
  for (int i = 0; i < rows; ++i) {
    const toml::node& r = (*a)[static_cast<std::size_t>(i)];
    if (diagonal) {
      if (!r.is_number()) fail(path, n, key + " = " + shown(n) + " must be " + allowed);
      m(i, i) = finite_number(path, r, key);
      continue;
    }
    const toml::array* row = r.as_array();
    if (!row || static_cast<int>(row->size()) != rows)
      fail(path, n, key + " row " + std::to_string(i + 1) + " = " + shown(r) + " must be a list of " + std::to_string(rows) + " numbers");
    for (int j = 0; j < rows; ++j) m(i, j) = finite_number(path, (*row)[static_cast<std::size_t>(j)], key);
  }
  return m;
}

std::string list(const std::vector<std::string>& keys) {
  std::string s;
  for (const std::string& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

void only_keys(const std::string& path, const toml::table& t, const std::string& label, const std::vector<std::string>& keys) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    bool known = false;
    for (const std::string& a : keys) known = known || a == key;
    if (!known) fail(path, v, "unknown key '" + key + "' in " + label + "; allowed: " + list(keys));
  }
}

// A matrix given as `name`, or as `name1` and `name2` (by the domain of contact 1).
std::array<Eigen::MatrixXd, 2> split(const std::string& path, const toml::table& sys, const std::string& name, int n) {
  const toml::node *one = sys.get(name), *a = sys.get(name + "1"), *b = sys.get(name + "2");
  if (one && (a || b)) fail(path, a ? *a : *b, "[system] " + name + " cannot be given with " + (a ? name + "1" : name + "2") + " (give " + name + ", or " + name + "1 and " + name + "2)");
  if ((a != nullptr) != (b != nullptr)) fail(path, a ? *a : *b, "[system] " + std::string(a ? name + "1" : name + "2") + " needs " + (a ? name + "2" : name + "1") + " (or give " + name + " for both domains)");
  if (one) {
    const Eigen::MatrixXd m = matrix(path, *one, "[system] " + name, n);
    return {m, m};
  }
  if (a) return {matrix(path, *a, "[system] " + name + "1", n), matrix(path, *b, "[system] " + name + "2", n)};
  return {Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n)};
}

Contact read_contact(const std::string& path, const toml::table& t, int index, int n, std::vector<int>& held) {
  const std::string label = "[[contact]] " + std::to_string(index + 1);
  only_keys(path, t, label, {"dof", "V", "b", "s", "friction", "vs", "delta"});
  Contact c;
  const toml::node* dof = t.get("dof");
  if (!dof) fail(path, t, label + " needs dof (the 1-based DOF it holds, from 1 to " + std::to_string(n) + ")");
  if (!dof->is_integer() || *dof->value<int64_t>() < 1 || *dof->value<int64_t>() > n)
    fail(path, *dof, label + " dof = " + shown(*dof) + " must be a whole number from 1 to " + std::to_string(n) + " (the DOFs of mass)");
  c.dof = static_cast<int>(*dof->value<int64_t>()) - 1;
  if (held[c.dof] >= 0)
    fail(path, *dof, label + " dof = " + std::to_string(c.dof + 1) + " already has [[contact]] " + std::to_string(held[c.dof] + 1) + " (one contact per DOF)");
  held[c.dof] = index;
  if (const toml::node* v = t.get("V")) c.V = finite_number(path, *v, label + " V");
  const toml::node* b = t.get("b");
  if (!b) fail(path, t, label + " needs b (the kinetic friction level, at least 0)");
  c.b = finite_number(path, *b, label + " b");
  if (c.b < 0.0) fail(path, *b, label + " b = " + shown(*b) + " must be at least 0");
  c.s = c.b;
  if (const toml::node* s = t.get("s")) {
    c.s = finite_number(path, *s, label + " s");
    if (c.s < c.b) fail(path, *s, label + " s = " + shown(*s) + " must be at least b = " + shown(*b));
  }
  if (const toml::node* f = t.get("friction")) {
    const std::string law = f->is_string() ? *f->value<std::string>() : shown(*f);
    if (law == "exponential" || law == "rational")
      fail(path, *f, label + " friction = \"" + law + "\" is not yet for several masses (only \"coulomb\")");
    if (law != "coulomb") fail(path, *f, label + " friction = " + shown(*f) + " must be \"coulomb\" (\"exponential\" and \"rational\" are not yet for several masses)");
  }
  for (const char* key : {"vs", "delta"})
    if (const toml::node* v = t.get(key))
      fail(path, *v, label + " " + key + " belongs to a slip law other than coulomb, which is not yet for several masses");
  return c;
}

}  // namespace

bool has_several(const toml::table& doc) { return doc.contains("system") || doc.contains("contact"); }

void read_several(const toml::table& doc, const std::string& path, Scene& scene) {
  for (const auto& [k, v] : doc) {
    const std::string key(k.str());
    if (key == "parameters")
      fail(path, v, "[parameters] (the one-mass keys) cannot be mixed with [system]; a scene of several masses gives [system] and [[contact]] (docs/several-masses.md)");
    if (key != "name" && key != "system" && key != "contact" && key != "initial")
      fail(path, v, "[" + key + "] is not yet for several masses; allowed with [system]: name, [system], [[contact]], [initial]");
  }
  if (const toml::node* name = doc.get("name")) {
    if (!name->is_string()) fail(path, *name, "name = " + shown(*name) + " must be a string in quotes");
    scene.name = *name->value<std::string>();
  }
  const toml::node* sys_node = doc.get("system");
  if (!sys_node) fail(path, *doc.get("contact"), "[[contact]] needs a [system] table (mass, stiffness, damping, forcing, omega)");
  const toml::table* sys = sys_node->as_table();
  if (!sys) fail(path, *sys_node, "[system] must be a table, not system = " + shown(*sys_node));
  only_keys(path, *sys, "[system]", {"mass", "stiffness", "stiffness1", "stiffness2", "damping", "damping1", "damping2", "forcing", "omega"});
  SystemScene out;
  out.line = line_of(*sys_node);
  LinearSystem& s = out.system;
  const toml::node* mass = sys->get("mass");
  if (!mass) fail(path, *sys_node, "[system] needs mass (a list: the diagonal; a list of lists: the matrix)");
  s.mass = matrix(path, *mass, "[system] mass", -1);
  const int n = s.dofs();
  if ((s.mass - s.mass.transpose()).cwiseAbs().maxCoeff() > 1e-14 * s.mass.cwiseAbs().maxCoeff())
    fail(path, *mass, "[system] mass = " + shown(*mass) + " must be symmetric");
  if (s.mass.llt().info() != Eigen::Success || s.mass.ldlt().vectorD().minCoeff() <= 0.0)
    fail(path, *mass, "[system] mass = " + shown(*mass) + " must be positive definite");
  if (!sys->contains("stiffness") && !sys->contains("stiffness1") && !sys->contains("stiffness2"))
    fail(path, *sys_node, "[system] needs stiffness (or stiffness1 and stiffness2)");
  s.stiffness = split(path, *sys, "stiffness", n);
  s.damping = split(path, *sys, "damping", n);
  s.forcing = Eigen::VectorXd::Zero(n);
  if (const toml::node* f = sys->get("forcing")) {
    const std::vector<double> A = numbers(path, *f, "[system] forcing", n);
    s.forcing = Eigen::Map<const Eigen::VectorXd>(A.data(), n);
  }
  s.omega = 1.0;
  if (const toml::node* w = sys->get("omega")) {
    s.omega = finite_number(path, *w, "[system] omega");
    if (!(s.omega > 0.0)) fail(path, *w, "[system] omega = " + shown(*w) + " must be positive");
  } else if (!s.forcing.isZero()) {
    fail(path, *sys_node, "[system] needs omega (the excitation frequency of forcing)");
  }
  const toml::node* cn = doc.get("contact");
  if (!cn) fail(path, *sys_node, "[system] needs at least one [[contact]] table (dof, V, b, s)");
  const toml::array* cs = cn->as_array();
  if (!cs || !cs->is_array_of_tables()) fail(path, *cn, "contact must be [[contact]] tables (dof, V, b, s), not contact = " + shown(*cn));
  std::vector<int> held(n, -1);
  for (std::size_t i = 0; i < cs->size(); ++i)
    s.contacts.push_back(read_contact(path, *(*cs)[i].as_table(), static_cast<int>(i), n, held));
  if (const toml::node* in = doc.get("initial")) {
    const toml::table* t = in->as_table();
    if (!t) fail(path, *in, "[initial] must be a table");
    only_keys(path, *t, "[initial] (several masses)", {"x0", "v0", "phase0"});
    if (const toml::node* x = t->get("x0")) out.x0 = numbers(path, *x, "[initial] x0", n);
    if (const toml::node* v = t->get("v0")) out.v0 = numbers(path, *v, "[initial] v0", n);
    if (const toml::node* p = t->get("phase0")) out.phase0 = finite_number(path, *p, "[initial] phase0");
  }
  try {
    s.validate();
  } catch (const InputError& e) {
    fail(path, *sys_node, e.what());
  }
  scene.several = std::move(out);
}

void insert_several(toml::table& doc, const SystemScene& sc) {
  const LinearSystem& s = sc.system;
  auto rows = [](const Eigen::MatrixXd& m) {
    toml::array a;
    for (int i = 0; i < m.rows(); ++i) {
      toml::array r;
      for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
      a.push_back(std::move(r));
    }
    return a;
  };
  auto list = [](const auto& v) {
    toml::array a;
    for (int i = 0; i < static_cast<int>(v.size()); ++i) a.push_back(static_cast<double>(v[i]));
    return a;
  };
  toml::table sys;
  sys.insert("mass", rows(s.mass));
  for (const auto& [name, m] : {std::pair<std::string, const std::array<Eigen::MatrixXd, 2>*>{"stiffness", &s.stiffness}, {"damping", &s.damping}}) {
    if ((*m)[0] == (*m)[1]) sys.insert(name, rows((*m)[0]));
    else sys.insert(name + "1", rows((*m)[0])), sys.insert(name + "2", rows((*m)[1]));
  }
  sys.insert("forcing", list(s.forcing));
  sys.insert("omega", s.omega);
  doc.insert("system", std::move(sys));
  toml::array contacts;
  for (const Contact& c : s.contacts)
    contacts.push_back(toml::table{{"dof", c.dof + 1}, {"V", c.V}, {"b", c.b}, {"s", c.s}, {"friction", "coulomb"}});
  doc.insert("contact", std::move(contacts));
  toml::table initial;
  if (sc.x0) initial.insert("x0", list(*sc.x0));
  if (sc.v0) initial.insert("v0", list(*sc.v0));
  if (sc.phase0) initial.insert("phase0", *sc.phase0);
  if (!initial.empty()) doc.insert("initial", std::move(initial));
}

}  // namespace stickslip::scene_detail
