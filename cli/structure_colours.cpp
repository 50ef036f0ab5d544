#include "structure_colours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <numbers>

namespace stickslip::cli {

namespace {

// The palette, most distinct first (greedy max-min over the lines as seen and under
// deuteranopia and their region-map fills as seen). Measured (CIEDE2000): the first 14 are at least
// 14.9 apart as lines, 9.0 under deuteranopia and 10.9 as fills; all 24 at least 9.7, 7.7, 7.2.
constexpr unsigned kLines[] = {0x1177bb, 0xbbaa00, 0x990022, 0x22bb99, 0xaa7755, 0x1100ee, 0x664466, 0xff77ee,
                               0x008800, 0x337755, 0x880088, 0xcc00ff, 0x1199aa, 0xdd9999, 0x66aa33, 0xbb77ff,
                               0xcc4488, 0x0044bb, 0xbb88bb, 0xbbaa77, 0xcc6677, 0xbb6600, 0xcc0055, 0xbb2299};
// The share of the hue in a region map's fill (the rest white), so that a label reads on it.
constexpr double kFillShare = 0.55;
// The structures of the paper's scene (its Figs. 12-16) keep these slots in every figure, whatever
// else a figure holds: the 14 most distinct colours, near the hues they had before.
constexpr std::pair<const char*, std::size_t> kFixed[] = {
    {"201", 0},    {"21", 7},       {"20", 3},          {"0201", 2},        {"(02)^2 01", 8}, {"2(01)^2", 1}, {"(20)^2", 10},
    {"(20)^3", 12}, {"2101", 4},     {"(02)^2 (01)^2", 13}, {"(02)^3 01", 5}, {"02(01)^2", 6}, {"(20)^4", 11}, {"2(01)^3", 9}};

double linear(unsigned c8) {
  const double c = c8 / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

Lab lab_of_linear(double r, double g, double b) {
  const double X = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047, Y = 0.2126 * r + 0.7152 * g + 0.0722 * b,
               Z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  return {116.0 * f(Y) - 16.0, 500.0 * (f(X) - f(Y)), 200.0 * (f(Y) - f(Z))};
}

Lab lab(unsigned rgb) { return lab_of_linear(linear(rgb >> 16 & 0xff), linear(rgb >> 8 & 0xff), linear(rgb & 0xff)); }

// Machado, Oliveira & Fernandes (2009), deuteranopia at severity 1, on linear RGB.
Lab deuteranope_lab(unsigned rgb) {
  const double r = linear(rgb >> 16 & 0xff), g = linear(rgb >> 8 & 0xff), b = linear(rgb & 0xff);
  const auto clip = [](double v) { return std::clamp(v, 0.0, 1.0); };
  return lab_of_linear(clip(0.367322 * r + 0.860646 * g - 0.227968 * b), clip(0.280085 * r + 0.672501 * g + 0.047413 * b),
                       clip(-0.011820 * r + 0.042940 * g + 0.968881 * b));
}

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }
double radians(double deg) { return deg * std::numbers::pi / 180.0; }


bool is_fixed(std::size_t k) {
  return std::any_of(std::begin(kFixed), std::end(kFixed), [k](const auto& f) { return f.second == k; });
}

}  // namespace

unsigned fill_of(unsigned c) {
  unsigned out = 0;
  for (int shift : {16, 8, 0})
    out |= static_cast<unsigned>(std::lround(kFillShare * (c >> shift & 0xff) + (1.0 - kFillShare) * 255.0)) << shift;
  return out;
}

double ciede2000(const Lab& p, const Lab& q) {
  const double c7 = std::pow((std::hypot(p.a, p.b) + std::hypot(q.a, q.b)) / 2.0, 7.0);
  const double G = 0.5 * (1.0 - std::sqrt(c7 / (c7 + std::pow(25.0, 7.0))));
  const double a1 = (1.0 + G) * p.a, a2 = (1.0 + G) * q.a;
  const double C1 = std::hypot(a1, p.b), C2 = std::hypot(a2, q.b);
  const auto hue = [](double b, double a) { return a == 0.0 && b == 0.0 ? 0.0 : std::fmod(degrees(std::atan2(b, a)) + 360.0, 360.0); };
  const double h1 = hue(p.b, a1), h2 = hue(q.b, a2);
  double dh = h2 - h1;
  if (C1 * C2 == 0.0) dh = 0.0;
  else if (dh > 180.0) dh -= 360.0;
  else if (dh < -180.0) dh += 360.0;
  const double dH = 2.0 * std::sqrt(C1 * C2) * std::sin(radians(dh / 2.0));
  const double Lm = (p.L + q.L) / 2.0, Cm = (C1 + C2) / 2.0;
  double hm = h1 + h2;
  if (C1 * C2 != 0.0) hm = std::abs(h1 - h2) <= 180.0 ? hm / 2.0 : hm < 360.0 ? (hm + 360.0) / 2.0 : (hm - 360.0) / 2.0;
  const double T = 1.0 - 0.17 * std::cos(radians(hm - 30.0)) + 0.24 * std::cos(radians(2.0 * hm)) +
                   0.32 * std::cos(radians(3.0 * hm + 6.0)) - 0.20 * std::cos(radians(4.0 * hm - 63.0));
  const double cm7 = std::pow(Cm, 7.0);
  const double Rt = -std::sin(radians(60.0 * std::exp(-std::pow((hm - 275.0) / 25.0, 2.0)))) * 2.0 * std::sqrt(cm7 / (cm7 + std::pow(25.0, 7.0)));
  const double Sl = 1.0 + 0.015 * (Lm - 50.0) * (Lm - 50.0) / std::sqrt(20.0 + (Lm - 50.0) * (Lm - 50.0));
  const double Sc = 1.0 + 0.045 * Cm, Sh = 1.0 + 0.015 * Cm * T;
  const double dL = (q.L - p.L) / Sl, dC = (C2 - C1) / Sc, dHs = dH / Sh;
  return std::sqrt(dL * dL + dC * dC + dHs * dHs + Rt * dC * dHs);
}

double colour_distance(unsigned a, unsigned b) { return ciede2000(lab(a), lab(b)); }

double deuteranope_distance(unsigned a, unsigned b) { return ciede2000(deuteranope_lab(a), deuteranope_lab(b)); }

std::size_t StructureColours::slot(const std::string& structure) {
  for (const auto& [name, k] : taken_)
    if (name == structure) return k;
  for (const auto& [name, k] : kFixed)
    if (structure == name) {
      taken_.emplace_back(structure, k);
      return k;
    }
  // The free slots from the one its hash picks (FNV-1a: fixed across runs and machines): the first
  // that keeps kMinDistance from the figure's colours, else the farthest from them.
  std::vector<std::size_t> free;
  for (std::size_t k = 0; k < std::size(kLines); ++k)
    if (usable(k)) free.push_back(k);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : structure) h = (h ^ c) * 1099511628211ull;
  const auto nearest = [&](std::size_t k) {
    double d = INFINITY;
    for (const auto& t : taken_) {
      const unsigned a = kLines[k], b = kLines[t.second];
      d = std::min({d, colour_distance(a, b), deuteranope_distance(a, b), colour_distance(fill_of(a), fill_of(b))});
    }
    return d;
  };
  std::size_t best = free[h % free.size()];
  double best_d = -1.0;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const std::size_t k = free[(h + i) % free.size()];
    const double d = nearest(k);
    if (d >= kMinDistance) {
      best = k;
      break;
    }
    if (d > best_d) best = k, best_d = d;
  }
  taken_.emplace_back(structure, best);
  return best;
}

