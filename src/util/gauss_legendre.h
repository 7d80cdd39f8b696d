// gauss_legendre.h: Gauss-Legendre nodes and weights on [-1, 1] (Newton's iteration on P_n), for
// the host's tables (src/rc/) and the tests' quadratures.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

namespace icvk {

inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(size_t(n), 0.0);
  w.assign(size_t(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[size_t(i)] = z;
    w[size_t(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

}  // namespace icvk
