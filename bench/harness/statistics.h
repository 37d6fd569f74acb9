// Small statistics of repeated timings: the median (robust to the odd slow repetition when
// other processes share the cores) and the least-squares slope of log y against log x (the
// exponent of a power law y ~ x^p fitted to a scaling curve).
#pragma once

#include <vector>

namespace bench {

// Median of the values (mean of the middle two for an even count); NaN for none.
double Median(std::vector<double> values);

// Least-squares p in log y = p log x + b over the pairs with x > 0 and y > 0; NaN for fewer
// than two such pairs or all x equal.
double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace bench
