// libFuzzer target: saved maps, io::loadMap on one .vmap file (tests/fuzz/fuzz_inputs.h,
// docs/fuzzing.md). It knows the file only through loadMap and saveMap, except for one hint to
// the mutator below.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    vantage::fuzz::runMap(std::string(reinterpret_cast<const char*>(data), size),
                          vantage::fuzz::scratchFolder());
  } catch (const vantage::Error&) {  // a refusal: the expected outcome of most inputs
  }
  return 0;
}

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

// A .vmap ends with the FNV-1a hash of the bytes before it, which almost every mutation breaks:
// half of the mutants get the hash rewritten, so that the fuzzer also reaches what loadMap does
// after the check. If the format stops ending so, this is only one more mutation.
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  size = LLVMFuzzerMutate(data, size, max_size);
  if (size < 16 || seed % 2 == 0) return size;
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i + 8 < size; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  std::memcpy(data + size - 8, &h, 8);  // little-endian, as saveMap writes it
  return size;
}
