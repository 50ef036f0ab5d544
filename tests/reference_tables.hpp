// The paper's Tables 1 and 2 as printed (tests/reference/*.csv), for the regression tests.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "stickslip/parameters.hpp"

namespace stickslip::reference {

// The comma-separated fields of the data lines of a reference table (lines starting with '#'
// and the header are skipped).
inline std::vector<std::vector<std::string>> read_rows(const std::string& file) {
  std::ifstream in(std::string(STICKSLIP_REFERENCE_DIR) + "/" + file);
  if (!in) throw std::runtime_error("cannot open reference table " + file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

// Half a unit in the last printed decimal, trailing zeros not counted ("3.212714000" -> 5e-7).
inline double printed_precision(std::string s) {
  const auto dot = s.find('.');
  if (dot == std::string::npos) return 0.5;
  while (s.size() > dot + 1 && s.back() == '0') s.pop_back();
  const int decimals = static_cast<int>(s.size() - dot - 1);
  double p = 0.5;
  for (int i = 0; i < decimals; ++i) p /= 10.0;
  return p;
}

struct Table2Row {
  std::string figure;
  Parameters params;
  double x = 0.0, phase = 0.0;
  std::string x_text, phase_text;
  std::string structure, alt_structure;
};

// Table 2: V = 1, d1 = 1, d2 = 0, b1 = -b2 = b, c1 = c2 = 30.
inline std::vector<Table2Row> table2() {
  std::vector<Table2Row> out;
  for (const auto& f : read_rows("table2.csv")) {
    Table2Row r;
    r.figure = f.at(0);
    r.params = Parameters::paper();
    r.params.set(Param::b, std::stod(f.at(1)));
    r.params.omega = std::stod(f.at(2));
    r.params.A0 = std::stod(f.at(3));
    r.x_text = f.at(4);
    r.phase_text = f.at(6);
    r.x = std::stod(r.x_text);
    r.phase = std::stod(r.phase_text);
    r.structure = f.at(7);
    r.alt_structure = f.size() > 8 ? f.at(8) : "";
    out.push_back(r);
  }
  return out;
}

}  // namespace stickslip::reference
