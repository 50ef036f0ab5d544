// The figures' text and legends: structure labels braced (cli/plot_text.cpp), legends in the
// structure order with entries only for what is drawn, Greek letters as Unicode in every format,
// and the atlas's figure options (--format, --no-sweep, --sweep-points, --lambda-range). The
// end-to-end cases read the gnuplot scripts that --keep-plot-data keeps, and the files drawn.
#define BOOST_TEST_MODULE figures
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "plot.hpp"
#include "plot_text.hpp"
#include "structure_colours.hpp"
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

// Sharma, Wu & Dalal (2005), Table 1: CIEDE2000 test pairs and their published distances; and
// the sRGB route: black to white is L* 0 to 100.
BOOST_AUTO_TEST_CASE(colour_distance_is_a_distance) {
  BOOST_TEST(ciede2000({50.0, 2.6772, -79.7751}, {50.0, 0.0, -82.7485}) == 2.0425, boost::test_tools::tolerance(1e-4));   // pair 1
  BOOST_TEST(ciede2000({50.0, 0.0, 0.0}, {50.0, -1.0, 2.0}) == 2.3669, boost::test_tools::tolerance(1e-4));               // pair 7
  BOOST_TEST(ciede2000({50.0, 2.5, 0.0}, {73.0, 25.0, -18.0}) == 27.1492, boost::test_tools::tolerance(1e-4));            // pair 17
  BOOST_TEST(ciede2000({60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}) == 1.2644, boost::test_tools::tolerance(1e-3));  // pair 25
  BOOST_TEST(colour_distance(0x1177bb, 0x1177bb) == 0.0);
  BOOST_TEST(colour_distance(0x1177bb, 0x990000) == colour_distance(0x990000, 0x1177bb), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(colour_distance(0x000000, 0xffffff) == 100.0, boost::test_tools::tolerance(1e-3));  // L* 0 to 100
  BOOST_TEST(colour_distance(0x808080, 0x818181) < 1.0);
  // Red and green, told apart as seen, come close for a deuteranope.
  BOOST_TEST(deuteranope_distance(0xcc3333, 0x559933) < 0.5 * colour_distance(0xcc3333, 0x559933));
}

// The paper's structures and ten others in one figure (all 24 colours in use): every pair at
// least kMinDistance apart as lines (seen and for a deuteranope) and as fills; the paper's
// fourteen at the palette's measured bounds.
BOOST_AUTO_TEST_CASE(no_two_structures_of_a_figure_share_a_colour) {
  const std::vector<std::string> paper{"21", "201", "20", "2(01)^2", "0201", "(02)^2 01", "(20)^2", "(20)^3", "2101",
                                       "(02)^2 (01)^2", "(02)^3 01", "02(01)^2", "(20)^4", "2(01)^3"};
  std::vector<std::string> all = paper;
  for (int k = 5; k <= 14; ++k) all.push_back("(20)^" + std::to_string(k));
  StructureColours colours;
  std::vector<unsigned> rgb;
  for (const std::string& s : all) rgb.push_back(colours.rgb(s));
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      BOOST_TEST_CONTEXT(all[i] << " vs " << all[j]) {
        const double seen = colour_distance(rgb[i], rgb[j]), deut = deuteranope_distance(rgb[i], rgb[j]);
        const double fills = colour_distance(fill_of(rgb[i]), fill_of(rgb[j]));
        BOOST_TEST(std::min({seen, deut, fills}) >= StructureColours::kMinDistance);
        if (i < paper.size()) BOOST_TEST((seen >= 14.5 && deut >= 8.5 && fills >= 10.5));
      }
    }
  // The issue's pairs: 201 / (20)^6 / (20)^7 (once all blues) and 0201 / (20)^8 / (20)^4.
  for (const auto& [a, b] : {std::pair{"201", "(20)^6"}, {"201", "(20)^7"}, {"(20)^6", "(20)^7"}, {"0201", "(20)^8"}, {"0201", "(20)^4"},
                             {"(20)^8", "(20)^4"}, {"21", "(02)^3 (01)^2"}, {"20", "(20)^3"}}) {
    StructureColours figure;
    const unsigned first = figure.rgb(a), second = figure.rgb(b);  // asked in this order (a figure's order decides)
    BOOST_TEST(colour_distance(first, second) >= 20.0, a << " vs " << b);
  }
}

