// The paper's notation for mapping structures (Section 4, Eq. 54 and after):
//
//   structure := [ 'P' ['_'] ] ( '{' word '}' | word )
//   word      := term+
//   term      := ( digit | '(' word ')' ) [ '^' exponent ]
//   digit     := '0' | '1' | '2'            (P0 stick, P1 flight in Ω1, P2 flight in Ω2)
//   exponent  := whole number ≥ 1 | '{' whole number ≥ 1 '}'
//
// Spaces are ignored except that they end an exponent: "(02)^2 01" is (02)(02)(01), while
// "(02)^201" raises (02) to the 201st power. The parser is Boost.Spirit X3; errors name the
// text and the 1-based column of the first bad character.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "stickslip/error.hpp"

namespace stickslip {

class ParseError : public InputError {
 public:
  ParseError(std::string text, std::size_t column, const std::string& reason);
  const std::string& text() const { return text_; }
  std::size_t column() const { return column_; }  // 1-based; 0 when no single column is at fault

 private:
  std::string text_;
  std::size_t column_;
};

// Limits that keep parsing and compilation bounded.
inline constexpr std::size_t kMaxStructureText = 1024;  // characters of input
inline constexpr std::size_t kMaxStructureMaps = 4096;  // maps after expanding powers

// The expanded word in the paper's order (leftmost is applied last), e.g. "(02)^2 01" ->
// "020201". Throws ParseError.
std::string expand_structure_text(std::string_view text);

// The paper's compressed notation of a word: "020201" -> "(02)^2 01", "20101" -> "2(01)^2",
// "202020" -> "(20)^3". Repeated blocks of two or more maps are written as powers (fewest
// digits written; on a tie the power that starts first); single-digit runs, which only a grazing
// structure has ("22010"), are written out. Words longer than 512 maps are written plainly.
std::string compress_word(std::string_view word);

}  // namespace stickslip
