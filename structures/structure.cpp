#include "stickslip/structure.hpp"
#include "stickslip/structure_powers.hpp"

#include <algorithm>
#include <numeric>

namespace stickslip {

namespace {
// The order used to pick the canonical rotation: P1 < P0 < P2.
int rank(int m) { return m == 1 ? 0 : (m == 0 ? 1 : 2); }

std::string paper_word(const std::vector<int>& maps) {
  std::string w;
  for (auto it = maps.rbegin(); it != maps.rend(); ++it) w += static_cast<char>('0' + *it);
  return w;
}
// The shortest p with maps[i] == maps[i + p] cyclically and p | n (Knuth-Morris-Pratt border).
std::size_t primitive_period(const std::vector<int>& maps) {
  const std::size_t n = maps.size();
  std::vector<std::size_t> border(n + 1, 0);
  for (std::size_t i = 1, b = 0; i < n; ++i) {
    while (b > 0 && maps[i] != maps[b]) b = border[b];
    if (maps[i] == maps[b]) ++b;
    border[i + 1] = b;
  }
  const std::size_t p = n - border[n];
  return n % p == 0 ? p : n;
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

// Booth's least-rotation algorithm (linear; the brute-force comparison of all rotations is
// quadratic, 2 s for a 4040-map word), reduced modulo the word's primitive period so that the
// offset is the smallest of the equal least rotations.
std::size_t Structure::canonical_offset() const {
  const std::size_t n = maps_.size();
  if (n < 2) return 0;
  const auto at = [&](std::size_t i) { return rank(maps_[i % n]); };
  std::vector<long> fail(2 * n, -1);
  std::size_t k = 0;
  for (std::size_t j = 1; j < 2 * n; ++j) {
    const int sj = at(j);
    long i = fail[j - k - 1];
    while (i != -1 && sj != at(k + i + 1)) {
      if (sj < at(k + i + 1)) k = j - i - 1;
      i = fail[i];
    }
    if (sj != at(k + i + 1)) {  // here i == -1
      if (sj < at(k)) k = j;
      fail[j - k] = -1;
    } else {
      fail[j - k] = i + 1;
    }
  }
  return k % primitive_period(maps_);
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

std::vector<std::size_t> structure_powers(const Structure& s) {
  std::vector<std::size_t> out;
  if (s.empty()) return out;
  const std::size_t blocks = s.size() / primitive_period(s.maps());
  const std::size_t g = std::gcd(blocks, static_cast<std::size_t>(s.periods()));
  for (std::size_t k = g; k > 1; --k)
    if (g % k == 0) out.push_back(k);
  return out;
}

Structure structure_root(const Structure& s, std::size_t k) {
  const auto p = structure_powers(s);
  if (k != 1 && std::find(p.begin(), p.end(), k) == p.end())
    throw InputError("structure " + s.describe() + " is not a structure repeated " + std::to_string(k) + " times");
  const std::vector<int> first(s.maps().begin(), s.maps().begin() + static_cast<std::ptrdiff_t>(s.size() / k));
  return Structure::from_maps(first, s.periods() / static_cast<int>(k));
}

std::size_t Structure::count(int map) const { return static_cast<std::size_t>(std::count(maps_.begin(), maps_.end(), map)); }

}  // namespace stickslip
