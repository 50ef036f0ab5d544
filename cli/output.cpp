#include "output.hpp"

#include "stickslip/error.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace stickslip::cli {

double reduced_phase(double phase) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double r = std::fmod(phase, two_pi);
  if (r < 0.0) r += two_pi;
  if (r >= two_pi) r -= two_pi;
  return r;
}

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals, int width) {
  char buf[64];
  // A value that rounds to zero prints as 0, not -0 (a force zero up to rounding at a stick's end).
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, v);
  return buf;
}

nlohmann::json to_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (Param q : all_params()) j[std::string(param_name(q))] = p.get(q);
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

nlohmann::json to_json(const SwitchingPoint& q, bool with_duration) {
  nlohmann::json j = {{"map", q.map}, {"x", q.x}, {"phase", reduced_phase(q.phase)}, {"F1", q.F1}, {"F2", q.F2}};
  if (with_duration) j["duration"] = q.duration;
  return j;
}

std::string map_name(int map) { return "P" + std::to_string(map); }

Param parameter_option(const std::string& command, const std::string& flag, const std::string& name) {
  const auto p = param_from_name(name);
  if (!p) throw InputError(command + ": " + flag + " " + name + " is not a parameter; allowed: " + param_names());
  return *p;
}

}  // namespace stickslip::cli
