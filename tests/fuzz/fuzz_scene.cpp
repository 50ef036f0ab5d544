// libFuzzer target for scene and run files (TOML): every input either parses, and then the scene
// it gives is written back (scene_toml) and reads back to the same text, and the runs of its
// [continue], [atlas] and [regions] tables are either built or refused with an InputError; or it is
// rejected with an InputError. Anything else (crash, hang, leak, other exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stickslip/error.hpp"
#include "stickslip/run.hpp"
#include "stickslip/scene.hpp"

namespace {

template <class F>
void refused_or_built(F&& f) {
  try {
    f();
  } catch (const stickslip::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  stickslip::Scene scene;
  try {
    scene = stickslip::parse_scene(text, "fuzz");
  } catch (const stickslip::InputError&) {
    return 0;
  }
  const std::string written = stickslip::scene_toml(scene);
  const std::string again = stickslip::scene_toml(stickslip::parse_scene(written, "fuzz-written"));
  if (again != written) __builtin_trap();
  refused_or_built([&] { scene.params.validate(); });
  refused_or_built([&] { (void)stickslip::continue_run(scene); });
  refused_or_built([&] { (void)stickslip::continuation_options(scene); });
  refused_or_built([&] { (void)stickslip::atlas_run(scene); });
  refused_or_built([&] { (void)stickslip::regions_run(scene); });
  return 0;
}
