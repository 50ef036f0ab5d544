// Writes the engine's outputs on the paper's scene (engine_outputs.hpp) into a folder: the files
// of tests/reference/engine/ (see its README for how they were produced).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "engine_outputs.hpp"

using namespace stickslip;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_engine_reference DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream out(dir / name);
    out << text;
    out.close();
    if (!out) {
      std::cerr << "cannot write " << (dir / name).string() << '\n';
      std::exit(1);
    }
  };
  write("atlas-default.csv", testing::atlas_text(map_range(Parameters::paper(), {0.536, 90.33})));
  for (const auto& [name, w] : testing::guide_windows()) {
    const RegionMap m = testing::guide_map(w);
    write(std::string("regions-") + name + "-curves.csv", testing::curves_text(m));
    write(std::string("regions-") + name + "-labels.csv", testing::labels_text(m));
  }
  return 0;
}
