// One colour per structure, the same in every figure and every command, and distinct in print and
// for colour-blind readers: a 24-colour palette chosen by greedy max-min CIEDE2000 distance of the
// lines as seen and under simulated deuteranopia (Machado et al. 2009) and of their light fills,
// with lightness 30-70 so that a line reads on white. The paper's structures (21, 201, 20, 0201, (02)^2 01, ...) have fixed slots
// among the most distinct colours; any other takes a free slot by the hash of its canonical text,
// moved to another when it would come closer than kMinDistance to a colour already in the figure.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace stickslip::cli {

// A colour in CIE L*a*b* (D65 white).
struct Lab {
  double L, a, b;
};
// CIEDE2000 (Sharma, Wu & Dalal 2005) of two Lab colours.
double ciede2000(const Lab& p, const Lab& q);

// CIEDE2000 distance of two sRGB colours 0xrrggbb (about 2.3 is a just noticeable difference).
double colour_distance(unsigned a, unsigned b);

// A region map's fill of a line colour: the same hue, lighter.
unsigned fill_of(unsigned rgb);

// The same under simulated deuteranopia (the commonest colour-vision deficiency).
double deuteranope_distance(unsigned a, unsigned b);

class StructureColours {
 public:
  // Below this distance (lines as seen or under deuteranopia, or fills) two colours of one figure
  // are moved apart where the palette has room: all 24 keep it.
  static constexpr double kMinDistance = 7.0;

  // "#rrggbb" for lines; fill() a light version of the same hue for region maps.
  std::string line(const std::string& structure);
  unsigned fill(const std::string& structure);
  unsigned rgb(const std::string& structure);
  // Every entry a figure will draw, given before its colours are asked: the paper's structures
  // among them take their fixed slots first, and the others may also take the fixed slots of
  // paper structures the figure does not hold (a figure of many non-paper entries, such as a
  // region map's coexistence and N-fold regions, has 24 colours to share, not 10).
  void prepare(const std::vector<std::string>& structures);

 private:
  std::size_t slot(const std::string& structure);
  bool usable(std::size_t k) const;
  std::vector<std::pair<std::string, std::size_t>> taken_;
  std::vector<std::string> figure_{};  // prepare()'s entries; empty: the figure is not known
};

// A region map's fill for a label ("0201, N = 1", "0201, N = 1 or 201, N = 1", "NM"): NM light
// grey, a structure the light version of its line colour, coexisting orbits a colour of their own.
unsigned region_fill(StructureColours& colours, const std::string& label);
// The name region_fill colours a label by (the structure of a plain period-one label, else the label).
std::string region_colour_name(const std::string& label);

}  // namespace stickslip::cli
