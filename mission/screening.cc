#include "mission/screening.h"

#include <algorithm>
#include <cstddef>

namespace vantage::mission {

std::vector<int> imaxContenders(const std::vector<int>& valid, const std::vector<double>& screened,
                                const std::vector<double>& exact, const std::vector<char>& is_exact,
                                double margin) {
  double screen_max = 0;
  for (const int i : valid)
    screen_max = std::max(screen_max, screened[static_cast<std::size_t>(i)]);
  double exact_max = 0, ratio = 0;
  for (const int i : valid) {
    const auto k = static_cast<std::size_t>(i);
    if (!is_exact[k]) continue;
    exact_max = std::max(exact_max, exact[k]);
    if (screened[k] > 0 && screened[k] >= kImaxContenderShare * screen_max)
      ratio = std::max(ratio, exact[k] / screened[k]);
  }
  std::vector<int> out;
  if (!(ratio > 0)) return out;
  const double factor = ratio * (1.0 + margin);
  for (const int i : valid) {
    const auto k = static_cast<std::size_t>(i);
    if (!is_exact[k] && screened[k] * factor > exact_max) out.push_back(i);
  }
  return out;
}

}  // namespace vantage::mission
