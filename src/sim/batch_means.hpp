// The standard error of the mean of a correlated series (a free wake's revolution means) by
// non-overlapping batch means (Law & Kelton, Simulation Modeling and Analysis, sec. 9.5.3;
// Flegal & Jones 2010, Ann. Statist. 38(2)): the series is cut into consecutive batches of
// equal length, and the scatter of the batch means gives the standard error. Revolution means
// of a free wake are not independent (the induced power in ground effect at z/R = 0.75 keeps
// an autocorrelation of 0.23 three revolutions apart), so the plain sd / sqrt(n) of the
// revolution means would understate it.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace dustwake::sim {

/// Standard error of the mean of `x` from `batches` (>= 2) consecutive batches of
/// floor(n / batches) values each (the first n mod batches values are left out, the oldest);
/// NaN when a batch would hold fewer than 2 values.
inline double batch_means_standard_error(const std::vector<double>& x, int batches) {
  if (batches < 2) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t per = x.size() / std::size_t(batches);
  if (per < 2) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t skip = x.size() - per * std::size_t(batches);
  std::vector<double> means(std::size_t(batches), 0.0);
  for (std::size_t b = 0; b < means.size(); ++b)
    for (std::size_t i = 0; i < per; ++i) means[b] += x[skip + b * per + i] / double(per);
  double mean = 0.0, square = 0.0;
  for (double m : means) mean += m / double(batches);
  for (double m : means) square += (m - mean) * (m - mean);
  return std::sqrt(square / double(batches - 1) / double(batches));
}

}  // namespace dustwake::sim
