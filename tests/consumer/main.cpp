// The guide's C++ example (docs/guide.md, "Using the library from C++"): continue the branch a run
// file describes ([orbit] and [continue], as `stickslip continue --scene FILE` does) and print its ends.
#include <iostream>
#include <stickslip/stickslip.hpp>  // the whole library

int main(int argc, char** argv) try {
  const stickslip::Scene scene = stickslip::read_scene(argc > 1 ? argv[1] : "run.toml");
  const stickslip::ContinueRun run = stickslip::continue_run(scene);  // structure, start, options
  const stickslip::Branch b = stickslip::continue_branch(run.structure, run.params, run.options, run.seed);
  if (!b.ok()) return std::cerr << b.reason << '\n', 1;
  for (const stickslip::BranchEnd& e : b.ends) std::cout << e.brief() << '\n';
} catch (const stickslip::InputError& e) {  // a bad file: its name, line and key
  return std::cerr << e.what() << '\n', 2;
}
