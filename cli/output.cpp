#include "output.hpp"

#include <filesystem>

#include "output_file.hpp"

#include "stickslip/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

namespace stickslip::cli {

std::string parameters_text(const Parameters& p) {
  std::string t = p.str();
  if (p.A0 != 0.0) return t;
  const std::size_t at = t.find(" omega=");
  if (at != std::string::npos) t.erase(at, t.find(' ', at + 1) - at);
  return t;
}

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals, int width) {
  // A value that rounds to zero prints as 0, not -0 (a force zero up to rounding at a stick's end).
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  // %f of 1e300 is 301 digits: the buffer is sized for any double.
  char buf[400];
  std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, v);
  // A number as wide as its column or wider keeps one space before it: table columns never run
  // together, whatever the magnitudes (the rows then stop aligning, but stay readable).
  if (width > 0 && std::strlen(buf) >= static_cast<std::size_t>(width)) return std::string(" ") + buf;
  return buf;
}

void NumberTable::add(std::string lead, std::vector<double> values, std::string tail) {
  rows_.push_back({std::move(lead), std::move(values), std::move(tail)});
}

std::string NumberTable::str(const std::string& header_lead, const std::string& header_tail) const {
  std::vector<int> extra(columns_.size(), 0);  // the widening each column's values need
  for (const Row& r : rows_)
    for (std::size_t i = 0; i < r.values.size() && i < columns_.size(); ++i) {
      // fixed() leads a value with a space even when it fills its width
      const int need = static_cast<int>(fixed(r.values[i], columns_[i].decimals).size());
      extra[i] = std::max(extra[i], need - columns_[i].width);
    }
  std::string out = header_lead;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const std::size_t w = static_cast<std::size_t>(columns_[i].header_width + extra[i]);
    out += std::string(columns_[i].header.size() < w ? w - columns_[i].header.size() : 0, ' ') + columns_[i].header;
  }
  out += header_tail + '\n';
  for (const Row& r : rows_) {
    out += r.lead;
    for (std::size_t i = 0; i < r.values.size() && i < columns_.size(); ++i)
      out += fixed(r.values[i], columns_[i].decimals, columns_[i].width + extra[i]);
    out += r.tail + '\n';
  }
  return out;
}

std::string located_to(double value, double bracket) {
  // A bracket closed to rounding is not an accuracy of 0: the bound is the spacing of doubles there.
  const double spacing = std::nextafter(std::abs(value), INFINITY) - std::abs(value);
  return "located to " + (bracket > spacing ? num(bracket, 2) : "< " + num(spacing, 2));
}

std::string located_to(double value, double bracket, const Parameters& p) {
  std::string text = located_to(value, bracket);
  if (p.numeric(1) || p.numeric(2)) text += "; the numeric flow's rtol " + num(p.flow.rtol, 2) + " limits it (docs/numerics.md)";
  return text;
}

// An accuracy is a bound: rounded up to two significant digits, never down.
double rounded_up(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 1.0);
  return std::ceil(x / unit * (1.0 - 1e-12)) * unit;
}

double relocation_rtol(const Parameters& p) {
  const double tight = std::max(p.flow.rtol * 1e-3, 1e-13);
  return tight < p.flow.rtol ? tight : 0.0;
}

std::string located_to(double value, double bracket, const Parameters& p, std::optional<double> moved, double tight) {
  if (!moved) return located_to(value, bracket, p);
  const double spacing = std::nextafter(std::abs(value), INFINITY) - std::abs(value);
  return "located to " + num(rounded_up(std::max({bracket, *moved, spacing})), 2) + "; the bracket " + num(bracket, 2) + ", and re-located at rtol " + num(tight, 2) +
         " the end moves by " + (*moved > spacing ? num(*moved, 2) : "< " + num(spacing, 2));
}

void add_accuracy(nlohmann::json& end, double value, double bracket, const Parameters& p, std::optional<double> moved, double tight,
                  bool without_flow) {
  const double spacing = std::nextafter(std::abs(value), INFINITY) - std::abs(value);
  if (without_flow || !(p.numeric(1) || p.numeric(2))) {
    end["accuracy"] = std::max(bracket, spacing);
    return;
  }
  end["accuracy"] = moved ? nlohmann::json(rounded_up(std::max({bracket, *moved, spacing}))) : nlohmann::json(nullptr);
  end["flow_error"] = moved ? nlohmann::json(*moved) : nlohmann::json(nullptr);
  end["relocated_at_rtol"] = moved ? nlohmann::json(tight) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const SwitchingPoint& q, bool with_duration) {
  nlohmann::json j = {{"map", q.map}, {"x", q.x}, {"phase", reduced_phase(q.phase)}, {"F1", q.F1}, {"F2", q.F2}};
  if (with_duration) j["duration"] = q.duration;
  return j;
}

namespace {
std::string& command_line_text() {
  static std::string text;
  return text;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  std::string& t = command_line_text();
  t = "stickslip";
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    const bool plain = !w.empty() && w.find_first_of(" \t\n'\"\\$`*?()[]{};&|<>#~!") == std::string::npos;
    std::string quoted = "'";
    for (char c : w) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    t += " " + (plain ? w : quoted + "'");
  }
}

const std::string& command_line() { return command_line_text(); }

nlohmann::json provenance(const Parameters& p, const nlohmann::json& options) { return provenance_json(p, options, command_line()); }

std::string provenance_path(const std::string& csv) { return csv + ".provenance.json"; }

void write_csv_provenance(const std::string& csv, const nlohmann::json& provenance) {
  if (!std::filesystem::is_regular_file(csv)) return;
  OutputFile f(provenance_path(csv));
  f.stream() << provenance.dump(2) << '\n';
  f.commit();
}

nlohmann::json with_provenance(nlohmann::json j, const Parameters& p, const nlohmann::json& options) {
  j["provenance"] = provenance(p, options);
  return j;
}

std::string map_name(int map) { return "P" + std::to_string(map); }

Param parameter_option(const std::string& command, const std::string& flag, const std::string& name) {
  const auto p = param_from_name(name);
  if (!p) throw InputError(command + ": " + flag + " " + name + " is not a parameter; allowed: " + param_names());
  return *p;
}

}  // namespace stickslip::cli
