#include "stickslip/grammar.hpp"

#include <boost/spirit/home/x3.hpp>
#include <cctype>
#include <cstdio>
#include <map>
#include <vector>

namespace stickslip {

namespace x3 = boost::spirit::x3;

ParseError::ParseError(std::string text, std::size_t column, const std::string& reason)
    : InputError("structure \"" + text + "\": " + reason), text_(std::move(text)), column_(column) {}

namespace {

// The expanded word of every rule is its attribute; powers repeat it, bounded by the map limit.
struct TooLong {};

std::string repeat(const std::string& s, unsigned k) {
  if (s.size() * static_cast<unsigned long long>(k) > kMaxStructureMaps) throw TooLong{};
  std::string out;
  out.reserve(s.size() * k);
  for (unsigned i = 0; i < k; ++i) out += s;
  return out;
}

struct exponent_class;
struct word_class;
struct group_class;

const x3::rule<exponent_class, unsigned> exponent = "exponent";
const x3::rule<word_class, std::string> word = "word";
const x3::rule<group_class, std::string> group = "group";

// A whole number ≥ 1 that fits the map limit.
const auto positive = x3::uint_[([](auto& ctx) {
  const unsigned v = x3::_attr(ctx);
  x3::_pass(ctx) = (v >= 1 && v <= kMaxStructureMaps);
  x3::_val(ctx) = v;
})];
const auto exponent_def = x3::lexeme[positive | ('{' > positive > '}')];
const x3::rule<struct digit_class, std::string> digit = "digit";
const auto digit_def = x3::char_("012")[([](auto& ctx) { x3::_val(ctx) = std::string(1, x3::_attr(ctx)); })];
const x3::rule<struct atom_class, std::string> atom = "atom";
const auto copy = [](auto& ctx) { x3::_val(ctx) = x3::_attr(ctx); };
const auto atom_def = digit[copy] | group[copy];
const auto group_def = ('(' > word > ')')[copy];
const x3::rule<struct term_class, std::string> term = "term";
const auto term_def = (atom >> -('^' > exponent))[([](auto& ctx) {
  const auto& attr = x3::_attr(ctx);
  const std::string& s = boost::fusion::at_c<0>(attr);
  const boost::optional<unsigned>& k = boost::fusion::at_c<1>(attr);
  x3::_val(ctx) = k ? repeat(s, *k) : s;
})];
const auto word_def = (+term)[([](auto& ctx) {
  std::string out;
  for (const std::string& s : x3::_attr(ctx)) {
    if (out.size() + s.size() > kMaxStructureMaps) throw TooLong{};
    out += s;
  }
  x3::_val(ctx) = std::move(out);
})];
BOOST_SPIRIT_DEFINE(exponent, word, group, digit, atom, term)

const auto wrapped = -(x3::lit('P') >> -x3::lit('_')) >> (('{' > word > '}') | word);

}  // namespace

std::string expand_structure_text(std::string_view text) {
  const std::string t(text);
  if (t.size() > kMaxStructureText)
    throw ParseError(t.substr(0, 40) + "...", 0,
                     "longer than " + std::to_string(kMaxStructureText) + " characters");
  auto column = [&](std::string::const_iterator it) { return static_cast<std::size_t>(it - t.begin()) + 1; };
  // `close_expected`: the parser expected the ')' found there (x3 names what it expected by the
  // parser's name, so the flag, not the words of the reason, says so).
  auto unexpected = [&](std::string::const_iterator it, const std::string& reason, bool close_expected = false) {
    if (it == t.end()) throw ParseError(t, column(it), reason + " at the end (column " + std::to_string(column(it)) + ")");
    const char c = *it;
    if (c == ')' && !close_expected)
      throw ParseError(t, column(it), "unbalanced parentheses: ')' at column " + std::to_string(column(it)) + " has no '('");
    throw ParseError(t, column(it), std::string("unexpected '") + c + "' at column " + std::to_string(column(it)));
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    if (c >= 0x80 || (c < 0x20 && !std::isspace(c)) || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      std::string shown;
      for (char ch : t) shown += (static_cast<unsigned char>(ch) >= 0x20 && static_cast<unsigned char>(ch) < 0x7f) ? ch : '?';
      throw ParseError(shown, i + 1, std::string("unexpected byte ") + hex + " at column " + std::to_string(i + 1));
    }
  }
  std::string first_nonspace;
  for (char c : t)
    if (!std::isspace(static_cast<unsigned char>(c))) first_nonspace += c;
  if (first_nonspace.empty() || first_nonspace == "P" || first_nonspace == "P_" || first_nonspace == "P_{}" ||
      first_nonspace == "P{}" || first_nonspace == "{}")
    throw ParseError(t, 0, "empty: a structure needs at least one map digit 0, 1 or 2");

  std::string out;
  auto it = t.cbegin();
  try {
    const bool ok = x3::phrase_parse(it, t.cend(), wrapped, x3::space, out);
    if (!ok || it != t.cend()) unexpected(it, "expected a map digit 0, 1 or 2 or '('");
  } catch (const x3::expectation_failure<std::string::const_iterator>& e) {
    const auto at = e.where();
    const std::string which = e.which();
    if (which == "exponent") {
      if (at != t.end() && std::isalpha(static_cast<unsigned char>(*at)))
        throw ParseError(t, column(at), std::string("symbolic exponent '") + *at + "' at column " +
                                            std::to_string(column(at)) + " names a family; give a whole number");
      throw ParseError(t, column(at), "the exponent at column " + std::to_string(column(at)) +
                                          " must be a whole number from 1 to " + std::to_string(kMaxStructureMaps));
    }
    if (which == "')'" && at == t.end())
      throw ParseError(t, column(at), "unbalanced parentheses: ')' expected at the end (column " +
                                          std::to_string(column(at)) + ")");
    if (which == "word" && at != t.end() && *at == ')')
      throw ParseError(t, column(at) - 1, "empty group '()' at column " + std::to_string(column(at) - 1));
    unexpected(at, "expected " + which, which == "')'");
  } catch (const TooLong&) {
    throw ParseError(t, 0, "expands to more than " + std::to_string(kMaxStructureMaps) + " maps");
  }
  return out;
}

namespace {

// Fewest map digits written for word[begin, end), exponents not counted; sub-blocks memoised.
class Compressor {
 public:
  explicit Compressor(std::string_view w) : w_(w) {}

