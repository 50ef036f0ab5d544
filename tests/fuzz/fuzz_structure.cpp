// libFuzzer target for the structure parser (Debian's clang, -fsanitize=fuzzer,address,undefined).
// Every input either parses, and then its canonical text parses back to an equal structure, or is
// rejected with an InputError; anything else (crash, hang, leak, other exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stickslip/structure.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stickslip::Structure s = stickslip::Structure::parse(text);
    const stickslip::Structure back = stickslip::Structure::parse(s.str());
    if (!(back == s) || back.str() != s.str()) __builtin_trap();
  } catch (const stickslip::InputError&) {
  }
  return 0;
}
