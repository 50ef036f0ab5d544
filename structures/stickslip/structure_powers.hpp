// A structure that is a shorter one repeated: the word w^k with N = k N0. An orbit of w^k that
// repeats after its first |w| maps is the orbit of (w, N0) traversed k times, one orbit, not
// another; a period-k orbit of the same word (a period-doubled one, say) does not repeat.
#pragma once

#include <cstddef>
#include <vector>

#include "stickslip/structure.hpp"

namespace stickslip {

// The counts k > 1, largest first, for which s is a shorter structure repeated k times: k
// divides both N and the number of the word's primitive blocks ("(201)^4, N = 4": 4 and 2).
std::vector<std::size_t> structure_powers(const Structure& s);
// The first size()/k maps of s in its own rotation, with N/k periods. Throws InputError unless
// k is 1 or one of structure_powers(s).
Structure structure_root(const Structure& s, std::size_t k);

}  // namespace stickslip
