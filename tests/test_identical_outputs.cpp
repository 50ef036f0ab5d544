// The engine's outputs on the paper's scene against the files of tests/reference/engine/ (README
// there: produced before the one-engine refactor, and since changed only where an output was
// wrong, each change shown right by an independent route): the atlas of the default scene and
// the Table 1 comparison (numbers within 1e-12 relative), and the four region maps of the guide
// (curves as point sets, below).
#define BOOST_TEST_MODULE identical_outputs
#include <boost/test/unit_test.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "engine_outputs.hpp"

using namespace stickslip;
using stickslip::testing::first_difference;
using stickslip::testing::slurp;

namespace {
const std::filesystem::path kDir = std::filesystem::path(STICKSLIP_REFERENCE_DIR) / "engine";
}

BOOST_AUTO_TEST_CASE(atlas_of_the_default_scene) {
  const std::string now = testing::atlas_text(map_range(Parameters::paper(), {0.536, 90.33}));
  const std::string diff = first_difference(slurp(kDir / "atlas-default.csv"), now);
  BOOST_TEST(diff.empty(), "atlas-default.csv: " << diff);
}

BOOST_AUTO_TEST_CASE(table1_comparison) {
  const auto out = std::filesystem::temp_directory_path() / ("stickslip-table1-" + std::to_string(::getpid()) + ".md");
  const testing::Run r = testing::run_cli("atlas --from 0.536 --to 90.33 --compare " STICKSLIP_REFERENCE_DIR
                                          "/table1.csv --markdown " + out.string());
  BOOST_TEST(r.status == 0, r.err);
  const std::string diff = first_difference(slurp(kDir / "table1-comparison.md"), slurp(out));
  std::filesystem::remove(out);
  BOOST_TEST(diff.empty(), "table1-comparison.md: " << diff);
}

// The curves as sets of points on the converged curves, so that a tolerance-level shift of a
// located event (which moves the points that follow it along the curve) is not a difference, but
// a curve that goes elsewhere, ends elsewhere or meets another event is: each reference point lies
// on a curve of the map within 1e-8 (the curves are corrected to a scaled residual of 1e-10, which
// places their points to about 1e-9), codimension-two points within 1e-8 (or their brackets) with
// the same kinds; every curve of the map is in the files and every curve of the files in the map;
// and the labels (region_map_differs).
BOOST_AUTO_TEST_CASE(region_maps_of_the_guide, *boost::unit_test::label("slow")) {
  for (const auto& [name, w] : testing::guide_windows()) {
    const RegionMap m = testing::guide_map(w);
    const std::string base = std::string("regions-") + name;
    const std::string diff = testing::region_map_differs(m, testing::parse_curves(slurp(kDir / (base + "-curves.csv"))),
                                                         slurp(kDir / (base + "-labels.csv")), 1e-8);
    BOOST_TEST(diff.empty(), base << ":" << diff);
  }
}
