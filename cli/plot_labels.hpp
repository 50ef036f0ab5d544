// Placing a figure's labels so that none overlaps another, and its axes' ticks: pure functions of
// positions in the figure's own fractions (0..1 across the plot), tested on their own.
#pragma once

#include <string>
#include <vector>

namespace stickslip::cli {

// An axis as drawn: its ends and whether it is logarithmic, with the fraction of the way across
// that a value sits at.
struct Axis {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  double fraction(double v) const;
  double value(double fraction) const;
};

// Labels along a line (the event values above a frame): positions as close to `at` as possible
// (least squares), in the same order, at least `gap` apart, within [lo, hi] where there is room.
// `at` need not be sorted; the result is in the order of `at`.
std::vector<double> spread_labels(const std::vector<double>& at, double gap, double lo = 0.0, double hi = 1.0);

// A label's box in the figure's fractions: centre and size.
struct LabelBox {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  bool overlaps(const LabelBox& o) const;
  bool inside(double x0, double x1, double y0, double y1) const;
};

// Which labels to draw, in the order of preference given: a label is kept when it lies inside
// the unit square and overlaps none kept before it.
std::vector<bool> place_labels(const std::vector<LabelBox>& boxes);

// gnuplot's "set logscale" and "set tics (...)" for a log axis: ticks at 1, 2 and 5 times the
// powers of ten inside [lo, hi], or every integer multiple when that leaves fewer than three, or
// only the powers of ten when there would be more than twelve. Empty for a linear axis.
std::string log_ticks(const char* axis, const Axis& a);

}  // namespace stickslip::cli
