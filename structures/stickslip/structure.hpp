// A mapping structure (Eq. 54): the maps of one period of an orbit in application order, and
// the number N of excitation periods after which it closes (Eq. 57). Written in the paper's
// notation the rightmost map is applied first: "201" applies P1, then P0, then P2.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/grammar.hpp"

namespace stickslip {

class Structure {
 public:
  // The empty structure (no maps): what a default-constructed result holds until it is assigned.
  // It is no orbit's structure; only size(), empty(), word() and str() ("") may be asked of it.
  Structure() = default;
  // Parses the paper's notation (grammar.hpp) and checks the junctions. Throws ParseError.
  static Structure parse(std::string_view text, int periods = 1);
  // From maps in application order (each 0, 1 or 2). Throws InputError for an impossible word.
  static Structure from_maps(std::vector<int> maps, int periods = 1);

  const std::vector<int>& maps() const { return maps_; }
  int map(std::size_t k) const { return maps_[k % maps_.size()]; }
  std::size_t size() const { return maps_.size(); }
  bool empty() const { return maps_.empty(); }
  int periods() const { return periods_; }
  Structure with_periods(int periods) const;

  // This rotation in the paper's order, uncompressed ("020201").
  std::string word() const;
  // The canonical rotation in compressed notation ("(02)^2 01"): the rotation whose application
  // order is least when P1 < P0 < P2, which is the rotation the paper prints (201, 21,
  // 2(01)^2, 0201, (02)^2 01, (20)^2, 2101).
  std::string str() const;
  // "2(01)^2, N = 1"
  std::string describe() const;

  // canonical().maps()[k] == maps()[(k + canonical_offset()) % size()].
  std::size_t canonical_offset() const;
  Structure canonical() const { return rotated(canonical_offset()); }
  Structure rotated(std::size_t offset) const;
  std::vector<Structure> rotations() const;  // the distinct rotations

  // Equal up to rotation, with the same N.
  bool operator==(const Structure& other) const;
  bool same_rotation(const Structure& other) const { return maps_ == other.maps_ && periods_ == other.periods_; }

  // A junction P1->P1 or P2->P2: the flight touches y = V tangentially; such a structure exists
  // only at a grazing bifurcation (the paper's "22010").
  bool is_grazing() const;
  std::size_t count(int map) const;
  bool has_stick() const { return count(0) > 0; }

 private:
  Structure(std::vector<int> maps, int periods) : maps_(std::move(maps)), periods_(periods) {}
  // Throws InputError naming the first junction no orbit can have.
  static void check_junctions(const std::vector<int>& maps, const std::string& text);

  std::vector<int> maps_;
  int periods_ = 1;
};

}  // namespace stickslip
