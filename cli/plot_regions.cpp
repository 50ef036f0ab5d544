#include "plot_regions.hpp"
#include "plot_text.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/point_on_surface.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/multi_linestring.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "output.hpp"

namespace stickslip::cli {

namespace {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;
using Line = bg::model::linestring<Point>;
using Polygon = bg::model::polygon<Point>;
using Regions = bg::model::multi_polygon<Polygon>;

// Half the width of the cut a curve makes through the window, in the map's unit square: curves
// closer than twice this close a region (their ends meet to within it).
constexpr double kCut = 0.0012;
constexpr int kGridX = 240, kGridY = 170;  // samples that vote for each face's structure

// The window as drawn: log axes where the window spans more than a decade.
struct Frame {
  Axis x, y;
  Point unit(double a, double b) const { return Point(x.fraction(a), y.fraction(b)); }
};

std::string region_key(const std::vector<std::string>& set) {
  std::string key;
  for (const std::string& l : set) key += (key.empty() ? "" : " or ") + l;
  return key;
}

// "dt 2 lc rgb '#1f4e9c'": a curve's dash and colour from the line code (plot.hpp).
std::string curve_style(LineCode code) {
  const LineStyle s = line_style(code);
  return "dt " + gnuplot_dash(s.dash) + " lc rgb '" + s.colour + "'";
}

// A local bifurcation's curve: its line code, its label on the map and its legend entry.
struct BifurcationStyle {
  LineCode code;
  const char* label;
  const char* legend;
};
BifurcationStyle bifurcation_style(EventKind k) {
  switch (test_function_kind(k)) {
    case EventKind::period_doubling: return {LineCode::period_doubling_curve, "PD", "PD (period doubling)"};
    case EventKind::neimark_sacker: return {LineCode::neimark_sacker_curve, "NS", "NS (Neimark-Sacker)"};
    default: return {LineCode::fold_curve, "LP", "LP (fold)"};
  }
}

// The curves of local bifurcations, each with its label at its middle point, and a legend entry
// for each kind drawn, LP, PD, NS in that order (`kinds` counts them).
void bifurcation_lines(const RegionMap& m, std::vector<PlotData>& data, std::ostringstream& lines, std::ostringstream& labels,
                       std::ostringstream& keys, std::size_t& kinds) {
  std::vector<EventKind> drawn;
  int i = 0;
  for (const EventCurve& c : m.bifurcations) {
    const BifurcationStyle st = bifurcation_style(c.kind);
    PlotData d{"b" + std::to_string(i++) + ".dat", {}};
    for (const auto& p : c.points) d.rows.push_back({p[0], p[1]});
    data.push_back(d);
    lines << ", '" << d.name << "' w l lw " << line_style(st.code).width << ' ' << curve_style(st.code) << " t ''";
    const auto& mid = c.points[c.points.size() / 2];
    labels << "set label " << gnuplot_quote(st.label) << " at first " << mid[0] << ", first " << mid[1]
           << " offset 0.4,0.4 front font small tc rgb '" << line_style(st.code).colour << "'\n";
    drawn.push_back(test_function_kind(c.kind));
  }
  kinds = 0;
  for (EventKind k : {EventKind::saddle_node, EventKind::period_doubling, EventKind::neimark_sacker}) {
    if (std::find(drawn.begin(), drawn.end(), k) == drawn.end()) continue;
    const BifurcationStyle st = bifurcation_style(k);
    keys << ", 1/0 w l lw " << line_style(st.code).width << ' ' << curve_style(st.code) << " t " << gnuplot_quote(st.legend);
    ++kinds;
  }
}

// The structure's canonical text of a label "0201, N = 1" (what picks its colour).
std::string structure_of(const std::string& label) { return label.substr(0, label.find(", N = ")); }

// "P_{0201}", "P_{(20)^2} (N = 2)", "P_{21}/P_{201}" where two coexist, "NM".
std::string label_text(const std::string& key) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t next = 0; next != std::string::npos; at = next + 4) {
    next = key.find(" or ", at);
    const std::string one = key.substr(at, next == std::string::npos ? std::string::npos : next - at);
    const std::size_t n = one.find(", N = ");
    std::string text = one == "NM" ? "NM" : "P_{" + structure_text(structure_of(one)) + "}";
    if (n != std::string::npos && one.substr(n) != ", N = 1") text += " (N = " + one.substr(n + 6) + ")";
    out += (out.empty() ? "" : "/") + text;
  }
  return out;
}

