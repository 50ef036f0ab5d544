#include "stickslip/structure.hpp"

#include <algorithm>

namespace stickslip {

namespace {
// The order used to pick the canonical rotation: P1 < P0 < P2.
int rank(int m) { return m == 1 ? 0 : (m == 0 ? 1 : 2); }

std::string paper_word(const std::vector<int>& maps) {
  std::string w;
  for (auto it = maps.rbegin(); it != maps.rend(); ++it) w += static_cast<char>('0' + *it);
  return w;
}
}  // namespace

void Structure::check_junctions(const std::vector<int>& maps, const std::string& text) {
  if (maps.empty()) throw InputError("structure \"" + text + "\": empty");
  for (int m : maps)
    if (m < 0 || m > 2) throw InputError("structure \"" + text + "\": map " + std::to_string(m) + " is not 0, 1 or 2");
  const std::size_t n = maps.size();
  if (std::all_of(maps.begin(), maps.end(), [](int m) { return m == 0; }))
    throw InputError("structure \"" + text + "\": a stick (P0) must end in a flight; a word of sticks only has no orbit");
  for (std::size_t k = 0; k < n; ++k) {
    // Which map may follow which (junction types, Eqs. 38-40): after a flight the mass crosses
    // (P1 <-> P2) or sticks (P0); after a stick it leaves into a flight. P0 after P0 is no
    // junction at all; P1 after P1 (P2 after P2) is a grazing, allowed as a grazing structure.
    if (maps[k] == 0 && maps[(k + 1) % n] == 0)
      throw InputError("structure \"" + text + "\": a stick P0 (map " + std::to_string(k + 1) +
                       " applied) cannot be followed by another stick; the two would be one stick");
  }
}

Structure Structure::parse(std::string_view text, int periods) {
  const std::string expanded = expand_structure_text(text);
  std::vector<int> maps;
  for (auto it = expanded.rbegin(); it != expanded.rend(); ++it) maps.push_back(*it - '0');
  if (periods < 1 || periods > 4096)
    throw InputError("structure \"" + std::string(text) + "\": the number of excitation periods N = " +
                     std::to_string(periods) + " must be from 1 to 4096");
  check_junctions(maps, std::string(text));
  return Structure(std::move(maps), periods);
}

Structure Structure::from_maps(std::vector<int> maps, int periods) {
  std::string text;
  for (auto it = maps.rbegin(); it != maps.rend(); ++it) text += (*it >= 0 && *it <= 9) ? char('0' + *it) : '?';
  if (maps.size() > kMaxStructureMaps)
    throw InputError("structure: " + std::to_string(maps.size()) + " maps exceed the limit of " +
                     std::to_string(kMaxStructureMaps));
  if (periods < 1 || periods > 4096)
    throw InputError("structure \"" + text + "\": the number of excitation periods N = " + std::to_string(periods) +
                     " must be from 1 to 4096");
  check_junctions(maps, text);
  return Structure(std::move(maps), periods);
}

Structure Structure::with_periods(int periods) const { return from_maps(maps_, periods); }

std::string Structure::word() const { return paper_word(maps_); }

std::string Structure::str() const { return maps_.empty() ? std::string() : compress_word(canonical().word()); }

std::string Structure::describe() const { return str() + ", N = " + std::to_string(periods_); }

// The first offset of the least rotation in the rank order, by the two-candidate scan (linear in
// the length; comparing every rotation with the best so far took n² steps on a periodic word such
// as (02)^2001). When candidates i and j agree for k maps and then differ, no start in the larger
// one's span i..i+k (or j..j+k) can be least, so it jumps past it.
std::size_t Structure::canonical_offset() const {
  const std::size_t n = maps_.size();
  std::size_t i = 0, j = 1, k = 0;
  while (i < n && j < n && k < n) {
    const int a = rank(maps_[(i + k) % n]), b = rank(maps_[(j + k) % n]);
    if (a == b) {
      ++k;
      continue;
    }
    if (a > b) i += k + 1;
    else j += k + 1;
    if (i == j) ++j;
    k = 0;
  }
  return std::min(i, j);
}

Structure Structure::rotated(std::size_t offset) const {
  const std::size_t n = maps_.size();
  std::vector<int> m(n);
  for (std::size_t k = 0; k < n; ++k) m[k] = maps_[(k + offset) % n];
  return Structure(std::move(m), periods_);
}

std::vector<Structure> Structure::rotations() const {
  std::vector<Structure> out;
  for (std::size_t r = 0; r < maps_.size(); ++r) {
    Structure s = rotated(r);
    if (std::none_of(out.begin(), out.end(), [&](const Structure& t) { return t.maps_ == s.maps_; }))
      out.push_back(std::move(s));
  }
  return out;
}

bool Structure::operator==(const Structure& other) const {
  return periods_ == other.periods_ && maps_.size() == other.maps_.size() &&
         canonical().maps_ == other.canonical().maps_;
}

bool Structure::is_grazing() const {
  const std::size_t n = maps_.size();
  for (std::size_t k = 0; k < n; ++k)
    if (maps_[k] != 0 && maps_[k] == maps_[(k + 1) % n]) return true;
  return false;
}

std::size_t Structure::count(int map) const { return static_cast<std::size_t>(std::count(maps_.begin(), maps_.end(), map)); }

}  // namespace stickslip
