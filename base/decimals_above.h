#ifndef VISIM_BASE_DECIMALS_ABOVE_H_
#define VISIM_BASE_DECIMALS_ABOVE_H_

#include <cmath>

namespace visim {

// The fewest decimals, from `min_decimals` up to 6, with which `value` rounds to a number above
// `bound`: a message that says a value is over its limit then shows it ("0.013 m/s, limit
// 0.01", "179.96 deg, above the 179.9 deg bound") instead of "0.0, limit 0.0".
inline int DecimalsAbove(double value, double bound, int min_decimals = 1) {
  int decimals = min_decimals;
  while (decimals < 6 &&
         std::round(value * std::pow(10.0, decimals)) / std::pow(10.0, decimals) <= bound) {
    ++decimals;
  }
  return decimals;
}

}  // namespace visim

#endif  // VISIM_BASE_DECIMALS_ABOVE_H_
