#include "plot_labels.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace stickslip::cli {

double Axis::fraction(double v) const { return log ? std::log(v / lo) / std::log(hi / lo) : (v - lo) / (hi - lo); }

double Axis::value(double f) const { return log ? lo * std::pow(hi / lo, f) : lo + f * (hi - lo); }

std::vector<double> spread_labels(const std::vector<double>& at, double gap, double lo, double hi) {
  const std::size_t n = at.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return at[a] < at[b]; });
  // p_i = q_i + i gap turns "p_{i+1} - p_i >= gap" into "q nondecreasing": the least-squares q is
  // the isotonic regression of at_i - i gap, found by pooling adjacent violators.
  struct Pool {
    double sum;
    std::size_t count;
    double mean() const { return sum / count; }
  };
  std::vector<Pool> pools;
  for (std::size_t i = 0; i < n; ++i) {
    pools.push_back({at[order[i]] - i * gap, 1});
    while (pools.size() > 1 && pools[pools.size() - 2].mean() > pools.back().mean()) {
      pools[pools.size() - 2].sum += pools.back().sum;
      pools[pools.size() - 2].count += pools.back().count;
      pools.pop_back();
    }
  }
  std::vector<double> q;
  for (const Pool& p : pools) q.insert(q.end(), p.count, p.mean());
  // Within [lo, hi] where the labels fit: p_i in [lo, hi] is q_i in [lo, hi - (n-1) gap], and
  // the isotonic fit under such bounds is the unbounded one clamped to them.
  if (n && lo + (n - 1) * gap <= hi)
    for (double& v : q) v = std::clamp(v, lo, hi - (n - 1) * gap);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[order[i]] = q[i] + i * gap;
  return out;
}

bool LabelBox::overlaps(const LabelBox& o) const {
  return std::abs(x - o.x) < 0.5 * (w + o.w) && std::abs(y - o.y) < 0.5 * (h + o.h);
}

bool LabelBox::inside(double x0, double x1, double y0, double y1) const {
  return x - 0.5 * w >= x0 && x + 0.5 * w <= x1 && y - 0.5 * h >= y0 && y + 0.5 * h <= y1;
}

std::vector<bool> place_labels(const std::vector<LabelBox>& boxes) {
  std::vector<bool> keep(boxes.size(), false);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    bool free = boxes[i].inside(0.0, 1.0, 0.0, 1.0);
    for (std::size_t j = 0; free && j < i; ++j) free = !(keep[j] && boxes[i].overlaps(boxes[j]));
    keep[i] = free;
  }
  return keep;
}

std::string log_ticks(const char* axis, const Axis& a) {
  if (!a.log) return "";
  auto ticks = [&](const std::vector<double>& mantissas) {
    std::vector<double> t;
    for (double decade = std::pow(10.0, std::floor(std::log10(a.lo))); decade <= a.hi * (1 + 1e-12); decade *= 10.0)
      for (double m : mantissas)
        if (m * decade >= a.lo * (1 - 1e-12) && m * decade <= a.hi * (1 + 1e-12)) t.push_back(m * decade);
    return t;
  };
  std::vector<double> t = ticks({1.0, 2.0, 5.0});
  if (t.size() < 3) t = ticks({1, 2, 3, 4, 5, 6, 7, 8, 9});
  if (t.size() > 12) t = ticks({1.0});
  std::ostringstream os;
  os.precision(6);
  os << "set logscale " << axis << "\nset " << axis << "tics (";
  for (std::size_t i = 0; i < t.size(); ++i) os << (i ? ", " : "") << '"' << t[i] << "\" " << t[i];
  os << ")\n";
  return os.str();
}

}  // namespace stickslip::cli