  struct Best {
    std::string text;
    std::size_t digits = 0;
  };

  Best run(std::size_t begin, std::size_t end) {
    const auto key = std::make_pair(begin, end);
    if (auto f = memo_.find(key); f != memo_.end()) return f->second;
    const std::size_t n = end - begin;
    std::vector<Best> best(n + 1);
    for (std::size_t i = n; i-- > 0;) {
      best[i] = {std::string(1, w_[begin + i]) + best[i + 1].text, best[i + 1].digits + 1};  // a literal
      for (std::size_t L = 2; 2 * L <= n - i; ++L) {
        std::size_t k = 1;
        while (i + (k + 1) * L <= n && w_.compare(begin + i + k * L, L, w_, begin + i, L) == 0) ++k;
        if (k < 2) continue;
        const Best inner = run(begin + i, begin + i + L);
        const Best& rest = best[i + k * L];
        Best power{"(" + inner.text + ")^" + std::to_string(k) + (rest.text.empty() ? "" : " ") + rest.text,
                   inner.digits + rest.digits};
        // Fewest digits, then the shortest text, then the power that starts here.
        const bool literal_here = best[i].text[0] != '(';
        if (power.digits < best[i].digits ||
            (power.digits == best[i].digits && (power.text.size() < best[i].text.size() ||
                                                (power.text.size() == best[i].text.size() && literal_here))))
          best[i] = std::move(power);
      }
    }
    return memo_[key] = best[0];
  }

 private:
  std::string_view w_;
  std::map<std::pair<std::size_t, std::size_t>, Best> memo_;
};

}  // namespace

std::string compress_word(std::string_view word) {
  if (word.size() <= 48) return Compressor(word).run(0, word.size()).text;
  // Long words (families such as (20)^k): a whole power of its shortest period, else plain.
  const std::size_t n = word.size();
  for (std::size_t p = 2; p <= n / 2; ++p) {
    if (n % p) continue;
    bool power = true;
    for (std::size_t i = p; i < n && power; ++i) power = word[i] == word[i - p];
    if (power) return "(" + compress_word(word.substr(0, p)) + ")^" + std::to_string(n / p);
  }
  return std::string(word);
}

}  // namespace stickslip
