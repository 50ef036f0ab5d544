// The engine's refusals end to end (issue 12, item 5): tolerances below what double precision can
// deliver exit 2 with one line naming the value and the floor.
#define BOOST_TEST_MODULE engine_cli
#include <boost/test/unit_test.hpp>

#include "cli_runner.hpp"

using namespace stickslip::testing;

namespace {
void expect_floor(const std::string& args, const char* value, const char* floor) {
  const Run r = run_cli(args);
  BOOST_TEST(r.status == 2, args << ": status " << r.status << ", stderr " << r.err);
  BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, args << ": " << r.err);
  BOOST_TEST(r.err.find(value) != std::string::npos, args << ": " << r.err);
  BOOST_TEST(r.err.find(floor) != std::string::npos, args << ": " << r.err);
}
}  // namespace

BOOST_AUTO_TEST_CASE(tolerances_below_the_floor_are_refused) {
  expect_floor("solve --structure 21 --tol 1e-16", "1e-16", "1e-14");
  expect_floor("continue --structure 201 --from 52.6 --tol 1e-15", "1e-15", "1e-13");
  expect_floor("atlas --from 0.536 --to 90.33 --tol 1e-20", "1e-20", "1e-13");
}

BOOST_AUTO_TEST_CASE(tolerances_at_the_floor_are_accepted) {
  const Run r = run_cli("continue --structure 201 --from 52.6 --tol 1e-13");
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(r.out.find("stick-vanishing at omega = 52.59774935") != std::string::npos, r.out);
}
