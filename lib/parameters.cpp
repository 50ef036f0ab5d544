#include "stickslip/parameters.hpp"

#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"

namespace stickslip {

namespace {
constexpr std::array<std::pair<Param, std::string_view>, 18> kNames{{{Param::V, "V"},
                                                                      {Param::A0, "A0"},
                                                                      {Param::omega, "omega"},
                                                                      {Param::d1, "d1"},
                                                                      {Param::d2, "d2"},
                                                                      {Param::b1, "b1"},
                                                                      {Param::b2, "b2"},
                                                                      {Param::c1, "c1"},
                                                                      {Param::c2, "c2"},
                                                                      {Param::s1, "s1"},
                                                                      {Param::s2, "s2"},
                                                                      {Param::vs, "vs"},
                                                                      {Param::delta, "delta"},
                                                                      {Param::cubic1, "cubic1"},
                                                                      {Param::cubic2, "cubic2"},
                                                                      {Param::b, "b"},
                                                                      {Param::s, "s"},
                                                                      {Param::cubic, "cubic"}}};

constexpr std::array<std::pair<SlipLaw, std::string_view>, 3> kLaws{
    {{SlipLaw::coulomb, "coulomb"}, {SlipLaw::exponential, "exponential"}, {SlipLaw::rational, "rational"}}};

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
}  // namespace

std::string_view slip_law_name(SlipLaw law) {
  for (const auto& [l, n] : kLaws)
    if (l == law) return n;
  return "?";
}

std::optional<SlipLaw> slip_law_from_name(std::string_view name) {
  for (const auto& [l, n] : kLaws)
    if (n == name) return l;
  return std::nullopt;
}

std::string_view param_name(Param p) {
  for (const auto& [q, n] : kNames)
    if (q == p) return n;
  return "?";
}

std::optional<Param> param_from_name(std::string_view name) {
  if (name == "Omega" || name == "W") return Param::omega;
  if (name == "A") return Param::A0;
  for (const auto& [q, n] : kNames)
    if (n == name) return q;
  return std::nullopt;
}

std::string param_names() {
  std::string s;
  for (const auto& [q, n] : kNames) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

std::vector<Param> all_params() {
  std::vector<Param> v;
  for (std::size_t i = 0; i < kPrimaryParams; ++i) v.push_back(static_cast<Param>(i));
  return v;
}

std::vector<Param> all_param_names() {
  std::vector<Param> v;
  for (const auto& [q, n] : kNames) v.push_back(q);
  return v;
}

Parameters Parameters::paper() { return Parameters{}; }

double Parameters::get(Param p) const {
  switch (p) {
    case Param::V: return V;
    case Param::A0: return A0;
    case Param::omega: return omega;
    case Param::d1: return domain[0].d;
    case Param::d2: return domain[1].d;
    case Param::b1: return domain[0].b;
    case Param::b2: return domain[1].b;
    case Param::c1: return domain[0].c;
    case Param::c2: return domain[1].c;
    case Param::s1: return domain[0].static_limit();
    case Param::s2: return domain[1].static_limit();
    case Param::vs: return vs;
    case Param::delta: return delta;
    case Param::cubic1: return domain[0].cubic;
    case Param::cubic2: return domain[1].cubic;
    case Param::b: return domain[0].b;
    case Param::s: return domain[0].static_limit();
    case Param::cubic: return domain[0].cubic;
  }
  return 0.0;
}

void Parameters::set(Param p, double value) {
  switch (p) {
    case Param::V: V = value; break;
    case Param::A0: A0 = value; break;
    case Param::omega: omega = value; break;
    case Param::d1: domain[0].d = value; break;
    case Param::d2: domain[1].d = value; break;
    case Param::b1: domain[0].b = value; break;
    case Param::b2: domain[1].b = value; break;
    case Param::c1: domain[0].c = value; break;
    case Param::c2: domain[1].c = value; break;
    case Param::s1: domain[0].s = value; break;
    case Param::s2: domain[1].s = value; break;
    case Param::vs: vs = value; break;
    case Param::delta: delta = value; break;
    case Param::cubic1: domain[0].cubic = value; break;
    case Param::cubic2: domain[1].cubic = value; break;
    case Param::b:
      domain[0].b = value;
      domain[1].b = -value;
      break;
    case Param::s:
      domain[0].s = value;
      domain[1].s = -value;
      break;
    case Param::cubic:
      domain[0].cubic = value;
      domain[1].cubic = value;
      break;
  }
}

ParamDirection Parameters::direction(Param p) const {
  ParamDirection dir;
  auto add = [&](Param q, double w) {
    dir.slots[dir.count] = slot(q);
    dir.weights[dir.count] = w;
    ++dir.count;
  };
  // A static limit that is not set follows its kinetic value.
  auto kinetic = [&](int alpha, double w) {
    add(alpha == 1 ? Param::b1 : Param::b2, w);
    if (!domain[alpha - 1].s) add(alpha == 1 ? Param::s1 : Param::s2, w);
  };
  switch (p) {
    case Param::b1: kinetic(1, 1.0); break;
    case Param::b2: kinetic(2, 1.0); break;
    case Param::b:
      kinetic(1, 1.0);
      kinetic(2, -1.0);
      break;
    case Param::s:
      add(Param::s1, 1.0);
      add(Param::s2, -1.0);
      break;
    case Param::cubic:
      add(Param::cubic1, 1.0);
      add(Param::cubic2, 1.0);
      break;
    default: add(p, 1.0);
  }
  return dir;
}

// Read from the fields directly rather than slot by slot through get(): these two are asked for
// at every evaluation of a flight or a boundary force (6.7 M instructions of the P21 branch).
ParamArray<double> Parameters::values() const {
  ParamArray<double> v;
  v[slot(Param::V)] = V;
  v[slot(Param::A0)] = A0;
  v[slot(Param::omega)] = omega;
  for (int alpha = 1; alpha <= 2; ++alpha) {
    const DomainCoefficients& k = domain[alpha - 1];
    v[domain_slot(Param::d1, alpha)] = k.d;
    v[domain_slot(Param::b1, alpha)] = k.b;
    v[domain_slot(Param::c1, alpha)] = k.c;
    v[domain_slot(Param::s1, alpha)] = k.static_limit();
    v[domain_slot(Param::cubic1, alpha)] = k.cubic;
  }
  v[slot(Param::vs)] = vs;
  v[slot(Param::delta)] = delta;
  return v;
}

DomainModel<double> Parameters::domain_model(int alpha) const {
  const DomainCoefficients& k = domain[alpha - 1];
  DomainModel<double> m;
  m.alpha = alpha;
  m.law = friction;
  m.d = k.d;
  m.b = k.b;
  m.c = k.c;
  m.s = k.static_limit();
  m.cubic = k.cubic;
  m.A0 = A0;
  m.omega = omega;
  m.V = V;
  m.vs = vs;
  m.delta = delta;
  return m;
}

double Parameters::fastest_rate() const { return std::max(domain_model(1).rate(), domain_model(2).rate()); }

bool Parameters::numeric(int alpha) const {
  return flow.kind == FlowKind::numeric || (flow.kind == FlowKind::automatic && !domain_model(alpha).linear());
}

bool Parameters::extended() const {
  for (const DomainCoefficients& k : domain)
    if (k.static_limit() != k.b || k.cubic != 0.0) return true;
  return friction != SlipLaw::coulomb;
}

bool Parameters::is_valid(std::string* why) const {
  auto fail = [&](std::string msg) {
    if (why) *why = std::move(msg);
    return false;
  };
  auto named = [&](Param p) { return "parameter " + std::string(param_name(p)) + " = " + number(get(p)); };
  for (Param p : all_params())
    if (!std::isfinite(get(p))) return fail(named(p) + " must be finite");
  if (!(omega > 0.0)) return fail(named(Param::omega) + " must be > 0");
  for (int a = 1; a <= 2; ++a)
    if (!(coefficients(a).c > 0.0)) return fail(named(a == 1 ? Param::c1 : Param::c2) + " must be > 0");
  if (!(domain[0].static_limit() >= domain[0].b))
    return fail(named(Param::s1) + " must be >= b1 = " + number(domain[0].b) + " (static friction is at least kinetic)");
  if (!(domain[1].static_limit() <= domain[1].b))
    return fail(named(Param::s2) + " must be <= b2 = " + number(domain[1].b) + " (static friction is at least kinetic)");
  if (!(vs > 0.0)) return fail(named(Param::vs) + " must be > 0");
  if (!(delta > 0.0)) return fail(named(Param::delta) + " must be > 0");
  const DomainModel<double> m1 = domain_model(1), m2 = domain_model(2);
  const double gap = m1.friction_at_rest() - m2.friction_at_rest() + 2.0 * (m1.d - m2.d) * V;
  std::string flow_why;
  if (!flow.is_valid(&flow_why)) return fail("flow: " + flow_why);
  if (flow.kind == FlowKind::exact)
    for (int a = 1; a <= 2; ++a)
      if (!domain_model(a).linear())
        return fail("flow = exact: domain " + std::to_string(a) + " is not linear (" +
                    (domain_model(a).cubic != 0.0 ? std::string("a cubic spring") : "the " + std::string(slip_law_name(friction)) + " slip law") +
                    "); it has no closed-form flow, use flow auto or numeric");
  if (!(gap > 0.0))
    return fail("parameters give F2 - F1 = b1 - b2 + 2(d1 - d2)V = " + number(gap) +
                " on the boundary y = V (b_alpha at zero slip); it must be > 0, otherwise the boundary can repel, "
                "which the force criteria do not cover");
  return true;
}

void Parameters::validate() const {
  std::string why;
  if (!is_valid(&why)) throw InputError(why);
}

double Parameters::boundary_gap(double x) const {
  return domain_model(2).boundary_force(x, 0.0) - domain_model(1).boundary_force(x, 0.0);
}

LinearOscillator<double> Parameters::oscillator(int alpha) const {
  const DomainCoefficients& k = coefficients(alpha);
  return LinearOscillator<double>{k.d, k.b, k.c, A0, omega};
}

std::string Parameters::str() const {
  std::ostringstream os;
  os.precision(12);
  bool first = true;
  for (Param p : {Param::V, Param::A0, Param::omega, Param::d1, Param::d2, Param::b1, Param::b2, Param::c1, Param::c2}) {
    os << (first ? "" : " ") << param_name(p) << '=' << get(p);
    first = false;
  }
  for (int a = 1; a <= 2; ++a)
    if (domain[a - 1].static_limit() != domain[a - 1].b) os << " s" << a << '=' << domain[a - 1].static_limit();
  if (friction != SlipLaw::coulomb) {
    os << " friction=" << slip_law_name(friction) << " vs=" << vs;
    if (friction == SlipLaw::exponential) os << " delta=" << delta;
  }
  for (int a = 1; a <= 2; ++a)
    if (domain[a - 1].cubic != 0.0) os << " cubic" << a << '=' << domain[a - 1].cubic;
  if (numeric(1) || numeric(2)) {
    os << " (flows:";
    for (int a = 1; a <= 2; ++a) os << ' ' << a << '=' << (numeric(a) ? "numeric" : "exact");
    os << ", rtol " << flow.rtol << ')';
  }
  return os.str();
}

}  // namespace stickslip
