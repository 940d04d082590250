// The batch-means standard error (src/sim/batch_means.hpp) against values worked by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "sim/batch_means.hpp"

using dustwake::sim::batch_means_standard_error;

TEST_CASE("batch means: a series that alternates within each batch has no batch scatter") {
  std::vector<double> x;
  for (int i = 0; i < 16; ++i) x.push_back(i % 2 ? 3.0 : 1.0);  // every batch of 4 means 2
  CHECK(batch_means_standard_error(x, 4) == doctest::Approx(0.0));
}

TEST_CASE("batch means: a slow swing between batches is the standard error") {
  // Batches of 4 with means 1, 3, 1, 3: sample variance 4 / 3, standard error
  // sqrt(4 / 3 / 4) = 0.57735. The plain sd / sqrt(16) of the values would give 0.258.
  const std::vector<double> x = {1, 1, 1, 1, 3, 3, 3, 3, 1, 1, 1, 1, 3, 3, 3, 3};
  CHECK(batch_means_standard_error(x, 4) == doctest::Approx(std::sqrt(1.0 / 3.0)).epsilon(1e-12));
  // Two leading values beyond a whole number of batches are left out (the oldest).
  std::vector<double> longer = {100.0, -100.0};
  longer.insert(longer.end(), x.begin(), x.end());
  CHECK(batch_means_standard_error(longer, 4) == doctest::Approx(std::sqrt(1.0 / 3.0)));
}

TEST_CASE("batch means: too short a series has no standard error") {
  CHECK(std::isnan(batch_means_standard_error({1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0}, 4)));
  CHECK(std::isnan(batch_means_standard_error({1.0, 2.0, 3.0, 4.0}, 1)));
}