// A region's key as a structure for the legend's order: "0201, N = 1" or the first of
// "21, N = 1 or 201, N = 1"; NM (or anything else) none.
std::optional<Structure> key_structure(const std::string& key) {
  const std::string one = key.substr(0, key.find(" or "));
  const std::size_t n = one.find(", N = ");
  if (n == std::string::npos) return std::nullopt;
  try {
    return Structure::parse(one.substr(0, n), std::stoi(one.substr(n + 6)));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The legend's swatches in the structure order (plot_text.hpp), NM and the like last.
std::string legend_keys(const std::map<std::string, unsigned>& fill) {
  std::vector<std::pair<std::optional<Structure>, std::string>> keys;
  for (const auto& [key, rgb] : fill) keys.emplace_back(key_structure(key), key);
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    if (a.first.has_value() != b.first.has_value()) return a.first.has_value();
    return a.first && structure_before(*a.first, *b.first);
  });
  std::ostringstream os;
  for (const auto& [structure, key] : keys) {
    char rgb[8];
    std::snprintf(rgb, sizeof rgb, "#%06x", fill.at(key));
    os << ", 1/0 w boxes fs solid 1.0 lc rgb '" << rgb << "' t " << gnuplot_quote(label_text(key));
  }
  return os.str();
}

// The window cut along every event curve: the faces that remain are the regions.
Regions faces(const RegionMap& m, const Frame& f) {
  bg::model::multi_linestring<Line> cuts;
  for (const EventCurve& c : m.curves) {
    // A curve with nothing named beyond it (an undamped domain's resonance line, where 20's stick
    // vanishes and grows back on another branch) separates no two structures: drawn, not cut along.
    if (!c.beyond_known()) continue;
    Line l;
    for (const auto& p : c.points) l.push_back(f.unit(p[0], p[1]));
    if (l.size() < 2) continue;
    Line s;
    bg::simplify(l, s, 0.2 * kCut);
    cuts.push_back(s);
  }
  Regions cut;
  bg::buffer(cuts, cut, bg::strategy::buffer::distance_symmetric<double>(kCut), bg::strategy::buffer::side_straight(),
             bg::strategy::buffer::join_miter(), bg::strategy::buffer::end_flat(), bg::strategy::buffer::point_square());
  Polygon box;
  bg::convert(bg::model::box<Point>(Point(0.0, 0.0), Point(1.0, 1.0)), box);
  Regions out;
  bg::difference(box, cut, out);
  return out;
}

struct Face {
  Polygon shape;
  std::string key;     // the structure(s) most samples inside say, "" when undecided
  double share = 1.0;  // of the samples that say it
  std::vector<Point> inside;  // the samples that say it
  // Where the samples disagree (a curve that ends inside the face, so that it does not close a
  // region): every sample with what it says, drawn as its cell instead of the polygon.
  std::vector<std::pair<Point, std::string>> mixed;
};
// A face whose samples agree less than this is drawn cell by cell (Face::mixed).
constexpr double kAgree = 0.97;

// Each face's structure, by the vote of the grid samples inside it (the map's structures_at).
std::vector<Face> label_faces(const RegionMap& m, const Frame& f, const Regions& regions) {
  std::vector<Face> out;
  std::vector<bg::model::box<Point>> boxes;
  for (const Polygon& p : regions) {
    out.push_back({p, "", 1.0, {}, {}});
    boxes.push_back(bg::return_envelope<bg::model::box<Point>>(p));
  }
  std::vector<std::map<std::string, std::vector<Point>>> votes(out.size());
  for (int j = 0; j < kGridY; ++j)
    for (int i = 0; i < kGridX; ++i) {
      const Point u((i + 0.5) / kGridX, (j + 0.5) / kGridY);
      for (std::size_t k = 0; k < out.size(); ++k)
        if (bg::covered_by(u, boxes[k]) && bg::within(u, out[k].shape)) {
          votes[k][region_key(m.structures_at(f.x.value(u.x()), f.y.value(u.y())))].push_back(u);
          break;
        }
    }
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (votes[k].empty()) {  // a sliver between samples: its structure at one point inside it
      Point u;
      bg::point_on_surface(out[k].shape, u);
      out[k].key = region_key(m.structures_at(f.x.value(u.x()), f.y.value(u.y())));
      continue;
    }
    std::size_t total = 0, best = 0;
    for (const auto& [key, pts] : votes[k]) {
      total += pts.size();
      if (pts.size() > best) {
        best = pts.size();
        out[k].key = key;
        out[k].inside = pts;
      }
    }
    out[k].share = double(best) / total;
    if (out[k].share < kAgree)
      for (const auto& [key, pts] : votes[k])
        for (const Point& u : pts) out[k].mixed.emplace_back(u, key);
  }
  return out;
}

