#include "numbers.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace stickslip::cli {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// The text without one leading '+', which from_chars does not take.
std::string_view unsigned_part(const std::string& text) {
  std::string_view v(text);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  return v;
}

// Text that is no whole number of [lo, hi] (the type's range) is refused naming [allowed_lo,
// allowed_hi], the option's own range; within the type, the options' is_valid tells its range.
std::string not_a_whole_number(const std::string& text, long long lo, long long hi, long long allowed_lo, long long allowed_hi) {
  const std::string allowed = "a whole number from " + std::to_string(allowed_lo) + " to " + std::to_string(allowed_hi) + " is required";
  const std::string_view v = unsigned_part(text);
  long long n = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (text.empty() || ec == std::errc::invalid_argument || end != v.data() + v.size())
    return quoted(text) + " is not a whole number; " + allowed;
  if (ec == std::errc::result_out_of_range || n < lo || n > hi) return quoted(text) + " is out of range; " + allowed;
  return "";
}

template <class Int>
CLI::Option* add_whole(CLI::App& app, const std::string& name, Int& value, const std::string& help, long long allowed_lo,
                       long long allowed_hi) {
  const long long lo = std::numeric_limits<Int>::min(), hi = std::numeric_limits<Int>::max();
  allowed_lo = std::max(allowed_lo, lo);
  allowed_hi = std::min(allowed_hi, hi);
  return app.add_option(name, value, help)->check(CLI::Validator(
      [=](std::string& s) { return not_a_whole_number(s, lo, hi, allowed_lo, allowed_hi); }, "INT", "whole number"));
}

}  // namespace

std::string not_a_number(const std::string& text) {
  const std::string allowed = "a decimal number such as 90, -0.5 or 1.5e-3 is required";
  if (text.empty()) return "\"\" (empty) is not a number; " + allowed;
  if (std::isspace(static_cast<unsigned char>(text.front())) || std::isspace(static_cast<unsigned char>(text.back())))
    return quoted(text) + " has spaces around the number; " + allowed + ", without spaces";
  const std::string_view v = unsigned_part(text);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec == std::errc::invalid_argument || end != v.data() + v.size()) return quoted(text) + " is not a number; " + allowed;
  if (ec == std::errc::result_out_of_range)
    return quoted(text) + " is outside the range of double precision; magnitudes from 2.2e-308 to 1.8e308 (or 0) are allowed";
  return "";
}

CLI::Option* add_number(CLI::App& app, const std::string& name, double& value, const std::string& help) {
  return app.add_option(name, value, help)->check(CLI::Validator([](std::string& s) { return not_a_number(s); }, "NUMBER", "number"));
}

CLI::Option* add_integer(CLI::App& app, const std::string& name, int& value, const std::string& help, long long lo, long long hi) {
  return add_whole(app, name, value, help, lo, hi);
}

CLI::Option* add_integer(CLI::App& app, const std::string& name, unsigned& value, const std::string& help, long long lo,
                         long long hi) {
  return add_whole(app, name, value, help, lo, hi);
}

CLI::Option* add_numbers(CLI::App& app, const std::string& name, std::vector<double>& values, int count,
                         const std::string& help) {
  return app.add_option(name, values, help)
      ->delimiter(',')
      ->expected(count)
      ->check(CLI::Validator([](std::string& s) { return not_a_number(s); }, "NUMBER", "number"));
}

}  // namespace stickslip::cli
