// The words of several contacts (docs/several-masses.md, "Words"). A segment's letter is its joint
// domain, one digit per contact in contact order (0 stick, 1 w > 0, 2 w < 0), written in brackets:
// "[01]" is contact 1 stuck while contact 2 slips forwards. Words are written as the paper's, the
// rightmost letter applied first, with powers of repeated blocks: "([01][21])^2 [00]". With one
// contact a letter is its digit without brackets, so a one-contact word is today's structure
// (structure.hpp) and means what it meant.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "stickslip/linear_system.hpp"

namespace stickslip {

// The canonical rotation (least in application order, each letter ranked contact by contact with
// 1 < 0 < 2 as for one contact), compressed, in the paper's order. Empty for no letters. Letters
// must all have the same number of contacts (InputError otherwise).
std::string joint_word(const std::vector<JointDomain>& maps);
// "([01][21])^2, N = 1".
std::string joint_describe(const std::vector<JointDomain>& maps, int periods);

// Parses a word of `contacts` contacts back to letters in application order; throws InputError
// naming the column and what is allowed. joint_parse(joint_word(m), k) is a rotation of m.
std::vector<JointDomain> joint_parse(std::string_view text, int contacts);

// Equal up to rotation.
bool same_joint_word(const std::vector<JointDomain>& a, const std::vector<JointDomain>& b);

}  // namespace stickslip