// What a label shows: P and the structure, subscripted; its box in the map's unit square.
LabelBox label_box(const std::string& text, double x, double y, double width_px, double height_px) {
  std::size_t chars = 0;
  for (char c : text) chars += !(c == '_' || c == '{' || c == '}');
  return LabelBox{x, y, (6.0 * chars + 4) / width_px, 15.0 / height_px};
}

bool box_within(const LabelBox& b, const Polygon& shape) {
  Polygon p;
  bg::convert(bg::model::box<Point>(Point(b.x - b.w / 2, b.y - b.h / 2), Point(b.x + b.w / 2, b.y + b.h / 2)), p);
  return bg::within(p, shape);
}

// A region to label: its text, its size (larger first) and where its label may go, best first;
// `face` is the face whose shape (clear of the curves) the label must lie in.
struct LabelSite {
  std::string text;
  double area = 0.0;
  std::size_t face = 0;
  std::vector<LabelBox> at;
};

// A closed face's site: at the sample farthest inside it whose label fits inside the face.
std::optional<LabelSite> face_site(const Face& face, std::size_t k, double width_px, double height_px) {
  if (face.key.empty() || face.inside.empty() || !face.mixed.empty()) return std::nullopt;
  const std::string text = label_text(face.key);
  bg::model::linestring<Point> ring(face.shape.outer().begin(), face.shape.outer().end());
  std::optional<LabelBox> best;
  double clearance = 0.0;
  const std::size_t step = std::max<std::size_t>(1, face.inside.size() / 150);
  for (std::size_t i = 0; i < face.inside.size(); i += step) {
    const Point& u = face.inside[i];
    const double d = bg::distance(u, ring);
    if (d <= clearance) continue;
    const LabelBox b = label_box(text, u.x(), u.y(), width_px, height_px);
    if (!box_within(b, face.shape)) continue;
    clearance = d;
    best = b;
  }
  if (!best) return std::nullopt;
  return LabelSite{text, bg::area(face.shape), k, {*best}};
}

