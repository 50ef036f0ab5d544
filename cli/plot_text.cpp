#include "plot_text.hpp"

#include <cctype>
#include <cstring>
#include <tuple>

namespace stickslip::cli {

std::string enhanced_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c && std::strchr("_^@&~{}", c)) out += '\\';
    out += c;
  }
  return out;
}

std::size_t visible_length(const std::string& enhanced) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < enhanced.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(enhanced[i]);
    if (c == '\\' && i + 1 < enhanced.size()) {
      ++i;
      ++n;
    } else if (!std::strchr("_^{}", c) && (c & 0xc0) != 0x80) {
      ++n;
    }
  }
  return n;
}

std::string structure_text(const std::string& text, int periods) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '^') {
      out += enhanced_escape(std::string(1, text[i]));
      continue;
    }
    std::size_t j = i + 1;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    out += "^{" + text.substr(i + 1, j - i - 1) + "}";
    i = j - 1;
  }
  if (periods != 1) out += " (N = " + std::to_string(periods) + ")";
  return out;
}

std::string structure_text(const Structure& s) { return structure_text(s.str(), s.periods()); }

std::string orbit_text(const Structure& s) {
  return "P_{" + structure_text(s.str()) + "}" + (s.periods() != 1 ? " (N = " + std::to_string(s.periods()) + ")" : "");
}

bool structure_before(const Structure& a, const Structure& b) {
  return std::make_tuple(a.size(), a.periods(), a.str()) < std::make_tuple(b.size(), b.periods(), b.str());
}

std::string param_text(const std::string& name) {
  if (name == "omega") return "Ω";
  if (name == "delta") return "δ";
  if (name == "vs") return "v_s";
  if (name == "phase0") return "φ_0";  // an initial coordinate (basins' axes)
  // A0, b1, d2, c1: the letter with its index as a subscript.
  if (name.size() == 2 && std::isalpha(static_cast<unsigned char>(name[0])) && std::isdigit(static_cast<unsigned char>(name[1])))
    return name.substr(0, 1) + "_" + name.substr(1);
  return enhanced_escape(name);
}

}  // namespace stickslip::cli
