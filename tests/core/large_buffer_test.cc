#include "core/large_buffer.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

namespace vantage {
namespace {

// Blocks below and above the threshold hold what is written, grow with their content, and a
// copy is a copy.
TEST(LargeBufferAllocator, SmallAndLargeBlocksHoldTheirData) {
  for (const std::size_t bytes : {std::size_t{1000}, kLargeBufferBytes, 3 * kLargeBufferBytes + 12}) {
    std::vector<std::uint32_t, LargeBufferAllocator<std::uint32_t>> v(bytes / 4);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](std::uint32_t x) { return x == 0; }));  // value-initialised
    std::iota(v.begin(), v.end(), 7u);
    v.resize(2 * v.size(), 5u);  // moves into a larger block
    for (std::size_t i = 0; i < v.size() / 2; ++i) ASSERT_EQ(v[i], 7u + i);
    EXPECT_EQ(v.back(), 5u);
    auto copy = v;
    copy[0] = 1;
    EXPECT_EQ(v[0], 7u);
    v.clear();
    v.shrink_to_fit();
  }
}

}  // namespace
}  // namespace vantage