// A region of coexisting orbits, or of an N-fold orbit, is not drawn in the colour of its first
// structure: 0201 and "0201 or 201", (02)^2 01 and its N = 2 orbit border each other in the
// Stribeck region map of the guide (bifurcations.png).
BOOST_AUTO_TEST_CASE(coexistence_regions_have_colours_of_their_own) {
  StructureColours colours;
  const std::vector<std::string> keys{"0201, N = 1", "201, N = 1", "0201, N = 1 or 201, N = 1", "(02)^2 01, N = 1",
                                      "(02)^2 01, N = 1 or (02)^3 01, N = 3", "(02)^2 01, N = 1 or (02)^2 01, N = 2", "(02)^2 01, N = 2"};
  std::vector<unsigned> rgb;
  for (const std::string& k : keys) rgb.push_back(region_fill(colours, k));
  BOOST_TEST(rgb[0] == fill_of(colours.rgb("0201")));  // one structure: its own colour, N aside
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      BOOST_TEST(colour_distance(rgb[i], rgb[j]) >= StructureColours::kMinDistance, keys[i] << " vs " << keys[j]);
}

// The guide's Stribeck region map (bifurcations.png) has 17 fills, most of them coexistence and
// N-fold regions: with the figure's entries known first (prepare), all stay kMinDistance apart,
// which the 10 colours left by the paper's fixed slots cannot do.
BOOST_AUTO_TEST_CASE(a_region_map_of_many_entries_keeps_its_fills_apart) {
  const std::vector<std::string> labels{
      "021, N = 1 or 201, N = 1", "201, N = 1", "0201, N = 1", "0201, N = 1 or 201, N = 1", "2(01)^2, N = 1 or 201, N = 1",
      "(02)^2 01, N = 1", "(02)^2 01, N = 1 or (02)^2 01, N = 2", "(02)^2 01, N = 1 or (02)^3 01, N = 3",
      "(02)^2 01, N = 1 or 02(0201)^2, N = 2", "(02)^2 01, N = 2", "(02)^2 01, N = 2 or (02)^3 01, N = 3", "(02)^3 01, N = 3",
      "02(0201)^2, N = 2", "02(0201)^2, N = 2 or 0201, N = 1", "((02)^2 01)^2, N = 2", "02(0201)^3, N = 4", "02(0201)^5, N = 6"};
  std::vector<std::string> names;
  for (const std::string& l : labels) names.push_back(region_colour_name(l));
  StructureColours colours;
  colours.prepare(names);
  std::vector<std::pair<unsigned, std::string>> fills;
  for (const std::string& l : labels) fills.emplace_back(region_fill(colours, l), l);
  for (std::size_t i = 0; i < fills.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      BOOST_TEST(colour_distance(fills[i].first, fills[j].first) >= StructureColours::kMinDistance, fills[i].second << " vs " << fills[j].second);
  StructureColours paper;  // the paper's structures keep their colours in a prepared figure
  BOOST_TEST(region_fill(colours, "0201, N = 1") == region_fill(paper, "0201, N = 1"));
  BOOST_TEST(region_fill(colours, "201, N = 1") == region_fill(paper, "201, N = 1"));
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
      const bool dashed = std::regex_search(script, std::regex("\\.dat' u 1:[0-9] w l lw [0-9.]+ dt 2"));
      BOOST_TEST((script.find("'unstable'") != std::string::npos) == dashed);
      BOOST_TEST((script.find("'branch end'") != std::string::npos) == (script.find("'ends.dat'") != std::string::npos));
    }
  }
  fs::remove_all(dir);
  fs::remove_all(kept);
}

// The page's width in points from a PDF's MediaBox.
double pdf_width(const std::string& pdf) {
  std::smatch m;
  BOOST_REQUIRE(std::regex_search(pdf, m, std::regex("MediaBox *\\[ *0 +0 +([0-9.]+) +([0-9.]+) *\\]")));
  return std::stod(m[1]);
}

