#include "mission/screening.h"

#include <vector>

#include <gtest/gtest.h>

namespace vantage::mission {
namespace {

// By hand: screened gains 100, 95, 90, 88, 50, 10 (candidates 0-5), the first three exact at 80,
// 90 and 85. Contenders (screened >= 50): 0, 1, 2; the largest ratio 90 / 95 = 0.947. With a
// margin of 10 % candidate 3 could hold I_max (88 x 0.947 x 1.1 = 91.7 > 90), 4 could not
// (52.1), nor 5.
TEST(ImaxContenders, ReChecksWhatTheScreensErrorLeavesAbleToHoldTheLargestGain) {
  const std::vector<int> valid = {0, 1, 2, 3, 4, 5};
  const std::vector<double> screened = {100, 95, 90, 88, 50, 10};
  std::vector<double> exact = {80, 90, 85, 0, 0, 0};
  std::vector<char> is_exact = {1, 1, 1, 0, 0, 0};
  EXPECT_EQ(imaxContenders(valid, screened, exact, is_exact, 0.1), std::vector<int>({3}));
  // Without a margin 88 x 0.947 = 83.4 stays below 90: the search would stop there.
  EXPECT_TRUE(imaxContenders(valid, screened, exact, is_exact, 0.0).empty());
  // Candidate 3 exact at 99: the ratio 99 / 88 = 1.125, and 50 x 1.125 x 1.1 = 61.9 < 99: done.
  exact[3] = 99;
  is_exact[3] = 1;
  EXPECT_TRUE(imaxContenders(valid, screened, exact, is_exact, 0.1).empty());
  // A margin of 100 %: 50 x 1.125 x 2 = 112.5 > 99, 10 x 2.25 = 22.5 < 99.
  EXPECT_EQ(imaxContenders(valid, screened, exact, is_exact, 1.0), std::vector<int>({4}));
}

TEST(ImaxContenders, OnlyContendersSetTheRatioAndOnlyValidCandidatesCount) {
  // Candidate 4's ratio (exact 40 for screened 10) would let everything in, but its screened gain
  // is below half of the largest (100): the ratio is candidate 0's, 1.0.
  const std::vector<double> screened = {100, 60, 55, 200, 10};
  const std::vector<double> exact = {100, 0, 0, 0, 40};
  const std::vector<char> is_exact = {1, 0, 0, 0, 1};
  // 3 is not valid (not in the list): neither its screened gain sets the largest nor is it
  // returned.
  EXPECT_TRUE(
      imaxContenders({0, 1, 2, 4}, screened, exact, is_exact, 0.5).empty());  // 60 x 1.5 = 90 < 100
  EXPECT_EQ(imaxContenders({0, 1, 2, 4}, screened, exact, is_exact, 0.7),
            std::vector<int>({1}));  // 102 > 100
  // Nothing exact, or exact gains of zero: no ratio, nothing to search.
  EXPECT_TRUE(imaxContenders({1, 2}, screened, exact, is_exact, 0.1).empty());
  EXPECT_TRUE(imaxContenders({0, 1}, screened, {0, 0, 0, 0, 0}, is_exact, 0.1).empty());
}

}  // namespace
}  // namespace vantage::mission
