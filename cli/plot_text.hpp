// The text of figures in gnuplot's enhanced mode, written once for every figure: structures with
// their exponents braced and N, parameter names as the paper's symbols (UTF-8, so that PNG, SVG
// and PDF all show them), and plain text escaped. Pure functions, tested on their own.
#pragma once

#include <string>

#include "stickslip/structure.hpp"

namespace stickslip::cli {

// Plain text safe in enhanced mode: _ ^ @ & ~ { } escaped.
std::string enhanced_escape(const std::string& text);

// The characters an enhanced text shows (its markup _ ^ { } and escapes left out; a UTF-8
// character counts once): for a legend's width.
std::size_t visible_length(const std::string& enhanced);

// A structure's canonical text with every exponent braced ("(20)^{11}", "2(01)^{2}"), other
// characters escaped, and " (N = k)" when N ≠ 1; `text` is a Structure::str().
std::string structure_text(const std::string& text, int periods = 1);
std::string structure_text(const Structure& s);
// A periodic motion's name: "P_{(20)^{3}}", with " (N = 2)" after the subscript when N ≠ 1.
std::string orbit_text(const Structure& s);

// The order of structures in legends: fewer maps first, then fewer periods, then the canonical
// text, so that (20)^2 comes before (20)^11 and 21 before 201.
bool structure_before(const Structure& a, const Structure& b);

// A parameter's name as the paper writes it: "Ω" for omega, "δ" for delta, "A_0", "d_1", "v_s",
// and the initial coordinates "x_0", "y_0", "φ_0";
// any other name escaped as it is.
std::string param_text(const std::string& name);

}  // namespace stickslip::cli
