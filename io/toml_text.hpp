// A TOML value as written, for the one-line messages of scene.cpp and system_scene.cpp.
#pragma once

#include <sstream>
#include <string>
#include <toml++/toml.h>

namespace stickslip::scene_detail {

// The value on one line (a table or an array of tables prints on several), cut at 60 characters.
inline std::string shown(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  std::string s;
  for (char c : os.str()) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (!(c == ' ' && (s.empty() || s.back() == ' '))) s += c;
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

}  // namespace stickslip::scene_detail
