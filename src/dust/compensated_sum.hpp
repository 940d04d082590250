// Neumaier's compensated sum (Neumaier 1974): the mass ledger adds millions of cluster masses
// of very different size, and a plain sum drifts by ~N eps relative, above SPEC 6's 1e-12.
#pragma once

#include <cmath>

namespace dustwake::dust {

struct CompensatedSum {
  double sum = 0.0, carry = 0.0;
  void add(double x) {
    const double t = sum + x;
    carry += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + carry; }
  template <class Archive>
  void transfer_state(Archive& a) {
    a(sum, carry);
  }
};

}  // namespace dustwake::dust