BOOST_AUTO_TEST_CASE(atlas_figures_in_the_format_asked_and_without_the_sweep) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  const auto r = run_cli("atlas --from 2 --to 3 --plot " + dir.string() + " --format pdf --no-sweep --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  BOOST_TEST(!fs::exists(dir / "fig12.pdf"));
  for (const char* fig : {"fig13.pdf", "fig14.pdf"}) BOOST_TEST(slurp(dir / fig).rfind("%PDF", 0) == 0u, fig);
  BOOST_TEST(!fs::exists(dir / "fig13.png"));
  // A journal's page: 7 in (504 pt) wide with 9-pt text; a column 3.5 in with 8-pt.
  BOOST_TEST(pdf_width(slurp(dir / "fig13.pdf")) == 504.0, boost::test_tools::tolerance(0.01));
  BOOST_TEST(slurp(kept / "fig13" / "plot.gp").find("font 'Sans,9'") != std::string::npos);
  const fs::path column = temp_name("figs");
  const auto c = run_cli("atlas --from 2 --to 3 --plot " + column.string() + " --format pdf --size column --no-sweep --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(c.status == 0, c.err);
  BOOST_TEST(pdf_width(slurp(column / "fig13.pdf")) == 252.0, boost::test_tools::tolerance(0.01));
  const std::string script = slurp(kept / "fig13" / "plot.gp");
  BOOST_TEST(script.find("font 'Sans,8'") != std::string::npos);
  BOOST_TEST(script.find("set key at screen") != std::string::npos);  // the legend below the panels
  fs::remove_all(dir);
  fs::remove_all(column);
  fs::remove_all(kept);
}

BOOST_AUTO_TEST_CASE(bad_figure_options_are_refused) {
  for (const std::string& args : {std::string("--format jpg"), std::string("--lambda-range 3,1"), std::string("--sweep-points 1"),
                                  std::string("--lambda-range nan,1"), std::string("--size a4")}) {
    const auto r = run_cli("atlas --from 2 --to 3 " + args);
    BOOST_TEST(r.status == 2, args);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, r.err);
    BOOST_TEST(r.err.find(args.substr(0, args.find(' '))) != std::string::npos, r.err);
  }
}

// The static-friction example over (0.6, 0.7): folds inside its branches. Each LP label of the
// atlas's JSON is a marker of fig13 at its value, a turning point of its branch (its neighbours
// on one side) with a multiplier at 1 (computed by the stability, not by the fold's location).
BOOST_AUTO_TEST_CASE(folds_are_marked_where_the_branch_turns) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  const auto r = run_cli("atlas --scene " + std::string(STICKSLIP_EXAMPLES_DIR) + "/models/static-friction.toml --from 0.6 --to 0.7 --json --no-sweep --plot " +
                         dir.string() + " --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::vector<double> folds;
  for (const auto& b : j["branches"])
    for (const auto& l : b["labels"]) {
      if (l["label"].get<std::string>().rfind("LP", 0) != 0) continue;
      const std::size_t i = l["point"];
      const auto& pts = b["points"];
      BOOST_REQUIRE(i > 0 && i + 1 < pts.size());
      const double v = pts[i]["value"], before = pts[i - 1]["value"], after = pts[i + 1]["value"];
      BOOST_TEST((before - v) * (after - v) > 0.0, l["label"]);
      folds.push_back(v);
    }
  BOOST_REQUIRE(!folds.empty());
  std::istringstream lp(slurp(kept / "fig13" / "lp.dat"));
  std::vector<double> drawn;
  for (double v, ph, x, mag, re; lp >> v >> ph >> x >> mag >> re;) {
    drawn.push_back(v);
    BOOST_TEST(mag == 1.0, boost::test_tools::tolerance(2e-3));
  }
  for (double v : folds)
    BOOST_TEST(std::any_of(drawn.begin(), drawn.end(), [v](double d) { return std::abs(d - v) <= 1e-9 * std::abs(v); }), v);
  const std::string script = slurp(kept / "fig13" / "plot.gp");
  BOOST_TEST(script.find("'LP (fold)'") != std::string::npos);
  BOOST_TEST(std::regex_search(script, std::regex("set label [0-9]+ \"LP1\"")));
  fs::remove_all(dir);
  fs::remove_all(kept);
}

