// The guide's C++ example (docs/guide.md, "The C++ library"): read a scene, continue a branch,
// print its ends, write the branch with its provenance.
#include <fstream>
#include <iostream>
#include <stickslip/stickslip.hpp>  // the whole library

namespace ss = stickslip;

int main(int argc, char** argv) try {
  ss::Scene scene;                                     // the paper's scene unless a file is given
  if (argc > 1) scene = ss::read_scene(argv[1]);       // throws ss::InputError naming the key
  scene.params.omega = 52.6;                           // the start of the branch
  const ss::ContinuationOptions co{.param = ss::Param::omega, .tolerance = 1e-10};
  const ss::Branch br = ss::continue_branch(ss::Structure::parse("201"), scene.params, co);
  if (!br.ok()) { std::cerr << br.reason << '\n'; return 1; }
  for (const ss::BranchEnd& e : br.ends) std::cout << e.brief() << '\n';
  nlohmann::json j = ss::branch_json(br);
  j["provenance"] = ss::provenance_json(scene.params, ss::options_json(co), "consumer example");
  if (argc > 2) std::ofstream(argv[2]) << j.dump(1) << '\n';
  std::cout << br.points.size() << " points, " << br.unstable.size() << " unstable stretches; " << ss::version() << '\n';
} catch (const ss::InputError& e) {
  std::cerr << e.what() << '\n';
  return 2;
}
