#include "stickslip/run.hpp"

#include <charconv>
#include <cmath>

#include "stickslip/error.hpp"

namespace stickslip {

namespace {

std::string name(Param p) { return std::string(param_name(p)); }
// The shortest text that reads back to v (52.6, not 52.600000000000001).
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
const char* direction_word(Direction d) { return d == Direction::up ? "up" : d == Direction::down ? "down" : "both"; }

// A bound `to` on its side of the start `from`, and not against the direction.
void check_bound(double from, double to, Param p, Direction d) {
  const std::string at = "the start " + name(p) + " = " + shortest(from);
  if (!std::isfinite(to)) throw InputError("continue: to = " + shortest(to) + " must be a finite number");
  if (to == from) throw InputError("continue: to = " + shortest(to) + " must differ from " + at);
  if ((to < from && d == Direction::up) || (to > from && d == Direction::down))
    throw InputError("continue: to = " + shortest(to) + " lies " + (to < from ? "below " : "above ") + at + ", against direction " +
                     direction_word(d) + " (use direction " + (to < from ? "down" : "up") + " or both)");
}

}  // namespace

ContinuationOptions continuation_options(const Scene& scene) {
  const ContinueSettings c = scene.continuation.value_or(ContinueSettings{});
  ContinuationOptions o;
  o.param = c.param.value_or(o.param);
  o.direction = c.direction.value_or(o.direction);
  o.tolerance = c.tol.value_or(o.tolerance);
  o.corrector = c.solver.value_or(o.corrector);
  if (c.to) {
    const double from = scene.params.get(o.param);
    check_bound(from, *c.to, o.param, o.direction);
    (*c.to > from ? o.upper_bound : o.lower_bound) = *c.to;
  }
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  return o;
}

ContinueRun continue_run(const Scene& scene) {
  if (!scene.structure) throw InputError("continue: the scene names no structure ([orbit] structure)");
  ContinueRun r;
  r.options = continuation_options(scene);
  r.structure = Structure::parse(*scene.structure, scene.periods);
  r.params = scene.params;
  r.seed.solver = r.options.corrector;
  if (scene.guess && scene.guess->size() == 2) r.seed.guess = Eigen::Vector2d((*scene.guess)[0], (*scene.guess)[1]);
  return r;
}

AtlasRun atlas_run(const Scene& scene) {
  const AtlasSettings a = scene.atlas.value_or(AtlasSettings{});
  if (!a.from || !a.to) throw InputError("atlas: the range needs both from and to ([atlas] from, to)");
  // The range itself is map_range's to check (one place, one message).
  AtlasRun r;
  r.params = scene.params;
  r.range = {*a.from, *a.to};
  r.options.param = a.param.value_or(r.options.param);
  if (a.max_word) r.options.max_word = static_cast<std::size_t>(*a.max_word);
  r.options.continuation.tolerance = a.tol.value_or(r.options.continuation.tolerance);
  if (a.structure) r.start = Structure::parse(*a.structure, scene.periods);
  std::string why;
  if (!r.options.is_valid(&why)) throw InputError(why);
  return r;
}

RegionsRun regions_run(const Scene& scene) {
  const RegionsSettings g = scene.regions.value_or(RegionsSettings{});
  if (!g.y || !g.xrange || !g.yrange) throw InputError("regions: the window needs y, xrange and yrange ([regions] y, xrange, yrange)");
  RegionsRun r;
  r.params = scene.params;
  const Param x = g.x.value_or(Param::omega);
  r.options.window = Window{x, *g.y, (*g.xrange)[0], (*g.xrange)[1], (*g.yrange)[0], (*g.yrange)[1]};
  r.options.lines = g.lines.value_or(r.options.lines);
  r.options.columns = g.columns.value_or(r.options.columns);
  r.options.check_points = g.check.value_or(r.options.check_points);
  r.options.seed = g.seed.value_or(r.options.seed);
  std::string why;
  if (!r.options.is_valid(&why)) throw InputError(why);
  return r;
}

}  // namespace stickslip