// The unforced exponential-belt example: the diagram in V draws steady sliding off the frame
// (the amplitude axis autoscaled with offsets, so that its line code shows the change of
// stability) and marks the Hopf point the JSON reports, dotted; reports leave omega out.
BOOST_AUTO_TEST_CASE(the_unforced_diagram_marks_its_hopf_point) {
  const std::string scene = std::string(STICKSLIP_EXAMPLES_DIR) + "/self-excited/exponential-belt.toml";
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  const auto r = run_cli("atlas --scene " + scene + " --param V --from 0.2 --to 3 --json --plot " + dir.string() + " --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  BOOST_REQUIRE(!j["sliding"]["events"].empty());
  const double hopf = j["sliding"]["events"][0]["value"];
  BOOST_REQUIRE(j["sliding"]["events"][0]["kind"] == "Hopf");
  const std::string script = slurp(kept / "plot.gp");
  std::smatch m;
  BOOST_REQUIRE(std::regex_search(script, m, std::regex("set arrow from ([0-9.e+-]+), graph 0 to [^\\n]* dt 3")));
  BOOST_TEST(std::stod(m[1]) == hopf, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(script.find("t 'Hopf'") != std::string::npos);
  BOOST_TEST(script.find("set offsets 0, 0, graph 0.05") != std::string::npos);
  const auto text = run_cli("sliding --scene " + scene + " --param V --from 0.2 --to 3");
  BOOST_REQUIRE_EQUAL(text.status, 0);
  BOOST_TEST(text.out.find("omega=") == std::string::npos, text.out.substr(0, 300));
  fs::remove_all(dir);
  fs::remove_all(kept);
}

namespace {
// The (colour, title) of every legend swatch of a plot line: "lc rgb '#rrggbb' t \"...\"".
std::vector<std::pair<unsigned, std::string>> swatches(const std::string& plot) {
  std::vector<std::pair<unsigned, std::string>> out;
  const std::regex swatch("lc rgb '#([0-9a-f]{6})' t (?:\"((?:[^\"\\\\]|\\\\.)*)\"|'([^']*)')");
  for (auto it = std::sregex_iterator(plot.begin(), plot.end(), swatch); it != std::sregex_iterator(); ++it)
    if ((*it)[2].length() + (*it)[3].length() > 0) out.emplace_back(std::stoul((*it)[1], nullptr, 16), (*it)[2].str() + (*it)[3].str());
  return out;
}

// The rings of a polygon file (x y colour rows, a blank line after each ring): each ring's colours.
std::vector<std::vector<double>> ring_colours(const std::string& text) {
  std::vector<std::vector<double>> rings(1);
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (!rings.back().empty()) rings.emplace_back();
      continue;
    }
    double x, y, c;
    std::istringstream(line) >> x >> y >> c;
    rings.back().push_back(c);
  }
  if (rings.back().empty()) rings.pop_back();
  return rings;
}

void check_braced(const std::string& text) { BOOST_TEST(!std::regex_search(text, std::regex("\\^[^{]")), text); }

// No two legend colours of a figure within StructureColours::kMinDistance.
void check_apart(const std::vector<std::pair<unsigned, std::string>>& keys) {
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      BOOST_TEST(colour_distance(keys[i].first, keys[j].first) >= StructureColours::kMinDistance, keys[i].second << " vs " << keys[j].second);
}
}  // namespace

