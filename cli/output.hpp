// Formatting shared by the subcommands: numbers, phases, parameters and switching points as text
// and JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/branch_io.hpp"
#include "stickslip/error.hpp"   // reduced_phase
#include "stickslip/parameters.hpp"
#include "stickslip/provenance.hpp"  // parameters_json, flows_json
#include "stickslip/simulator.hpp"

namespace stickslip::cli {

// A number with `digits` significant digits, no trailing noise ("1.35", "-6.1126841353").
std::string num(double v, int digits = 11);

// The parameters as a report prints them: an unforced scene's (A0 = 0) without omega, which
// means nothing there.
std::string parameters_text(const Parameters& p);
// Fixed decimals for aligned tables, right-aligned in `width`; always led by a space when `width`
// is given, so that columns never run together.
std::string fixed(double v, int decimals = 10, int width = 0);

// A text table of numbers whose columns are sized from their values: a column is `width` wide
// (its header label right-aligned in `header_width`) unless a value needs more, and then the
// column and its header widen together, so that large magnitudes (A0 = 1e12) never run into the
// next column. A row is a lead (the map's name), values (fewer than the columns: the rest are
// left empty) and a tail (a verdict).
struct NumberColumn {
  std::string header;
  int header_width;
  int decimals;
  int width;
};
class NumberTable {
 public:
  explicit NumberTable(std::vector<NumberColumn> columns) : columns_(std::move(columns)) {}
  void add(std::string lead, std::vector<double> values, std::string tail = "");
  // The header (header_lead, the labels, header_tail) and the rows.
  std::string str(const std::string& header_lead, const std::string& header_tail = "") const;

 private:
  struct Row {
    std::string lead;
    std::vector<double> values;
    std::string tail;
  };
  std::vector<NumberColumn> columns_;
  std::vector<Row> rows_;
};

// "located to W", the width W of an event's final bracket in the parameter, never 0: a bracket
// closed to rounding is "located to < S", S the spacing of doubles at the value. With `p`'s
// numeric flow in a domain the bracket is not the accuracy, and the text says what limits it.
std::string located_to(double value, double bracket);
std::string located_to(double value, double bracket, const Parameters& p);
// A branch end on a numeric flow with the flow's error measured (end_flow_error at rtol
// `tight`): "located to E; the bracket W, and re-located at rtol T the end moves by D", E the
// larger of W and D; without a measurement, as located_to(value, bracket, p).
std::string located_to(double value, double bracket, const Parameters& p, std::optional<double> moved, double tight);
// The same in JSON, merged into an end: "accuracy" (the bracket on an exact flow, the larger of
// the bracket and the move on a numeric one, null where the flow's error was not measured),
// "flow_error" (the move, or null) and "relocated_at_rtol" (numeric flows); a measured accuracy
// is rounded up to two digits, as the text's.
// A flow-free end (a Hopf point on steady sliding) takes its bracket. Never 0: at least the
// spacing of doubles at the value.
void add_accuracy(nlohmann::json& end, double value, double bracket, const Parameters& p, std::optional<double> moved, double tight,
                  bool without_flow = false);
double rounded_up(double x);
// The rtol an end is re-located at: 1e-3 of the branch's, at least 1e-13; 0 when that is no tighter.
double relocation_rtol(const Parameters& p);

inline nlohmann::json to_json(const Parameters& p) { return parameters_json(p); }
// A switching point as the CLI contract writes it: map, x, phase (reduced), F1, F2.
nlohmann::json to_json(const SwitchingPoint& q, bool with_duration = false);

// The command line as run (main records it), words with spaces or quotes shell-quoted.
void set_command_line(int argc, char** argv);
const std::string& command_line();
// j with "provenance": the program, version, commit, command line, parameters and the run's
// options (provenance_json). Every JSON document the program writes goes through this.
nlohmann::json with_provenance(nlohmann::json j, const Parameters& p, const nlohmann::json& options);
// The provenance alone (what csv_provenance writes beside a CSV).
nlohmann::json provenance(const Parameters& p, const nlohmann::json& options);
// A CSV's provenance beside it, as `<csv>.provenance.json` (the CSV itself is its header and rows,
// which numpy, pandas and gnuplot read as they are); none beside a device or pipe (/dev/stdout).
// Call after the CSV is committed. Throws OutputError.
std::string provenance_path(const std::string& csv);
void write_csv_provenance(const std::string& csv, const nlohmann::json& provenance);

// "P1" etc.
std::string map_name(int map);

// The parameter an option names; InputError "<command>: <flag> <name> is not a parameter; allowed: …".
Param parameter_option(const std::string& command, const std::string& flag, const std::string& name);

// A value given on the command line that the options refuse: InputError "<command>: <flag>
// <value>: <the options' reason>" (the options word their reasons in the library's terms, the
// command names its flag). `o` holds the value and defaults elsewhere.
template <class Options>
void check_option(const std::string& command, const std::string& flag, const std::string& value, const Options& o) {
  std::string why;
  if (o.is_valid(&why)) return;
  const std::string own = command + ": ";  // is_valid's own prefix, said once
  if (why.rfind(own, 0) == 0) why.erase(0, own.size());
  throw InputError(command + ": " + flag + " " + value + ": " + why);
}
template <class Options>
void check_option(const std::string& command, const std::string& flag, double value, const Options& o) {
  check_option(command, flag, num(value), o);
}

}  // namespace stickslip::cli
