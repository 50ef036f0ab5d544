// The structure on the far side of a branch-ending event, by a rewrite of the word (maps in
// application order, indices 0-based, cyclic):
//   stick onset at the crossing after map k       insert P0 after map k          (21 -> 201)
//   a stick or a flight k shrinks to nothing      remove map k; neighbours that
//                                                 are then equal merge            (201 -> 21, 201 -> 20)
//   flight k grazes y = V inside                  split it: α -> α 0 α            (201 -> 2(01)^2)
//   period doubling                               the word twice, N doubled
//   stick k interrupted: the force towards Ω_β     split the stick: 0 -> 0 β 0
//   touches zero inside it
//   at the junction flight -> stick after map k,  a flight is born there: α 0 -> α β 0
//   the force towards Ω_β reaches zero
// A rewrite that leaves no valid word (only a stick, say) returns nullopt.
#pragma once

#include <optional>

#include "stickslip/structure.hpp"

namespace stickslip {

std::optional<Structure> insert_stick(const Structure& s, std::size_t after_map);
std::optional<Structure> remove_map(const Structure& s, std::size_t k);
std::optional<Structure> split_flight(const Structure& s, std::size_t k);
Structure doubled(const Structure& s);
std::optional<Structure> interrupt_stick(const Structure& s, std::size_t k, int beta);
std::optional<Structure> insert_flight(const Structure& s, std::size_t after_map, int beta);

}  // namespace stickslip