// A region map with a thin region closing at a codimension-two point (its two curves run closer
// than the cut there): no white seam, as the script draws it. An underlay (every face grown past
// the cut) first, then each face filled and stroked with the same colour column, one colour per
// ring (so every polygon's border is its fill); legend swatches of colours drawn, apart, braced;
// line-code entries only for curves drawn; Ω in the SVG's axis and title; no empty top margin.
BOOST_AUTO_TEST_CASE(region_maps_have_no_seams_and_legend_what_they_draw) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  fs::create_directories(dir);
  const std::string args = "regions --y A0 --xrange 2,3 --yrange 60,100 --lines 2 --columns 2 --plot ";
  const auto r = run_cli(args + (dir / "r.svg").string() + " --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::string gp = slurp(kept / "plot.gp"), plot = gp.substr(gp.find("\nplot ") + 1);
  const std::size_t under = plot.find("'under.dat' u 1:2:3 w filledcurves closed lc rgb variable"),
                    fill = plot.find("'regions.dat' u 1:2:3 w filledcurves closed lc rgb variable"),
                    stroke = plot.find("'regions.dat' u 1:2:3 w l lw 1 lc rgb variable");
  BOOST_TEST_REQUIRE((under != std::string::npos && fill != std::string::npos && stroke != std::string::npos));
  BOOST_TEST((under < fill && fill < stroke));
  std::set<double> drawn;
  for (const auto& ring : ring_colours(slurp(kept / "regions.dat"))) {
    BOOST_TEST(std::all_of(ring.begin(), ring.end(), [&](double c) { return c == ring.front(); }));
    drawn.insert(ring.front());
  }
  std::set<double> underlay;
  for (const auto& ring : ring_colours(slurp(kept / "under.dat"))) underlay.insert(ring.front());
  for (double c : drawn)
    if (c != double(0xffffff)) BOOST_TEST(underlay.count(c) == 1u, c);
  BOOST_TEST(drawn.size() >= 3u);
  std::vector<std::pair<unsigned, std::string>> fills;
  for (const auto& [rgb, text] : swatches(plot))
    if (text.rfind("P_{", 0) == 0 || text == "NM") {
      fills.emplace_back(rgb, text);
      check_braced(text);
      BOOST_TEST(drawn.count(double(rgb)) == 1u, text);  // a swatch only for a colour drawn
    }
  BOOST_TEST(fills.size() == drawn.size());
  check_apart(fills);
  const bool grazing = plot.find(" dt 4 lc rgb '#c0392b' t ''") != std::string::npos, sliding = plot.find(" dt 2 lc rgb '#1f4e9c' t ''") != std::string::npos;
  BOOST_TEST((plot.find("t 'GB (grazing)'") != std::string::npos) == grazing);
  BOOST_TEST((plot.find("t 'SB (sliding)'") != std::string::npos) == sliding);
  const std::string svg = slurp(dir / "r.svg");
  BOOST_TEST(svg.find("(Ω, A") != std::string::npos);  // the title
  BOOST_TEST(std::regex_search(svg, std::regex(">\\s*Ω\\s*<")));  // the x axis
  std::smatch top;
  BOOST_REQUIRE(std::regex_search(gp, top, std::regex("set tmargin at screen ([0-9.]+)")));
  BOOST_TEST(std::stod(top[1]) > 0.92);  // the title's two lines and no more
  // In a column's PDF: 3.5 in wide.
  const auto c = run_cli(args + (dir / "r.pdf").string() + " --size column");
  BOOST_REQUIRE_MESSAGE(c.status == 0, c.err);
  BOOST_TEST(pdf_width(slurp(dir / "r.pdf")) == 252.0, boost::test_tools::tolerance(0.01));
  fs::remove_all(dir);
  fs::remove_all(kept);
}

