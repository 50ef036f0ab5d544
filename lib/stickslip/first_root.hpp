// The first root of a smooth scalar function G(τ) along a segment, certified: no earlier root
// can be missed.
//
// The argument. On an interval [a, b] of length h we know G, G', G'' at both ends and a bound
// M3 ≥ sup |G'''| on [a, b]. A function with Lipschitz constant L satisfies
// f ≥ (f(a) + f(b) - L h)/2 on [a, b]; applied to G'' (L = M3), then G' (L = the bound on |G''|
// just found), then G, this gives lower and upper bounds of G'', G', G on the interval.
//   1. G bounded below by a positive number: no root.
//   2. G' of one sign: G is monotone; a root exists iff G(b) ≤ 0, and it is unique.
//   3. G'' of one sign: G' is monotone, so G has at most one interior extremum; if G' changes
//      sign we locate the extremum τe (the unique root of G') and decide from the sign of G(τe)
//      which monotone piece holds the unique first root, if any. This is the interior-extremum
//      test that makes near-grazing flights exact: the minimum is found and evaluated, not
//      sampled.
//   4. Otherwise bisect. Every point has G, G' or G'' nonzero unless the tangency is degenerate
//      (G = G' = G'' = 0), so the bounds shrink with h and the recursion ends; a depth limit and a
//      budget of bisections report the degenerate case instead of looping.
// The caller walks the segment in steps and calls first_root_in on each step.
#pragma once

#include <cmath>
#include <optional>

