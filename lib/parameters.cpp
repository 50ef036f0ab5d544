#include "stickslip/parameters.hpp"

#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"

namespace stickslip {

namespace {
constexpr std::array<std::pair<Param, std::string_view>, 10> kNames{{{Param::V, "V"},
                                                                      {Param::A0, "A0"},
                                                                      {Param::omega, "omega"},
                                                                      {Param::d1, "d1"},
                                                                      {Param::d2, "d2"},
                                                                      {Param::b1, "b1"},
                                                                      {Param::b2, "b2"},
                                                                      {Param::c1, "c1"},
                                                                      {Param::c2, "c2"},
                                                                      {Param::b, "b"}}};

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
}  // namespace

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
  return {Param::V, Param::A0, Param::omega, Param::d1, Param::d2, Param::b1, Param::b2, Param::c1, Param::c2};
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
    case Param::b: return domain[0].b;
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
    case Param::b:
      domain[0].b = value;
      domain[1].b = -value;
      break;
  }
}

bool Parameters::is_valid(std::string* why) const {
  auto fail = [&](std::string msg) {
    if (why) *why = std::move(msg);
    return false;
  };
  for (Param p : all_params()) {
    const double v = get(p);
    if (!std::isfinite(v))
      return fail("parameter " + std::string(param_name(p)) + " = " + number(v) + " must be finite");
  }
  if (!(omega > 0.0)) return fail("parameter omega = " + number(omega) + " must be > 0");
  for (int a = 1; a <= 2; ++a)
    if (!(coefficients(a).c > 0.0))
      return fail("parameter c" + std::to_string(a) + " = " + number(coefficients(a).c) + " must be > 0");
  const double gap = domain[0].b - domain[1].b + 2.0 * (domain[0].d - domain[1].d) * V;
  if (!(gap > 0.0))
    return fail("parameters give F2 - F1 = b1 - b2 + 2(d1 - d2)V = " + number(gap) +
                " on the boundary y = V; it must be > 0, otherwise the boundary can repel, which the "
                "force criteria do not cover");
  return true;
}

void Parameters::validate() const {
  std::string why;
  if (!is_valid(&why)) throw InputError(why);
}

double Parameters::boundary_gap(double x) const {
  return domain[0].b - domain[1].b + 2.0 * (domain[0].d - domain[1].d) * V + (domain[0].c - domain[1].c) * x;
}

LinearOscillator<double> Parameters::oscillator(int alpha) const {
  const DomainCoefficients& k = coefficients(alpha);
  return LinearOscillator<double>{k.d, k.b, k.c, A0, omega};
}

std::string Parameters::str() const {
  std::ostringstream os;
  os.precision(12);
  bool first = true;
  for (Param p : all_params()) {
    os << (first ? "" : " ") << param_name(p) << '=' << get(p);
    first = false;
  }
  return os.str();
}

}  // namespace stickslip
