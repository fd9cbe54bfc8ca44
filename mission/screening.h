#pragma once
// The screened evaluation's search for I_max, the largest gain of a decision (docs/model.md 23).

#include <vector>

namespace vantage::mission {

// The re-checked candidates whose screen tells how the screen errs for the holders of I_max:
// those with at least this share of the largest screened gain.
inline constexpr double kImaxContenderShare = 0.5;

// The candidates still to evaluate exactly so that I_max is an exact gain. Of the candidates in
// `valid` (indices into the arrays) that are not exact yet (`is_exact[i]` 0), those whose screened
// gain, times the largest ratio exact[i] / screened[i] over the exact contenders (screened gain
// at least kImaxContenderShare of the largest among `valid`) and times 1 + margin, exceeds the
// largest exact gain; in the order of `valid`. Empty when none is exact, or no exact contender
// has a positive ratio.
std::vector<int> imaxContenders(const std::vector<int>& valid, const std::vector<double>& screened,
                                const std::vector<double>& exact, const std::vector<char>& is_exact,
                                double margin);

}  // namespace vantage::mission