// The faces drawn sample by sample: each structure's patches there (4-neighbour connected samples
// of one face saying one structure), with places for its label where the label's box covers only
// the patch's cells, most interior first (chamfer distance to the patch's border, in pixels).
std::vector<LabelSite> patch_sites(const std::vector<Face>& faces, double width_px, double height_px) {
  constexpr int n = kGridX * kGridY;
  std::vector<int> face_of(n, -1), patch(n, -1);
  std::vector<const std::string*> key_of(n, nullptr);
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (const auto& [u, key] : faces[k].mixed) {
      const int c = int(std::lround(u.y() * kGridY - 0.5)) * kGridX + int(std::lround(u.x() * kGridX - 0.5));
      face_of[c] = int(k);
      key_of[c] = &key;
    }
  auto same = [&](int a, int b) { return face_of[a] >= 0 && face_of[a] == face_of[b] && *key_of[a] == *key_of[b]; };
  // Distance to the patch's border: two chamfer passes that only step between cells of one patch.
  const double dx = width_px / kGridX, dy = height_px / kGridY, dd = std::hypot(dx, dy);
  std::vector<double> depth(n, 0.0);
  for (int c = 0; c < n; ++c) {
    const int i = c % kGridX, j = c / kGridX;
    const bool edge = i == 0 || j == 0 || i == kGridX - 1 || j == kGridY - 1 || !same(c, c - 1) || !same(c, c + 1) ||
                      !same(c, c - kGridX) || !same(c, c + kGridX);
    depth[c] = face_of[c] < 0 ? 0.0 : edge ? 0.5 * std::min(dx, dy) : INFINITY;
  }
  const int di[4] = {-1, 0, 1, -1}, dj[4] = {0, -1, -1, -1};
  const double dw[4] = {dx, dy, dd, dd};
  for (int pass = 0; pass < 2; ++pass)
    for (int s = 0; s < n; ++s) {
      const int c = pass ? n - 1 - s : s, i = c % kGridX, j = c / kGridX, sign = pass ? -1 : 1;
      for (int t = 0; t < 4; ++t) {
        const int a = i + sign * di[t], b = j + sign * dj[t];
        if (a >= 0 && a < kGridX && b >= 0 && b < kGridY && same(c, b * kGridX + a)) depth[c] = std::min(depth[c], depth[b * kGridX + a] + dw[t]);
      }
    }
  std::vector<LabelSite> out;
  for (int seed = 0; seed < n; ++seed) {
    if (face_of[seed] < 0 || patch[seed] >= 0 || key_of[seed]->empty()) continue;
    std::vector<int> cells{seed};  // the patch, by flood fill
    patch[seed] = seed;
    for (std::size_t q = 0; q < cells.size(); ++q) {
      const int c = cells[q], i = c % kGridX, j = c / kGridX;
      for (const int nb : {i > 0 ? c - 1 : -1, i < kGridX - 1 ? c + 1 : -1, j > 0 ? c - kGridX : -1, j < kGridY - 1 ? c + kGridX : -1})
        if (nb >= 0 && patch[nb] < 0 && same(c, nb)) {
          patch[nb] = seed;
          cells.push_back(nb);
        }
    }
    LabelSite site{label_text(*key_of[seed]), double(cells.size()) / n, std::size_t(face_of[seed]), {}};
    std::stable_sort(cells.begin(), cells.end(), [&](int a, int b) { return depth[a] > depth[b]; });
    for (int c : cells) {
      const LabelBox b = label_box(site.text, (c % kGridX + 0.5) / kGridX, (c / kGridX + 0.5) / kGridY, width_px, height_px);
      const int i0 = int(std::floor((b.x - b.w / 2) * kGridX)), i1 = int(std::floor((b.x + b.w / 2) * kGridX));
      const int j0 = int(std::floor((b.y - b.h / 2) * kGridY)), j1 = int(std::floor((b.y + b.h / 2) * kGridY));
      bool fits = i0 >= 0 && j0 >= 0 && i1 < kGridX && j1 < kGridY;
      for (int j = j0; fits && j <= j1; ++j)
        for (int i = i0; fits && i <= i1; ++i) fits = patch[j * kGridX + i] == seed;
      if (fits) site.at.push_back(b);
      if (site.at.size() == 40) break;
    }
    if (!site.at.empty()) out.push_back(std::move(site));
  }
  return out;
}

// A label per region where it fits inside the region (clear of its curves) and of the labels
// placed before it, larger regions first: the closed faces and the patches of the sampled ones.
std::string face_labels(const std::vector<Face>& faces, const Frame& f, double width_px, double height_px) {
  std::vector<LabelSite> sites = patch_sites(faces, width_px, height_px);
  for (std::size_t k = 0; k < faces.size(); ++k)
    if (auto s = face_site(faces[k], k, width_px, height_px)) sites.push_back(std::move(*s));
  std::stable_sort(sites.begin(), sites.end(), [](const LabelSite& a, const LabelSite& b) { return a.area > b.area; });
  std::vector<LabelBox> boxes;
  std::vector<std::string> texts;
  for (const LabelSite& s : sites)
    for (const LabelBox& b : s.at) {  // the first place clear of the labels kept so far
      if (!b.inside(0.0, 1.0, 0.0, 1.0) || std::any_of(boxes.begin(), boxes.end(), [&](const LabelBox& o) { return o.overlaps(b); })) continue;
      if (!box_within(b, faces[s.face].shape)) continue;  // clear of the curves (a patch's cells may straddle one)
      boxes.push_back(b);
      texts.push_back(s.text);
      break;
    }
  const std::vector<bool> keep = place_labels(boxes);  // all of them, by construction; kept as the guard
  std::ostringstream os;
  os.precision(12);
  for (std::size_t i = 0; i < boxes.size(); ++i)
    if (keep[i])
      os << "set label " << gnuplot_quote(texts[i]) << " at " << f.x.value(boxes[i].x) << "," << f.y.value(boxes[i].y)
         << " center font small front\n";
  return os.str();
}

