// A libFuzzer program for one target (ECPD_FUZZ_TARGET, a name of fuzz_targets.h). Built by a
// clang configuration with -DECPD_FUZZ=ON; README, "Fuzzing", has the commands.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ecpd::fuzz::Target& target = ecpd::fuzz::target(ECPD_FUZZ_TARGET);
  target.parse(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