// The grid of the vector formats as light as the PNG's: a viewer strokes a PDF's or SVG's hairline
// at full colour, so the grid's colour is light grey there, and no figure sets another.
BOOST_AUTO_TEST_CASE(vector_figures_have_a_light_grid) {
  for (const char* format : {"pdf", "svg"}) {
    BOOST_TEST_CONTEXT(format) {
      const fs::path dir = temp_name("figs"), kept = temp_name("kept");
      const auto r = run_cli("atlas --from 2 --to 3 --no-sweep --format " + std::string(format) + " --plot " + dir.string() + " --keep-plot-data " + kept.string());
      BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
      for (const char* fig : {"fig13", "fig14"}) {
        const std::string gp = slurp(kept / fig / "plot.gp");
        std::smatch m;
        BOOST_REQUIRE(std::regex_search(gp, m, std::regex("set grid lt 0 lw [0-9.]+ lc rgb '#([0-9a-f]{6})'")));
        const unsigned rgb = std::stoul(m[1], nullptr, 16);
        for (int shift : {0, 8, 16}) BOOST_TEST(((rgb >> shift) & 0xffu) >= 0xb8u, fig << " #" << m[1]);  // gray72 or lighter
        BOOST_TEST(gp.find("\nset grid\n") != std::string::npos, fig);  // the figure's grid takes that style
        BOOST_TEST(!std::regex_search(m.suffix().str(), std::regex("set grid [^\n]*lc")), fig);
      }
      fs::remove_all(dir);
      fs::remove_all(kept);
    }
  }
}

// fig14's |λ| panel: |λ| >= 0, so its axis starts at 0 (the autoscale's offset above only), with
// |λ| = 1 drawn; the Re λ panel after it gets its offsets back.
BOOST_AUTO_TEST_CASE(the_modulus_axis_starts_at_zero) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  const auto r = run_cli("atlas --from 2 --to 3 --no-sweep --plot " + dir.string() + " --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::string gp = slurp(kept / "fig14" / "plot.gp");
  const std::size_t at = gp.find("set ylabel '|λ|"), re = gp.find("set ylabel 'Re λ'");
  BOOST_REQUIRE((at != std::string::npos && re != std::string::npos && at < re));
  const std::string panel = gp.substr(at, re - at);
  BOOST_TEST(std::regex_search(panel, std::regex("set yrange \\[0:")));
  BOOST_TEST(!std::regex_search(panel, std::regex("set autoscale y")));
  if (panel.find("set yrange [0:*]") != std::string::npos) BOOST_TEST(panel.find("set offsets 0, 0, graph 0.04, 0\n") != std::string::npos);
  BOOST_TEST(panel.find(", 1 w l dt 3") != std::string::npos);  // |λ| = 1
  const std::string after = gp.substr(gp.find("\nplot ", at) + 1);  // from the |λ| panel's plot on
  BOOST_TEST(after.find("set offsets 0, 0, graph 0.04, graph 0.04") < after.find("\nplot "));
  fs::remove_all(dir);
  fs::remove_all(kept);
}

// The basin map on the page's canvas: φ_0 and x_0 as symbols (Unicode in the SVG), one legend
// entry per attractor that has starts (and unsettled only when some are), in the structure
// order, braced, colours apart and each drawn in the image; a PDF page or column wide.
BOOST_AUTO_TEST_CASE(basin_maps_are_figures_like_the_others) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  fs::create_directories(dir);
  const std::string args = "basins --s 40 --A0 60 --omega 1.3 --x x0 --y phase0 --xrange -8,8 --yrange 0,6.2832 --grid 12x12 --plot ";
  const auto r = run_cli(args + (dir / "b.svg").string() + " --json --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::size_t with_starts = 0;
  for (const auto& a : j["attractors"]) with_starts += a["count"].get<int>() > 0;
  with_starts += j["unsettled"]["count"].get<int>() > 0;
  const std::string gp = slurp(kept / "plot.gp"), svg = slurp(dir / "b.svg");
  BOOST_TEST(gp.find("set multiplot layout 1,1") != std::string::npos);  // panel_layout's margins
  BOOST_TEST(gp.find("set ylabel \"φ_0\"") != std::string::npos);
  BOOST_TEST(gp.find("set xlabel \"x_0\"") != std::string::npos);
  BOOST_TEST(svg.find("φ") != std::string::npos);
  BOOST_TEST(svg.find("Ω") != std::string::npos);
  const auto keys = swatches(first_plot(gp));
  BOOST_TEST(keys.size() == with_starts);
  std::set<unsigned> image;
  {
    std::istringstream in(slurp(kept / "basins.dat"));
    for (double x, y, R, G, B; in >> x >> y >> R >> G >> B;) image.insert((unsigned(R) << 16) | (unsigned(G) << 8) | unsigned(B));
  }
  std::vector<Structure> order;
  for (const auto& [rgb, text] : keys) {
    check_braced(text);
    BOOST_TEST(image.count(rgb) == 1u, text);
    std::smatch m;
    if (std::regex_search(text, m, std::regex("P_\\{(.*)\\}")))
      order.push_back(Structure::parse(std::regex_replace(m[1].str(), std::regex("\\^\\{([0-9]+)\\}"), "^$1")));
  }
  BOOST_TEST(!order.empty());
  for (std::size_t i = 1; i < order.size(); ++i) BOOST_TEST(!structure_before(order[i], order[i - 1]));
  check_apart(keys);
  for (const auto& [size, width] : {std::pair{"page", 504.0}, std::pair{"column", 252.0}}) {
    const auto p = run_cli(args + (dir / "b.pdf").string() + " --size " + size);
    BOOST_REQUIRE_MESSAGE(p.status == 0, p.err);
    BOOST_TEST(pdf_width(slurp(dir / "b.pdf")) == width, boost::test_tools::tolerance(0.01));
  }
  fs::remove_all(dir);
  fs::remove_all(kept);
}

