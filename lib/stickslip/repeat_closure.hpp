// The repeats of a simulator's switching points, for its steady-state detection (one mass:
// lib/simulator.cpp; several masses: lib/system_simulator.cpp). A point type P has `phase`;
// `same(a, b)` says whether two points start the same segment, `change(a, b)` is the largest
// relative change of the state from a to b.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace stickslip::repeats {

// The closure of the last 2n switching points ending before index `end` (a repeat of n
// segments): the largest relative change in the state and in phase over one repeat, with the
// repeat's periods N. Nullopt when the segments do not repeat or the phases do not advance by
// whole periods. Without forcing (`autonomous`) the period is free: every point must advance by
// the same phase, N = 1.
template <class P, class Same, class Change>
std::optional<std::pair<double, long>> closure(const std::vector<P>& pts, long end, long n, bool autonomous, Same same,
                                               Change change) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (end < 2 * n) return std::nullopt;
  long N = -1;
  double worst = 0.0;
  const double advance = pts[end - 1].phase - pts[end - 1 - n].phase;
  for (long j = end - n; j < end; ++j) {
    const P &a = pts[j - n], &b = pts[j];
    if (!same(a, b)) return std::nullopt;
    const double dphi = b.phase - a.phase;
    double target = advance;
    if (autonomous) {
      if (!(advance > 0.0)) return std::nullopt;
      N = 1;
    } else {
      const long Nj = std::lround(dphi / kTwoPi);
      if (Nj < 1 || (N >= 0 && Nj != N)) return std::nullopt;
      N = Nj;
      target = kTwoPi * Nj;
    }
    worst = std::max({worst, change(a, b), std::abs(dphi - target) / target});
  }
  return std::make_pair(worst, N);
}

// A repeat of n segments whose word is a shorter word repeated may be a transient still
// converging to that shorter orbit (a multiplier near -1 alternates, so every second return
// closes first). The shorter repeat's closure tells: a genuine orbit of n segments keeps it (it
// measures the orbit), a transient shrinks it. Shrinking by a tenth over the last 20 repeats of n
// is not settled yet; a genuine orbit still converging itself is only delayed by this.
// Fewer repeats than this behind the last cannot tell a slow approach (a multiplier of modulus
// 0.997 shrinks the shorter closure by 10 % only over some 40 of its own returns) from an orbit.
constexpr long kConvergenceRepeats = 5;

template <class P, class Same, class Change>
bool shorter_orbit_converging(const std::vector<P>& pts, long n, bool autonomous, Same same, Change change) {
  const long J = static_cast<long>(pts.size());
  for (long m = 1; m < n; ++m) {
    if (n % m) continue;
    const auto now = closure(pts, J, m, autonomous, same, change);
    if (!now) continue;  // the word is not a repetition of m segments
    // The furthest repeat back (up to 20) whose segments still repeat: the start of a run may not.
    long back = std::min<long>(20, (J - 2 * m) / n);
    std::optional<std::pair<double, long>> past;
    for (; back >= kConvergenceRepeats; --back)
      if ((past = closure(pts, J - back * n, m, autonomous, same, change))) break;
    if (!past) return true;  // too short a history to tell
    if (now->first < 0.9 * past->first) return true;
  }
  return false;
}

}  // namespace stickslip::repeats
