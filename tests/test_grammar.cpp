// The structure grammar: round trips of every structure the paper names, canonical rotations,
// junction checks, and every error case with its column.
#define BOOST_TEST_MODULE grammar
#include <boost/test/unit_test.hpp>
#include <algorithm>
#include <optional>

#include <random>

#include "stickslip/structure.hpp"
#include "stickslip/structure_powers.hpp"

using namespace stickslip;

namespace {
std::vector<int> maps_of(const char* text) { return Structure::parse(text).maps(); }

// The message of the ParseError (or InputError) thrown for `text`.
std::string error_of(const std::string& text) {
  try {
    Structure::parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
std::size_t column_of(const std::string& text) {
  try {
    Structure::parse(text);
  } catch (const ParseError& e) {
    return e.column();
  }
  return 9999;
}
}  // namespace

BOOST_AUTO_TEST_CASE(application_order_is_rightmost_first) {
  // ERRATA.md: P_{abc} = P_a ∘ P_b ∘ P_c; (02)^2 01 applies P1, P0, P2, P0, P2, P0.
  BOOST_TEST(maps_of("(02)^2 01") == (std::vector<int>{1, 0, 2, 0, 2, 0}));
  BOOST_TEST(maps_of("201") == (std::vector<int>{1, 0, 2}));
  BOOST_TEST(maps_of("2(01)^2") == (std::vector<int>{1, 0, 1, 0, 2}));
  BOOST_TEST(maps_of("(20)^3") == (std::vector<int>{0, 2, 0, 2, 0, 2}));
  BOOST_TEST(maps_of("P_{(02)^2 01}") == maps_of("020201"));
  BOOST_TEST(maps_of("P201") == maps_of("201"));
  BOOST_TEST(maps_of("P_21") == maps_of("21"));
  BOOST_TEST(maps_of(" ( 0 2 ) ^ 2  0 1 ") == maps_of("020201"));
  BOOST_TEST(maps_of("(02)^{2} 01") == maps_of("020201"));
  BOOST_TEST(maps_of("((20)^2 1)^2") == maps_of("2020120201"));
  BOOST_TEST(maps_of("2^3 0").size() == 4u);
}

BOOST_AUTO_TEST_CASE(every_structure_the_paper_names_round_trips) {
  // Table 1, Table 2, Sections 5-6: printed in canonical compressed form, and parsed back.
  const std::vector<std::pair<std::string, std::string>> named = {
      {"20", "20"},           {"201", "201"},           {"21", "21"},         {"2(01)^2", "2(01)^2"},
      {"0201", "0201"},       {"(02)^2 01", "(02)^2 01"}, {"(20)^2", "(20)^2"}, {"(20)^3", "(20)^3"},
      {"2010", "0201"},       {"201020", "(02)^2 01"},  {"2101", "2101"},     {"22010", "02201"},
      {"02201", "02201"},     {"(02)^2", "(20)^2"},     {"120", "201"},       {"012", "201"},
      {"12", "21"},           {"20101", "2(01)^2"},     {"01201", "2(01)^2"}, {"(20)^6", "(20)^6"}};
  for (const auto& [text, canonical] : named) {
    const Structure s = Structure::parse(text);
    BOOST_TEST(s.str() == canonical, text);
    const Structure back = Structure::parse(s.str());
    BOOST_TEST((back == s), text);
    BOOST_TEST(back.str() == s.str(), text);
    BOOST_TEST(compress_word(back.word()) == s.str(), text);  // the canonical rotation prints itself
  }
}

BOOST_AUTO_TEST_CASE(compression_writes_repeated_blocks_as_powers) {
  BOOST_TEST(compress_word("020201") == "(02)^2 01");
  BOOST_TEST(compress_word("20101") == "2(01)^2");
  BOOST_TEST(compress_word("202020") == "(20)^3");
  BOOST_TEST(compress_word("2020120201") == "((20)^2 1)^2");
  BOOST_TEST(compress_word("22010") == "22010");  // a grazing's doubled digit stays written out
  BOOST_TEST(compress_word(std::string(402, '0').replace(0, 402, [] {
               std::string w;
               for (int i = 0; i < 201; ++i) w += "20";
               return w;
             }())) == "(20)^201");
  // Every compressed word expands back to itself.
  for (const char* w : {"020201", "2020120201", "21212121", "0201020102010201", "2010201"})
    BOOST_TEST(expand_structure_text(compress_word(w)) == w);
}

BOOST_AUTO_TEST_CASE(rotations_and_equality) {
  const Structure a = Structure::parse("201"), b = Structure::parse("120"), c = Structure::parse("012");
  BOOST_TEST((a == b));
  BOOST_TEST((a == c));
  BOOST_TEST(!a.same_rotation(b));
  BOOST_TEST(a.rotations().size() == 3u);
  BOOST_TEST(Structure::parse("(20)^2").rotations().size() == 2u);  // 2020 and 0202
  BOOST_TEST(!(Structure::parse("201") == Structure::parse("21")));
  BOOST_TEST(!(Structure::parse("201", 1) == Structure::parse("201", 2)));  // N counts
  const Structure s = Structure::parse("201020");
  const Structure k = s.canonical();
  for (std::size_t j = 0; j < s.size(); ++j) BOOST_TEST(k.maps()[j] == s.maps()[(j + s.canonical_offset()) % s.size()]);
  BOOST_TEST(Structure::parse("2(01)^2", 1).describe() == "2(01)^2, N = 1");
}

// The linear-time canonical offset against the definition: the smallest offset whose rotation is
// least in the order P1 < P0 < P2, found by comparing every rotation.
BOOST_AUTO_TEST_CASE(canonical_offset_is_the_smallest_least_rotation) {
  const auto rank = [](int m) { return m == 1 ? 0 : (m == 0 ? 1 : 2); };
  const auto brute = [&](const std::vector<int>& w) {
    const std::size_t n = w.size();
    std::size_t best = 0;
    for (std::size_t r = 1; r < n; ++r)
      for (std::size_t k = 0; k < n; ++k) {
        const int a = rank(w[(r + k) % n]), b = rank(w[(best + k) % n]);
        if (a != b) {
          if (a < b) best = r;
          break;
        }
      }
    return best;
  };
  std::mt19937 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = 1 + rng() % 12;
    std::vector<int> w(n);
    for (int& m : w) m = static_cast<int>(rng() % 3);
    if (trial % 3 == 0) {  // powers of short words, where many rotations are equal
      const std::size_t p = 1 + rng() % 3;
      for (std::size_t k = p; k < n; ++k) w[k] = w[k % p];
    }
    try {
      const Structure s = Structure::from_maps(w);
      BOOST_TEST(s.canonical_offset() == brute(w), "word of " << n << " maps, trial " << trial);
      ++checked;
    } catch (const InputError&) {  // sticks in a row: not a structure
    }
  }
  BOOST_TEST(checked > 1000);
  // The 4040-map power that took the quadratic search 2 s under the fuzzer's sanitizers.
  BOOST_TEST(Structure::parse("2^4040").canonical_offset() == 0u);
  BOOST_TEST(Structure::parse("(02)^2020").canonical_offset() == 1u);  // maps 2,0,2,0,...: the least rotation starts at a P0
}

// The canonical rotation is the first least one in the order P1 < P0 < P2: against every
// rotation written out and compared, for every valid word of up to 9 maps, and on long periodic
// words (whose n² comparison once made the parser's fuzzer time out).
BOOST_AUTO_TEST_CASE(canonical_offset_is_the_first_least_rotation) {
  auto ranks = [](const std::vector<int>& m, std::size_t r) {
    std::vector<int> v;
    for (std::size_t k = 0; k < m.size(); ++k) {
      const int x = m[(r + k) % m.size()];
      v.push_back(x == 1 ? 0 : (x == 0 ? 1 : 2));
    }
    return v;
  };
  int words = 0;
  for (std::size_t n = 1; n <= 9; ++n) {
    std::size_t total = 1;
    for (std::size_t k = 0; k < n; ++k) total *= 3;
    for (std::size_t code = 0; code < total; ++code) {
      std::vector<int> m(n);
      for (std::size_t k = 0, c = code; k < n; ++k, c /= 3) m[k] = static_cast<int>(c % 3);
      std::optional<Structure> s;
      try {
        s = Structure::from_maps(m);
      } catch (const InputError&) {
        continue;  // no orbit's word
      }
      std::size_t best = 0;
      for (std::size_t r = 1; r < n; ++r)
        if (ranks(m, r) < ranks(m, best)) best = r;
      BOOST_TEST(s->canonical_offset() == best);
      ++words;
    }
  }
  BOOST_TEST(words > 1000);
  // (02)^2001: every rotation starting on P0 is least (P0 < P2); the first is the first P0.
  const Structure p = Structure::parse("(02)^2001");
  const auto& m = p.maps();
  const std::size_t first_stick = static_cast<std::size_t>(std::find(m.begin(), m.end(), 0) - m.begin());
  BOOST_TEST(p.canonical_offset() == first_stick);
}

BOOST_AUTO_TEST_CASE(junctions_no_orbit_can_have_are_rejected) {
  BOOST_TEST(error_of("00").find("sticks only") != std::string::npos);
  BOOST_TEST(error_of("0").find("sticks only") != std::string::npos);
  BOOST_TEST(error_of("2001").find("cannot be followed by another stick") != std::string::npos);
  BOOST_TEST(error_of("0120").find("cannot be followed by another stick") != std::string::npos);  // cyclic: 0 ... 0
  // 11 and 22 are accepted only as grazing structures, and say so.
  BOOST_TEST(Structure::parse("22010").is_grazing());
  BOOST_TEST(Structure::parse("2").is_grazing());
  BOOST_TEST(!Structure::parse("0201").is_grazing());
  BOOST_CHECK_THROW(Structure::from_maps({1, 3}), InputError);
  BOOST_CHECK_THROW(Structure::parse("21", 0), InputError);
}

BOOST_AUTO_TEST_CASE(errors_name_the_text_and_the_column) {
  BOOST_TEST(error_of("(02)^2 0x1") == "structure \"(02)^2 0x1\": unexpected 'x' at column 9");
  BOOST_TEST(column_of("(02)^2 0x1") == 9u);
  BOOST_TEST(error_of("(02").find("unbalanced parentheses") != std::string::npos);
  BOOST_TEST(column_of("(02") == 4u);
  BOOST_TEST(error_of("02)").find("unbalanced parentheses: ')' at column 3") != std::string::npos);
  BOOST_TEST(error_of("((02)").find("unbalanced") != std::string::npos);
  BOOST_TEST(error_of("(02)^0").find("exponent at column 6 must be a whole number from 1") != std::string::npos);
  BOOST_TEST(error_of("(02)^").find("exponent at column 6") != std::string::npos);
  BOOST_TEST(error_of("(02)^x").find("exponent") != std::string::npos);
  BOOST_TEST(error_of("(20)^k").find("symbolic exponent 'k' at column 6 names a family") != std::string::npos);
  BOOST_TEST(error_of("(02)^99999999999").find("exponent at column 6") != std::string::npos);
  BOOST_TEST(error_of("").find("empty") != std::string::npos);
  BOOST_TEST(error_of("   ").find("empty") != std::string::npos);
  BOOST_TEST(error_of("P_{}").find("empty") != std::string::npos);
  BOOST_TEST(error_of("()").find("empty group") != std::string::npos);
  BOOST_TEST(column_of("()") == 1u);  // the column the message names
  BOOST_TEST(error_of("()").find("column 1") != std::string::npos);
  BOOST_TEST(error_of("3").find("unexpected '3' at column 1") != std::string::npos);
  BOOST_TEST(error_of("P_{201").find("'}'") != std::string::npos);
  BOOST_TEST(error_of("P_201}").find("unexpected '}' at column 6") != std::string::npos);
  BOOST_TEST(error_of("2 1 x").find("column 5") != std::string::npos);
  // Limits: the text length and the expanded length.
  BOOST_TEST(error_of(std::string(2000, '2')).find("longer than 1024 characters") != std::string::npos);
  BOOST_TEST(error_of("(20)^3000").find("more than 4096 maps") != std::string::npos);
  BOOST_TEST(error_of("((20)^100)^100").find("more than 4096 maps") != std::string::npos);
  BOOST_TEST(error_of(std::string(500, '(') + "2" + std::string(500, ')')).find("(no error)") != std::string::npos);
}

// Issue 26, item 6: a word w^k with N divisible by k is (w, N/k) repeated; the counts are those
// dividing both the number of primitive blocks and N, and the root keeps the rotation.
BOOST_AUTO_TEST_CASE(a_repeated_structure_has_its_root) {
  using V = std::vector<std::size_t>;
  BOOST_TEST((structure_powers(Structure::parse("(201)^8", 8)) == V{8, 4, 2}));
  BOOST_TEST((structure_powers(Structure::parse("(201)^4", 6)) == V{2}));
  BOOST_TEST((structure_powers(Structure::parse("(201)^2", 1)).empty()));  // N = 1 cannot be shared
  BOOST_TEST((structure_powers(Structure::parse("20(201)^7", 8)).empty()));
  BOOST_TEST((structure_powers(Structure::parse("(02)^2 01", 2)).empty()));
  BOOST_TEST((structure_powers(Structure::parse("((20)^2)^2", 4)) == V{4, 2}));  // (20)^4: four blocks of 20
  BOOST_TEST(structure_root(Structure::parse("(201)^8", 8), 4).describe() == "(201)^2, N = 2");
  BOOST_TEST(structure_root(Structure::parse("(201)^8", 8), 8).describe() == "201, N = 1");
  // The first maps of this rotation: 012012 (paper order 210210) gives 012, i.e. 210.
  const Structure r = structure_root(Structure::parse("210210", 2), 2);
  BOOST_TEST(r.word() == "210");
  BOOST_TEST(r.periods() == 1);
  BOOST_TEST(structure_root(Structure::parse("201"), 1).describe() == "201, N = 1");
  BOOST_CHECK_THROW(structure_root(Structure::parse("(201)^2", 1), 2), InputError);
  BOOST_CHECK_THROW(structure_root(Structure::parse("(201)^4", 6), 4), InputError);
}
