#include "stickslip/rewrite.hpp"

namespace stickslip {

namespace {
std::optional<Structure> make(std::vector<int> maps, int periods) {
  try {
    return Structure::from_maps(std::move(maps), periods);
  } catch (const InputError&) {
    return std::nullopt;
  }
}
}  // namespace

std::optional<Structure> insert_stick(const Structure& s, std::size_t after_map) {
  std::vector<int> m = s.maps();
  m.insert(m.begin() + static_cast<long>(after_map % m.size()) + 1, 0);
  return make(std::move(m), s.periods());
}

std::optional<Structure> remove_map(const Structure& s, std::size_t k) {
  std::vector<int> m = s.maps();
  const std::size_t n = m.size();
  if (n <= 1) return std::nullopt;
  k %= n;
  m.erase(m.begin() + static_cast<long>(k));
  // The neighbours of the removed map now meet at index k (cyclically): equal ones merge, since
  // two sticks in a row are one stick and a flight touching y = V without leaving is one flight.
  const std::size_t n1 = m.size();
  const std::size_t a = (k + n1 - 1) % n1, b = k % n1;
  if (n1 >= 2 && m[a] == m[b]) m.erase(m.begin() + static_cast<long>(b));
  // A lone flight only touches y = V: beyond it the motion leaves the boundary (no structure).
  if (m.size() < 2) return std::nullopt;
  return make(std::move(m), s.periods());
}

std::optional<Structure> split_flight(const Structure& s, std::size_t k) {
  std::vector<int> m = s.maps();
  k %= m.size();
  const int a = m[k];
  if (a == 0) return std::nullopt;
  m.insert(m.begin() + static_cast<long>(k) + 1, {0, a});
  return make(std::move(m), s.periods());
}

std::optional<Structure> interrupt_stick(const Structure& s, std::size_t k, int beta) {
  std::vector<int> m = s.maps();
  k %= m.size();
  if (m[k] != 0) return std::nullopt;
  m.insert(m.begin() + static_cast<long>(k) + 1, {beta, 0});
  return make(std::move(m), s.periods());
}

std::optional<Structure> insert_flight(const Structure& s, std::size_t after_map, int beta) {
  std::vector<int> m = s.maps();
  m.insert(m.begin() + static_cast<long>(after_map % m.size()) + 1, beta);
  return make(std::move(m), s.periods());
}

Structure doubled(const Structure& s) {
  std::vector<int> m = s.maps();
  m.insert(m.end(), s.maps().begin(), s.maps().end());
  return Structure::from_maps(std::move(m), 2 * s.periods());
}

}  // namespace stickslip
