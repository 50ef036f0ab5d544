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

// Looks for the first root of G in (a.t, b.t]. G(a) > 0, or a is the segment's start with
// G(a) = 0 and G leaving into G > 0 (G'(a) > 0, or G'(a) = 0 and G''(a) > 0).
//   at(τ)      -> RootSample, an accurate direct evaluation;
//   bound3(a, b) -> M3 ≥ sup |G'''| on [a.t, b.t].
template <class At, class Bound3>
std::optional<RootBracket> first_root_in(const RootSample& a, const RootSample& b, At&& at, Bound3&& bound3,
                                         RootSearchStats& stats, int depth = 0, int budget = -1) {
  if (budget < 0) budget = stats.bisections + 512;  // per step: a long flight may graze many times
  using root_detail::lipschitz_high;
  using root_detail::lipschitz_low;
  const double h = b.t - a.t;
  const double M3 = bound3(a, b);
  const double lo2 = lipschitz_low(a.g2, b.g2, M3, h);
  const double hi2 = lipschitz_high(a.g2, b.g2, M3, h);
  const double M2 = std::max(std::abs(lo2), std::abs(hi2));
  const double lo1 = lipschitz_low(a.g1, b.g1, M2, h);
  const double hi1 = lipschitz_high(a.g1, b.g1, M2, h);
  const double M1 = std::max(std::abs(lo1), std::abs(hi1));
  const double lo0 = lipschitz_low(a.g, b.g, M1, h);

  auto decreasing_to_b = [&](const RootSample& from) -> std::optional<RootBracket> {
    if (b.g <= 0.0) return RootBracket{from, b};
    return std::nullopt;
  };
  auto extremum = [&]() {  // the unique root of G' in (a, b)
    return root_detail::monotone_root(a, b, at, [](const RootSample& s, double& v, double& dv, double& d2v) {
      v = s.g1;
      dv = s.g2;
      d2v = 0.0;
    }, stats);
  };

  if (lo0 > 0.0) return std::nullopt;                        // 1. G > 0 throughout
  if (lo1 > 0.0) return std::nullopt;                        // 2. G increasing from G(a) ≥ 0
  if (hi1 < 0.0) return decreasing_to_b(a);                  // 2. G decreasing
  if (lo2 > 0.0) {                                           // 3. G convex
    if (a.g1 >= 0.0) return std::nullopt;
    if (b.g1 <= 0.0) return decreasing_to_b(a);
    const RootSample e = extremum();                         // the minimum
    if (e.g <= 0.0) return RootBracket{a, e};
    return std::nullopt;
  }
  if (hi2 < 0.0) {                                           // 3. G concave
    if (a.g1 <= 0.0) return decreasing_to_b(a);
    if (b.g1 >= 0.0) return std::nullopt;
    if (b.g > 0.0) return std::nullopt;
    return RootBracket{extremum(), b};                       // past the maximum, G decreases
  }
  // 4. Bisect, within a depth and a total budget (loose bounds on a wild flow must not explode).
  if (depth >= 48 || stats.bisections >= budget) {           // degenerate: cannot decide
    stats.degenerate = true;
    return std::nullopt;
  }
  ++stats.bisections;
  ++stats.evaluations;
  const RootSample m = at(a.t + 0.5 * h);
  if (m.g <= 0.0 && a.t + 0.5 * h > a.t) {
    // G dips to or below zero at the midpoint: the first root lies in (a, m].
    if (auto r = first_root_in(a, m, at, bound3, stats, depth + 1, budget)) return r;
    stats.degenerate = true;  // only rounding at a tangency gets here; the root is in (a, m]
    return RootBracket{a, m};
  }
  if (auto r = first_root_in(a, m, at, bound3, stats, depth + 1, budget)) return r;
  return first_root_in(m, b, at, bound3, stats, depth + 1, budget);
}

// The root inside a bracket from first_root_in, to full precision.
template <class At>
RootSample locate_root(const RootBracket& br, At&& at, RootSearchStats& stats) {
  return root_detail::monotone_root(br.lo, br.hi, at, [](const RootSample& s, double& v, double& dv, double& d2v) {
    v = s.g;
    dv = s.g1;
    d2v = s.g2;
  }, stats);
}

}  // namespace stickslip