// simulate --section, the n-DOF motion and branch figures: on the canvas (a PDF page or column
// wide), Unicode in the SVG (Ω, not "omega"), joint words escaped.
BOOST_AUTO_TEST_CASE(section_and_ndof_figures_are_on_the_canvas, *boost::unit_test::label("slow")) {
  const std::string two = std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml";
  const std::vector<std::string> commands{"simulate --s 60 --d1 0.1 --omega 1.523227 --periods 200 --section stroboscopic",
                                          "simulate --scene " + two, "continue --scene " + two};
  for (const std::string& command : commands) {
    BOOST_TEST_CONTEXT(command) {
      const fs::path dir = temp_name("figs");
      fs::create_directories(dir);
      const auto r = run_cli(command + " --plot " + (dir / "f.svg").string());
      BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
      const std::string svg = slurp(dir / "f.svg");
      BOOST_TEST(svg.find("Ω") != std::string::npos);
      BOOST_TEST(svg.find("omega") == std::string::npos);
      BOOST_TEST(svg.find("Symbol") == std::string::npos);
      const auto p = run_cli(command + " --plot " + (dir / "f.pdf").string() + " --size column");  // the page: atlas's case
      BOOST_REQUIRE_MESSAGE(p.status == 0, p.err);
      BOOST_TEST(pdf_width(slurp(dir / "f.pdf")) == 252.0, boost::test_tools::tolerance(0.01));
      fs::remove_all(dir);
    }
  }
}

// A sweep's legend: every swatch (the structures' and the unsettled cloud's) drawn at a readable
// size (ps >= 1), though the points it names are specks; the structures braced.
BOOST_AUTO_TEST_CASE(sweep_legend_swatches_are_readable) {
  const fs::path dir = temp_name("figs"), kept = temp_name("kept");
  fs::create_directories(dir);
  const auto r = run_cli("sweep --s 60 --d1 0.1 --from 1.44 --to 1.5 --points 4 --cloud 20 --periods 200 --plot " + (dir / "s.png").string() +
                         " --keep-plot-data " + kept.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::string gp = slurp(kept / "plot.gp");
  const std::regex entry("w p pt 7 ps ([0-9.]+) lc rgb '#[0-9a-f]{6}' t (\"[^\"]+\"|'(?:[^']|'')+')");
  std::size_t n = 0;
  bool cloud = false;
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), entry); it != std::sregex_iterator(); ++it, ++n) {
    BOOST_TEST(std::stod((*it)[1]) >= 1.0, (*it)[2]);
    check_braced((*it)[2]);
    cloud = cloud || (*it)[2].str().find("unsettled") != std::string::npos;
  }
  BOOST_TEST(n >= 2u);
  BOOST_TEST(cloud);
  fs::remove_all(dir);
  fs::remove_all(kept);
}