// A face grown by `by` (in the map's unit square), as closed rings of (x, y, colour) rows.
void add_polygons(PlotData& out, const Polygon& shape, double by, unsigned rgb, const Frame& f) {
  Regions grown;
  bg::buffer(shape, grown, bg::strategy::buffer::distance_symmetric<double>(by), bg::strategy::buffer::side_straight(),
             bg::strategy::buffer::join_miter(), bg::strategy::buffer::end_flat(), bg::strategy::buffer::point_square());
  for (const Polygon& g : grown) {
    for (const Point& u : g.outer()) out.rows.push_back({f.x.value(std::clamp(u.x(), 0.0, 1.0)), f.y.value(std::clamp(u.y(), 0.0, 1.0)), double(rgb)});
    out.rows.push_back({});
  }
}

}  // namespace

std::string plot_region_map(const std::string& path, const RegionMap& m, const std::string& xn, const std::string& yn,
                            const PlotOptions& po) {
  const Window& w = m.window;
  const Frame f{Axis{w.x0, w.x1, w.log_x() && w.x1 / w.x0 > 10}, Axis{w.y0, w.y1, w.log_y() && w.y1 / w.y0 > 10}};
  const std::vector<Face> regions = label_faces(m, f, faces(m, f));
  std::vector<PlotData> data;
  StructureColours colours;  // the same colour for a structure in every map (plot.hpp)
  std::map<std::string, unsigned> fill;
  std::ostringstream fills, keys, lines;
  // Larger faces first: a face inside another (an island) is drawn over the one around it.
  std::vector<std::size_t> order(regions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return bg::area(regions[a].shape) > bg::area(regions[b].shape); });
  PlotData polys{"regions.dat", {}}, under{"under.dat", {}};
  bool undecided = false;
  auto colour_of = [&](const std::string& key) {
    auto it = fill.find(key);
    if (it == fill.end()) {
      it = fill.emplace(key, region_fill(colours, key)).first;
    }
    return it->second;
  };
  // Every fill of the map known before any is chosen (structure_colours.hpp's prepare).
  std::vector<std::string> names;
  auto name = [&](const std::string& key) {
    if (key.empty() || key == "NM") return;
    const std::string n = region_colour_name(key);
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  for (std::size_t k : order) {
    name(regions[k].key);
    for (const auto& [u, key] : regions[k].mixed) name(key);
  }
  colours.prepare(names);
  PlotData cells{"cells.dat", {}};
  for (std::size_t k : order) {
    const Face& face = regions[k];
    for (const auto& [u, key] : face.mixed) {
      undecided = undecided || key.empty();
      const double dx = 0.65 / kGridX, dy = 0.65 / kGridY;  // overlapping a little: no seams
      cells.rows.push_back({f.x.value(u.x()), f.y.value(u.y()), f.x.value(u.x() - dx), f.x.value(u.x() + dx), f.y.value(u.y() - dy),
                            f.y.value(u.y() + dy), double(key.empty() ? 0xffffffu : colour_of(key))});
    }
    if (face.key.empty() && face.mixed.empty()) undecided = true;  // the curves do not decide it: white, said in the legend
    if (face.key.empty() && !face.mixed.empty()) continue;
    // A face drawn cell by cell is also filled with what most of its samples say, under its cells:
    // the cells end short of the face's curves, which would leave a white rim.
    const unsigned rgb = face.key.empty() ? 0xffffffu : colour_of(face.key);
    add_polygons(polys, face.shape, kCut, rgb, f);  // neighbours meet under the curve between them
    // Where two curves run closer than the cut's width no face lies between them: an underlay of
    // every face grown further fills that strip with a neighbour's colour, hidden elsewhere.
    if (!face.key.empty()) add_polygons(under, face.shape, 2.5 * kCut, rgb, f);
  }
  if (polys.rows.empty()) polys.rows.push_back({NAN, NAN, NAN});
  if (under.rows.empty()) under.rows.push_back({NAN, NAN, NAN});
  data.push_back(under);
  if (cells.rows.empty()) cells.rows.push_back({NAN, NAN, NAN, NAN, NAN, NAN, 0.0});
  data.push_back(polys);
  data.push_back(cells);
  int i = 0;
  bool sliding = false, grazing = false;  // drawn, so in the legend
  for (const EventCurve& c : m.curves) {
    PlotData d{"c" + std::to_string(i) + ".dat", {}};
    for (const auto& p : c.points) d.rows.push_back({p[0], p[1]});
    data.push_back(d);
    const bool graze = c.kind == EventKind::grazing;
    (graze ? grazing : sliding) = true;
    lines << ", '" << d.name << "' w l lw 1.6 " << curve_style(graze ? LineCode::grazing_curve : LineCode::sliding_curve) << " t ''";
    ++i;
  }
  std::ostringstream bif_labels, bif_keys;
  std::size_t bif_kinds = 0;
  bifurcation_lines(m, data, lines, bif_labels, bif_keys, bif_kinds);
  PlotData cd{"codim2.dat", {}};
  for (const auto* set : {&m.curves, &m.bifurcations})
    for (const EventCurve& c : *set)
      for (const Codim2Point& p : c.codim2) cd.rows.push_back({p.x, p.y});
  const bool codim2 = !cd.rows.empty();
  if (!codim2) cd.rows.push_back({NAN, NAN});
  data.push_back(cd);
  const std::string title = "regions of periodic motions in (" + param_text(xn) + ", " + param_text(yn) + "): event curves by continuation\n" +
                            scene_title(m.params, {w.x, w.y});
  // Margins in the canvas's pixels (plot.hpp): the legend right of the map, or below it in a column.
  const Canvas c = figure_canvas(path, 1400, 1000, po, 0.8, 1.2);
  const std::size_t entries = fill.size() + 4 + bif_kinds;
  // The widest legend text: of the line code's entries drawn, and of the regions' swatches.
  std::size_t chars = std::string(bif_kinds ? "PD (period doubling)" : "codimension 2").size();
  for (const auto& [key, rgb] : fill) chars = std::max(chars, visible_length(label_text(key)));
  const double entry_px = c.em * (chars + 6.0);
  const int per_row = std::max(1, static_cast<int>((c.width - 4.0 * c.em) / entry_px));
  const double below_px = c.narrow ? kKeyRow * c.line * std::ceil(double(entries) / per_row) + 0.8 * c.line : 0.0;
  const double left = c.x(5.5 * c.em + 1.5 * c.line), right = 1.0 - c.x(c.narrow ? 2.0 * c.em : entry_px + c.em),
               bottom = c.y(3.0 * c.line + below_px), top = 1.0 - c.y(c.line * (1.9 + std::count(title.begin(), title.end(), '\n')));
  std::ostringstream gp;
  gp << c.terminal << gnuplot_output() << "set title " << gnuplot_quote(title) << "\n"
     << "set lmargin at screen " << left << "\nset rmargin at screen " << right << "\nset bmargin at screen " << bottom
     << "\nset tmargin at screen " << top << "\n"
     << axis_script("x", f.x) << axis_script("y", f.y) << "set xlabel " << gnuplot_quote(param_text(xn)) << "\nset ylabel " << gnuplot_quote(param_text(yn))
     << "\nset grid front lc rgb 'gray70'\n"
     << (c.narrow ? "set key at screen 0.5, screen " + num(c.y(below_px)) + " center top horizontal maxcols " + std::to_string(per_row) + " spacing 0.9\n"
                  : std::string("set key outside right top\n"))
     << "set style fill solid 1.0 noborder\n"
     << face_labels(regions, f, c.width * (right - left), c.height * (top - bottom)) << bif_labels.str();
  keys << legend_keys(fill);
  if (undecided) keys << ", 1/0 w boxes fs empty border lc rgb 'gray60' t 'undecided (white)'";
  // No white seams: the underlay first; then each face, also stroked in its own fill colour (two
  // abutting antialiased fills leave a light seam, which the stroke covers; the cells overlap).
  gp << "plot 'under.dat' u 1:2:3 w filledcurves closed lc rgb variable t '', 'regions.dat' u 1:2:3 w filledcurves closed lc rgb variable t '', "
     << "'regions.dat' u 1:2:3 w l lw 1 lc rgb variable t '', "
     << "'cells.dat' u 1:2:3:4:5:6:7 w boxxyerror fs solid 1.0 noborder lc rgb variable t ''" << lines.str()
     << ", 'codim2.dat' w p pt 6 ps 1.2 lw 1.5 lc rgb 'black' t '" << (codim2 ? "codimension 2" : "") << "'"
     << (sliding ? ", 1/0 w l lw 1.6 " + curve_style(LineCode::sliding_curve) + " t 'SB (sliding)'" : std::string())
     << (grazing ? ", 1/0 w l lw 1.6 " + curve_style(LineCode::grazing_curve) + " t 'GB (grazing)'" : std::string()) << bif_keys.str()
     << keys.str()
     << "\n";
  return run_gnuplot(gp.str(), data, path, po.keep_dir);
}

}  // namespace stickslip::cli
