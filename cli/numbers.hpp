// Numbers on the command line, read strictly: the whole text is one number (no empty text, no
// spaces around it, nothing after it), within the range of double precision (1e400 is refused,
// not read as inf), whole numbers within the range of their type. A failure is one line naming the
// option, what was typed and what is allowed (CLI11 reports it as the option's validation error).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace stickslip::cli {

CLI::Option* add_number(CLI::App& app, const std::string& name, double& value, const std::string& help);
// Whole numbers. [lo, hi] is the option's allowed range (default: the type's), named when the text
// does not even fit the type (99999999999); a value that fits is left to the options' is_valid,
// which names the same range.
CLI::Option* add_integer(CLI::App& app, const std::string& name, int& value, const std::string& help,
                         long long lo = std::numeric_limits<int>::min(), long long hi = std::numeric_limits<int>::max());
CLI::Option* add_integer(CLI::App& app, const std::string& name, unsigned& value, const std::string& help, long long lo = 0,
                         long long hi = std::numeric_limits<unsigned>::max());
// `count` numbers separated by commas, e.g. --xrange A,B.
CLI::Option* add_numbers(CLI::App& app, const std::string& name, std::vector<double>& values, int count,
                         const std::string& help);

// The reason `text` is not a number in the strict sense above ("" when it is one).
std::string not_a_number(const std::string& text);

}  // namespace stickslip::cli