namespace stickslip {

// G and its first two derivatives at τ, plus the state that produced them (used by bounds).
struct RootSample {
  double t = 0.0;
  double g = 0.0;
  double g1 = 0.0;
  double g2 = 0.0;
  double x = 0.0;
  double y = 0.0;
};

// A bracket [lo, hi] with G(lo) ≥ 0 ≥ G(hi), G monotone on it, holding the first root.
struct RootBracket {
  RootSample lo;
  RootSample hi;
};

struct RootSearchStats {
  int evaluations = 0;    // direct evaluations of G
  int bisections = 0;
  bool degenerate = false;  // depth limit hit: a degenerate tangency could not be decided
};

namespace root_detail {

// The root in [0, 1] of the cubic Hermite interpolant of v with values v0, v1 and slopes
// m0, m1 (already scaled by the interval length); a few Newton steps from the secant point.
inline double hermite_root(double v0, double v1, double m0, double m1) {
  double s = (v0 != v1) ? v0 / (v0 - v1) : 0.5;
  if (!(s > 0.0 && s < 1.0)) s = 0.5;
  for (int it = 0; it < 6; ++it) {
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    const double f = h00 * v0 + h10 * m0 + h01 * v1 + h11 * m1;
    const double df = (6 * s2 - 6 * s) * v0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * v1 + (3 * s2 - 2 * s) * m1;
    if (df == 0.0) break;
    const double next = s - f / df;
    if (!(next > 0.0 && next < 1.0)) break;
    s = next;
  }
  return s;
}

// The unique root of a monotone quantity v on [l, r], v(l) and v(r) of opposite signs (or zero);
// `sel(sample, v, dv, d2v)` picks v and its first two derivatives from a sample (d2v = 0 when
// unknown). Safeguarded Halley (Newton when d2v = 0) from the Hermite estimate; returns the
// last evaluated sample, which is within a few ulps of the root.
template <class At, class Sel>
RootSample monotone_root(RootSample l, RootSample r, At&& at, Sel&& sel, RootSearchStats& stats) {
  double vl, dl, vr, dr, unused;
  sel(l, vl, dl, unused);
  sel(r, vr, dr, unused);
  if (vl == 0.0) return l;
  if (vr == 0.0) return r;
  const double width = r.t - l.t;
  double t = l.t + width * hermite_root(vl, vr, dl * width, dr * width);
  RootSample s = l;
  for (int it = 0; it < 100; ++it) {
    s = at(t);
    ++stats.evaluations;
    double v, dv, d2v;
    sel(s, v, dv, d2v);
    if (v == 0.0) return s;
    if ((v > 0.0) == (vl > 0.0)) {
      l = s;
      vl = v;
    } else {
      r = s;
      vr = v;
    }
    const double den = 2.0 * dv * dv - v * d2v;
    double next = (den != 0.0) ? t - 2.0 * v * dv / den : 0.5 * (l.t + r.t);
    if (!(next > l.t && next < r.t)) next = 0.5 * (l.t + r.t);
    if (std::abs(next - t) <= 1e-15 * std::abs(t) || r.t - l.t <= 1e-15 * std::abs(t)) return s;
    t = next;
  }
  return s;
}

inline double lipschitz_low(double fa, double fb, double L, double h) { return 0.5 * (fa + fb - L * h); }
inline double lipschitz_high(double fa, double fb, double L, double h) { return 0.5 * (fa + fb + L * h); }

}  // namespace root_detail

namespace root_detail {

enum class Verdict { root, none, undecided };

// The certified search of first_root_in below; `out` receives the bracket when a root is found.
template <class At, class Bound3>
Verdict search(const RootSample& a, const RootSample& b, At&& at, Bound3&& bound3, RootSearchStats& stats, int depth,
               int budget, RootBracket& out) {
  const double h = b.t - a.t;
  const double M3 = bound3(a, b);
  const double lo2 = lipschitz_low(a.g2, b.g2, M3, h);
  const double hi2 = lipschitz_high(a.g2, b.g2, M3, h);
  const double M2 = std::max(std::abs(lo2), std::abs(hi2));
  const double lo1 = lipschitz_low(a.g1, b.g1, M2, h);
  const double hi1 = lipschitz_high(a.g1, b.g1, M2, h);
  const double M1 = std::max(std::abs(lo1), std::abs(hi1));
  const double lo0 = lipschitz_low(a.g, b.g, M1, h);

  auto bracket = [&](const RootSample& lo, const RootSample& hi) {
    out = RootBracket{lo, hi};
    return Verdict::root;
  };
  // "No root" from the bounds, unless G(b) ≤ 0 says otherwise: the bounds take G' and G'' as
  // computed, whose rounding can make a flat G look monotone. The root is then still in (a, b],
  // and any root there is as good as another: rounding decides between them.
  // Where G decreases from a the answer is the same: the root is in (a, b] exactly when G(b) ≤ 0.
  auto none = [&]() { return b.g <= 0.0 ? bracket(a, b) : Verdict::none; };
  auto extremum = [&]() {  // the unique root of G' in (a, b)
    return monotone_root(a, b, at, [](const RootSample& s, double& v, double& dv, double& d2v) {
      v = s.g1;
      dv = s.g2;
      d2v = 0.0;
    }, stats);
  };

  if (lo0 > 0.0) return none();                              // 1. G > 0 throughout
  if (lo1 > 0.0) return none();                              // 2. G increasing from G(a) ≥ 0
  if (hi1 < 0.0) return none();                              // 2. G decreasing
  if (lo2 > 0.0) {                                           // 3. G convex
    if (a.g1 >= 0.0) return none();
    if (b.g1 <= 0.0) return none();                          // decreasing throughout
    const RootSample e = extremum();                         // the minimum
    if (e.g <= 0.0) return bracket(a, e);
    return none();
  }
  if (hi2 < 0.0) {                                           // 3. G concave
    if (a.g1 <= 0.0) return none();                          // decreasing throughout
    if (b.g1 >= 0.0 || b.g > 0.0) return none();
    return bracket(extremum(), b);                           // past the maximum, G decreases
  }
  // 4. Bisect, within a depth and a total budget (loose bounds on a wild flow must not explode).
  const double tm = a.t + 0.5 * h;
  if (!(tm > a.t && tm < b.t)) return none();                // at the resolution of t: only the ends exist
  if (depth >= 48 || stats.bisections >= budget) return Verdict::undecided;
  ++stats.bisections;
  ++stats.evaluations;
  const RootSample m = at(tm);
  const Verdict left = search(a, m, at, bound3, stats, depth + 1, budget, out);
  // An undecided left half leaves open whether the first root is there, so a root further right
  // would not be certified first. (With G(m) ≤ 0 the left half always holds a root.)
  if (left != Verdict::none || m.g <= 0.0) return left;
  return search(m, b, at, bound3, stats, depth + 1, budget, out);
}

}  // namespace root_detail

// Looks for the first root of G in (a.t, b.t]. G(a) > 0, or a is the segment's start with
// G(a) = 0 and G leaving into G > 0 (G'(a) > 0, or G'(a) = 0 and G''(a) > 0).
//   at(τ)      -> RootSample, an accurate direct evaluation;
//   bound3(a, b) -> M3 ≥ sup |G'''| on [a.t, b.t].
// A bracket holds the first root (G is monotone on it, up to rounding). Nullopt with
// stats.degenerate set: a degenerate tangency left undecided whether a root comes first.
template <class At, class Bound3>
std::optional<RootBracket> first_root_in(const RootSample& a, const RootSample& b, At&& at, Bound3&& bound3,
                                         RootSearchStats& stats) {
  RootBracket br;
  // The budget is per step: a long flight may graze many times.
  switch (root_detail::search(a, b, at, bound3, stats, 0, stats.bisections + 512, br)) {
    case root_detail::Verdict::root: return br;
    case root_detail::Verdict::undecided: stats.degenerate = true; return std::nullopt;
    case root_detail::Verdict::none: break;
  }
  return std::nullopt;
}

// The root inside a bracket from first_root_in, to full precision.
template <class At>
RootSample locate_root(const RootBracket& br, At&& at, RootSearchStats& stats) {
  RootSample lo = br.lo, hi = br.hi;
  // A bracket from the segment's start has G(lo) = 0 there, at the departure, not at the root:
  // halve towards the start until G > 0 (Halley from a tiny G there would converge to the
  // departure, where G underflows). G ≤ 0 all the way down: the departure is below rounding.
  for (int i = 0; lo.g == 0.0; ++i) {
    if (i == 200) {
      stats.degenerate = true;
      return hi;
    }
    const RootSample m = at(lo.t + 0.5 * (hi.t - lo.t));
    ++stats.evaluations;
    (m.g > 0.0 ? lo : hi) = m;
  }
  return root_detail::monotone_root(lo, hi, at, [](const RootSample& s, double& v, double& dv, double& d2v) {
    v = s.g;
    dv = s.g1;
    d2v = s.g2;
  }, stats);
}

}  // namespace stickslip
