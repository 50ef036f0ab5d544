// The figures' label placement (cli/plot_labels.cpp): labels that never overlap, in order, as
// close to their marks as the room allows; and log axes with enough labelled ticks.
#define BOOST_TEST_MODULE plot_labels
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>

#include "plot_labels.hpp"

using namespace stickslip::cli;

namespace {
// The ticks of a log_ticks script: the numbers of its "set xtics (...)" list.
std::vector<double> ticks_of(const std::string& script) {
  std::vector<double> out;
  const std::regex tick("\"[^\"]*\" ([0-9.e+-]+)");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), tick); it != std::sregex_iterator(); ++it) out.push_back(std::stod((*it)[1]));
  return out;
}

void check_spread(const std::vector<double>& at, const std::vector<double>& pos, double gap) {
  BOOST_REQUIRE_EQUAL(pos.size(), at.size());
  std::vector<std::size_t> order(at.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return at[a] < at[b]; });
  for (std::size_t i = 1; i < order.size(); ++i) BOOST_TEST(pos[order[i]] - pos[order[i - 1]] >= gap * (1 - 1e-12));
}
}  // namespace

// Fig. 13's crowded events (Table 1's boundaries near 0.6 and 2.38) on its log axis: the labels
// that overlapped before are now a label's height apart, in the order of their values.
BOOST_AUTO_TEST_CASE(fig13_event_labels_do_not_overlap) {
  const Axis x{0.536 / std::pow(90.33 / 0.536, 0.02), 90.33 * std::pow(90.33 / 0.536, 0.02), true};
  const std::vector<double> values{0.54201, 0.58874, 0.59874, 0.60905, 0.62869, 0.72565, 0.74839, 0.97375, 1.1575,
                                   1.6684, 2.3718, 2.3961, 3.54, 52.598, 80.21, 90.33};
  std::vector<double> at;
  for (double v : values) at.push_back(x.fraction(v));
  const double gap = 13.0 / 1155.0;
  BOOST_TEST(at[3] - at[2] < gap);  // they did overlap at their own places
  const std::vector<double> pos = spread_labels(at, gap);
  check_spread(at, pos, gap);
  for (double p : pos) BOOST_TEST((p >= 0.0 && p <= 1.0));
  // Labels with room keep their place: 52.598 and 80.21 are far from the rest.
  BOOST_TEST(std::abs(pos[13] - at[13]) < 1e-12);
  BOOST_TEST(std::abs(pos[14] - at[14]) < 1e-12);
}

// A pile of labels spreads about its centre: the least-squares positions keep the pile's mean.
BOOST_AUTO_TEST_CASE(a_pile_spreads_about_its_mean_and_random_marks_never_overlap) {
  const std::vector<double> at{0.5, 0.5, 0.5, 0.5};
  const std::vector<double> pos = spread_labels(at, 0.1);
  check_spread(at, pos, 0.1);
  BOOST_TEST(std::abs((pos[0] + pos[1] + pos[2] + pos[3]) / 4 - 0.5) < 1e-12);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> r(2 + trial % 30);
    for (double& v : r) v = U(gen);
    const std::vector<double> p = spread_labels(r, 0.02);
    check_spread(r, p, 0.02);
    if (r.size() * 0.02 <= 1.0)
      for (double v : p) BOOST_TEST((v >= -1e-12 && v <= 1.0 + 1e-12));
  }
}

// Region labels: of boxes given in order of preference, the kept ones never overlap, and each
// dropped one overlaps a kept one before it or leaves the frame.
BOOST_AUTO_TEST_CASE(kept_region_labels_never_overlap) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<LabelBox> boxes;
  for (int i = 0; i < 300; ++i) boxes.push_back({U(gen), U(gen), 0.02 + 0.08 * U(gen), 0.02});
  const std::vector<bool> keep = place_labels(boxes);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    bool blocked = !boxes[i].inside(0, 1, 0, 1);
    for (std::size_t j = 0; j < boxes.size(); ++j)
      if (j != i && keep[j] && keep[i]) BOOST_TEST(!boxes[i].overlaps(boxes[j]), i << " overlaps " << j);
    for (std::size_t j = 0; j < i; ++j) blocked = blocked || (keep[j] && boxes[i].overlaps(boxes[j]));
    BOOST_TEST(keep[i] == !blocked);
    kept += keep[i];
  }
  BOOST_TEST(kept > 20u);
}

// Log axes: the 21 branch's (3.54, 52.6) had one labelled tick (10); now 5, 10, 20, 50. Narrow
// ranges get every integer multiple, wide ones only the decades.
BOOST_AUTO_TEST_CASE(log_axes_have_readable_ticks) {
  BOOST_TEST(ticks_of(log_ticks("x", Axis{3.54, 52.6, true})) == (std::vector<double>{5, 10, 20, 50}), boost::test_tools::per_element());
  BOOST_TEST(ticks_of(log_ticks("x", Axis{0.5, 100, true})) == (std::vector<double>{0.5, 1, 2, 5, 10, 20, 50, 100}),
             boost::test_tools::per_element());
  BOOST_TEST(ticks_of(log_ticks("x", Axis{2.2, 9.5, true})) == (std::vector<double>{3, 4, 5, 6, 7, 8, 9}), boost::test_tools::per_element());
  BOOST_TEST(ticks_of(log_ticks("x", Axis{1e-3, 1e6, true})).size() == 10u);
  BOOST_TEST(log_ticks("x", Axis{0, 1, false}).empty());
  const Axis a{0.5, 100, true};
  BOOST_TEST(std::abs(a.value(a.fraction(7.3)) - 7.3) < 1e-12);
}
