// The figures' text and legends: structure labels braced (cli/plot_text.cpp), legends in the
// structure order with entries only for what is drawn, Greek letters as Unicode in every format,
// and the atlas's figure options (--format, --no-sweep, --sweep-points, --lambda-range). The
// end-to-end cases read the gnuplot scripts that --keep-plot-data keeps, and the files drawn.
#define BOOST_TEST_MODULE figures
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "plot_text.hpp"
#include "stickslip/structure.hpp"

using namespace stickslip;
using namespace stickslip::cli;
using stickslip::testing::run_cli;
using stickslip::testing::slurp;
using stickslip::testing::temp_name;
namespace fs = std::filesystem;

namespace {
// The legend titles of a gnuplot script's plot clauses, in order ("t \"...\"" only: '' is none).
std::vector<std::string> legend_titles(const std::string& script) {
  std::vector<std::string> out;
  const std::regex title("t \"((?:[^\"\\\\]|\\\\.)*)\"");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), title); it != std::sregex_iterator(); ++it) out.push_back((*it)[1]);
  return out;
}

// The first plot line of a script (one panel).
std::string first_plot(const std::string& script) {
  const std::size_t at = script.find("\nplot ");
  return script.substr(at + 1, script.find('\n', at + 1) - at - 1);
}
}  // namespace

BOOST_AUTO_TEST_CASE(exponents_are_braced_and_n_written) {
  BOOST_TEST(structure_text("(20)^11") == "(20)^{11}");
  BOOST_TEST(structure_text("(02)^2 01") == "(02)^{2} 01");
  BOOST_TEST(structure_text("2(01)^2", 3) == "2(01)^{2} (N = 3)");
  BOOST_TEST(structure_text(Structure::parse("(20)^11", 11)) == "(20)^{11} (N = 11)");
  BOOST_TEST(structure_text("201") == "201");
  BOOST_TEST(enhanced_escape("a_b^c{d}") == "a\\_b\\^c\\{d\\}");
}

BOOST_AUTO_TEST_CASE(legends_follow_the_structure_order) {
  // Lexically "(20)^11" < "(20)^2" and "201" < "21"; in the structure order the shorter first.
  BOOST_TEST(structure_before(Structure::parse("(20)^2"), Structure::parse("(20)^11")));
  BOOST_TEST(!structure_before(Structure::parse("(20)^11"), Structure::parse("(20)^2")));
  BOOST_TEST(structure_before(Structure::parse("21"), Structure::parse("201")));
  BOOST_TEST(structure_before(Structure::parse("20", 1), Structure::parse("20", 2)));
}

BOOST_AUTO_TEST_CASE(parameters_are_written_as_the_paper_does) {
  BOOST_TEST(param_text("omega") == "Ω");
  BOOST_TEST(param_text("delta") == "δ");
  BOOST_TEST(param_text("A0") == "A_0");
  BOOST_TEST(param_text("vs") == "v_s");
  BOOST_TEST(param_text("contact1.V") == "contact1.V");
}

// The default scene's atlas over a window with (02)^2 01, 0201 and 201 (Table 1), drawn as SVG.
BOOST_AUTO_TEST_CASE(atlas_figures_label_and_legend_what_they_draw) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  const auto r = run_cli("atlas --from 0.7 --to 3 --plot " + dir.string() + " --format svg --sweep-points 60 --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  for (const char* fig : {"fig12", "fig13", "fig14"}) {
    BOOST_TEST_CONTEXT(fig) {
      const std::string script = slurp(kept / fig / "plot.gp"), svg = slurp(dir / (std::string(fig) + ".svg"));
      BOOST_TEST(!svg.empty());
      BOOST_TEST(script.find("/Symbol") == std::string::npos);  // no Symbol font: SVG viewers lose it
      BOOST_TEST(svg.find("Ω") != std::string::npos);           // the axis as Unicode text
      // Every exponent of a legend entry braced; the structures in the structure order.
      std::vector<Structure> order;
      for (const std::string& t : legend_titles(first_plot(script))) {
        BOOST_TEST(!std::regex_search(t, std::regex("\\^[^{]")), t);
        const std::string plain = std::regex_replace(std::regex_replace(t, std::regex("\\^\\{([0-9]+)\\}"), "^$1"), std::regex(" \\(N = [0-9]+\\)"), "");
        try {
          order.push_back(Structure::parse(plain));
        } catch (const std::exception&) {  // a line-code entry ("stable", "SB (sliding)")
        }
      }
      BOOST_TEST(order.size() >= 3u);
      for (std::size_t i = 1; i < order.size(); ++i) BOOST_TEST(!structure_before(order[i], order[i - 1]));
      // "unstable" only where a dashed branch stretch is drawn; "branch end" only where circles are.
      const std::string plot = first_plot(script);
      const bool dashed = std::regex_search(plot, std::regex("\\.dat' u 1:2 w l lw [0-9.]+ dt 2"));
      BOOST_TEST((plot.find("'unstable'") != std::string::npos) == dashed);
      BOOST_TEST((plot.find("'branch end'") != std::string::npos) == (plot.find("'ends.dat'") != std::string::npos));
    }
  }
  fs::remove_all(dir);
  fs::remove_all(kept);
}

BOOST_AUTO_TEST_CASE(atlas_figures_in_the_format_asked_and_without_the_sweep) {
  const fs::path dir = temp_name("figs");
  const auto r = run_cli("atlas --from 2 --to 3 --plot " + dir.string() + " --format pdf --no-sweep");
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  BOOST_TEST(!fs::exists(dir / "fig12.pdf"));
  for (const char* fig : {"fig13.pdf", "fig14.pdf"}) BOOST_TEST(slurp(dir / fig).rfind("%PDF", 0) == 0u, fig);
  BOOST_TEST(!fs::exists(dir / "fig13.png"));
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(bad_figure_options_are_refused) {
  for (const std::string& args : {std::string("--format jpg"), std::string("--lambda-range 3,1"), std::string("--sweep-points 1"),
                                  std::string("--lambda-range nan,1")}) {
    const auto r = run_cli("atlas --from 2 --to 3 " + args);
    BOOST_TEST(r.status == 2, args);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, r.err);
    BOOST_TEST(r.err.find(args.substr(0, args.find(' '))) != std::string::npos, r.err);
  }
}
