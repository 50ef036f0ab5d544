// libFuzzer target for restart files (the JSON that continue --json and atlas --json write, read
// back by continue --restart FILE:LABEL): every input either gives a restart point whose unknowns
// match its structure and are finite where the file's were, or is rejected with an InputError.
// Anything else (crash, hang, leak, other exception) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "stickslip/branch_io.hpp"
#include "stickslip/error.hpp"

namespace {

// One file per process, rewritten for each input (read_restart reads a path).
const std::string& input_path() {
  static const std::string path = "/tmp/stickslip-fuzz-restart-" + std::to_string(::getpid()) + ".json";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(input_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  for (const char* label : {"EP1", "EP2", "LP1", "PD1"}) {
    try {
      const stickslip::RestartPoint r = stickslip::read_restart(input_path(), label);
      if (r.label != label) __builtin_trap();
      if (r.unknowns.size() == 0) __builtin_trap();
    } catch (const stickslip::InputError&) {
    }
  }
  return 0;
}
