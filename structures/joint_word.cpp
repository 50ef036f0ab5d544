#include "stickslip/joint_word.hpp"

#include <algorithm>
#include <cctype>
#include <map>

#include "stickslip/error.hpp"
#include "stickslip/grammar.hpp"
#include "stickslip/structure.hpp"

namespace stickslip {

namespace {

int rank(int letter) { return letter == 1 ? 0 : (letter == 0 ? 1 : 2); }

bool less_letter(const JointDomain& a, const JointDomain& b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [](int x, int y) { return rank(x) < rank(y); });
}

// The least rotation's offset, by brute force (words of switching points are short).
std::size_t least_rotation(const std::vector<JointDomain>& m) {
  const std::size_t n = m.size();
  std::size_t best = 0;
  for (std::size_t off = 1; off < n; ++off)
    for (std::size_t k = 0; k < n; ++k) {
      const JointDomain &a = m[(off + k) % n], &b = m[(best + k) % n];
      if (a == b) continue;
      if (less_letter(a, b)) best = off;
      break;
    }
  return best;
}

std::vector<JointDomain> canonical(const std::vector<JointDomain>& m) {
  const std::size_t off = least_rotation(m);
  std::vector<JointDomain> out;
  for (std::size_t k = 0; k < m.size(); ++k) out.push_back(m[(off + k) % m.size()]);
  return out;
}

void check_letters(const std::vector<JointDomain>& m) {
  for (const JointDomain& d : m) {
    if (d.size() != m.front().size() || d.empty())
      throw InputError("joint word: every letter needs one digit per contact (" + std::to_string(m.front().size()) + ")");
    for (int l : d)
      if (l < 0 || l > 2) throw InputError("joint word: a contact's digit must be 0, 1 or 2");
  }
}

// A small recursive-descent parser: word := term+; term := letter | '(' word ')' ('^' count)?.
class Parser {
 public:
  Parser(std::string_view t, int contacts) : t_(t), k_(contacts) {}
  std::vector<JointDomain> run() {
    std::vector<JointDomain> out = word();
    skip();
    if (i_ < t_.size()) fail(t_[i_] == ')' ? "')' has no '('" : std::string("unexpected '") + t_[i_] + "'");
    if (out.empty()) fail("empty: a word needs at least one letter");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError("joint word \"" + std::string(t_) + "\": " + why + " at column " + std::to_string(i_ + 1) +
                     " (letters are " + (k_ == 1 ? std::string("0, 1, 2") : "[" + std::string(k_, 'd') + "] with d = 0, 1, 2") +
                     ", groups (...)^n)");
  }
  void skip() {
    while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
  }
  std::vector<JointDomain> word() {
    std::vector<JointDomain> out;  // in the paper's order, left to right
    for (;;) {
      skip();
      if (i_ >= t_.size() || t_[i_] == ')') return out;
      std::vector<JointDomain> term;
      if (t_[i_] == '(') {
        ++i_;
        term = word();
        skip();
        if (i_ >= t_.size() || t_[i_] != ')') fail("expected ')'");
        ++i_;
        if (term.empty()) fail("empty group '()'");
        skip();
        if (i_ < t_.size() && t_[i_] == '^') {
          ++i_;
          skip();
          std::size_t j = i_;
          while (j < t_.size() && std::isdigit(static_cast<unsigned char>(t_[j]))) ++j;
          if (j == i_ || j - i_ > 4) fail("the exponent must be a whole number from 1 to 4096");
          const int count = std::stoi(std::string(t_.substr(i_, j - i_)));
          if (count < 1 || count > 4096) fail("the exponent must be a whole number from 1 to 4096");
          i_ = j;
          std::vector<JointDomain> rep;
          for (int c = 0; c < count; ++c) rep.insert(rep.end(), term.begin(), term.end());
          term = std::move(rep);
        }
      } else {
        term.push_back(letter());
      }
      if (out.size() + term.size() > 4096) fail("more than 4096 letters");
      out.insert(out.end(), term.begin(), term.end());
    }
  }
  JointDomain letter() {
    auto digit = [&]() {
      if (i_ >= t_.size() || t_[i_] < '0' || t_[i_] > '2') fail("expected a digit 0, 1 or 2");
      return t_[i_++] - '0';
    };
    if (k_ == 1) return JointDomain{digit()};
    if (t_[i_] != '[') fail("expected '[' (a letter of " + std::to_string(k_) + " contacts)");
    ++i_;
    JointDomain d;
    for (int c = 0; c < k_; ++c) d.push_back(digit());
    if (i_ >= t_.size() || t_[i_] != ']') fail("expected ']' after " + std::to_string(k_) + " digits");
    ++i_;
    return d;
  }

  std::string_view t_;
  int k_;
  std::size_t i_ = 0;
};

}  // namespace

std::string joint_word(const std::vector<JointDomain>& maps) {
  if (maps.empty()) return "";
  check_letters(maps);
  if (maps.front().size() == 1) {
    std::vector<int> one;
    for (const JointDomain& d : maps) one.push_back(d[0]);
    try {
      return Structure::from_maps(one).str();
    } catch (const InputError&) {  // a junction no periodic orbit has: written plainly
    }
  }
  // Each distinct letter stands for one character while the blocks are compressed.
  const std::vector<JointDomain> c = canonical(maps);
  std::map<JointDomain, char> code;
  std::map<char, std::string> text;
  const std::string symbols = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  std::string placeholder;
  bool plain = false;
  for (auto it = c.rbegin(); it != c.rend(); ++it) {
    auto [at, fresh] = code.emplace(*it, symbols[std::min(code.size(), symbols.size() - 1)]);
    if (fresh && code.size() > symbols.size()) plain = true;
    text[at->second] = joint_domain_text(*it);
    placeholder += at->second;
  }
  std::string out;
  if (plain) {
    for (auto it = c.rbegin(); it != c.rend(); ++it) out += joint_domain_text(*it);
    return out;
  }
  for (char ch : compress_word(placeholder)) out += text.count(ch) ? text[ch] : std::string(1, ch);
  return out;
}

std::string joint_describe(const std::vector<JointDomain>& maps, int periods) {
  return joint_word(maps) + ", N = " + std::to_string(periods);
}

std::vector<JointDomain> joint_parse(std::string_view text, int contacts) {
  if (contacts < 1) throw InputError("joint word: at least one contact");
  if (text.size() > 20000) throw InputError("joint word: longer than 20000 characters");
  std::vector<JointDomain> paper = Parser(text, contacts).run();
  std::reverse(paper.begin(), paper.end());  // the rightmost letter is applied first
  return paper;
}

bool same_joint_word(const std::vector<JointDomain>& a, const std::vector<JointDomain>& b) {
  return a.size() == b.size() && (a.empty() || canonical(a) == canonical(b));
}

}  // namespace stickslip