unsigned StructureColours::rgb(const std::string& structure) { return kLines[slot(structure)]; }

// A slot another structure may take: a free one (taken ones stay candidates, at distance 0, so the
// hash's start does not depend on what the figure took before), or, in a prepared figure, a fixed
// slot of a paper structure the figure does not hold.
bool StructureColours::usable(std::size_t k) const {
  for (const auto& [name, slot] : kFixed)
    if (slot == k) return !figure_.empty() && std::find(figure_.begin(), figure_.end(), name) == figure_.end();
  return true;
}

void StructureColours::prepare(const std::vector<std::string>& structures) {
  figure_ = structures;
  for (const std::string& s : structures)
    if (std::any_of(std::begin(kFixed), std::end(kFixed), [&](const auto& f) { return s == f.first; })) slot(s);
  for (const std::string& s : structures) slot(s);
}

std::string StructureColours::line(const std::string& structure) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%06x", rgb(structure));
  return buf;
}

unsigned StructureColours::fill(const std::string& structure) { return fill_of(rgb(structure)); }

unsigned region_fill(StructureColours& colours, const std::string& label) {
  if (label == "NM") return 0xe4e4e4u;
  // One structure of period one: its own colour (the paper's structures have fixed slots). Its
  // N-fold orbit and orbits that coexist: colours of their own, kept apart from the figure's
  // others (they border the regions of their first structure).
  return colours.fill(region_colour_name(label));
}

std::string region_colour_name(const std::string& label) {
  const std::size_t n = label.find(", N = 1");
  const bool plain = label.find(" or ") == std::string::npos && n != std::string::npos && n + 7 == label.size();
  return plain ? label.substr(0, n) : label;
}

}  // namespace stickslip::cli
