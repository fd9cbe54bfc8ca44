// libFuzzer target: mission files, io::parseConfig with its validation (tests/fuzz/fuzz_inputs.h,
// docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    vantage::fuzz::runMissionYaml(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const vantage::Error&) {  // a refusal: the expected outcome of most inputs
  }
  return 0;
}
