#pragma once
// A deterministic product quadrature over the upper hemisphere, independent of the samplers under
// test: Gauss-Legendre in cos theta on [0, 1] times the trapezoid rule in phi (exact for
// trigonometric polynomials of degree below the phi count). Integrates f(w) dw.
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

namespace icvk::test {

struct QuadratureNode {
  glm::vec3 w;
  double weight;  // solid angle
};

// Gauss-Legendre nodes and weights on [-1, 1], by Newton's iteration on P_n.
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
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
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

// cos_nodes Gauss-Legendre nodes in cos theta, optionally split in `pieces` equal intervals of
// cos theta (for peaked integrands), times phi_nodes.
inline std::vector<QuadratureNode> hemisphere_quadrature(int cos_nodes, int phi_nodes, int pieces = 1) {
  std::vector<double> x, w;
  gauss_legendre(cos_nodes, x, w);
  std::vector<QuadratureNode> nodes;
  nodes.reserve(size_t(cos_nodes) * pieces * phi_nodes);
  double dphi = 2.0 * std::numbers::pi / phi_nodes;
  for (int p = 0; p < pieces; ++p) {
    double lo = double(p) / pieces, hi = double(p + 1) / pieces;
    for (int i = 0; i < cos_nodes; ++i) {
      double c = lo + (hi - lo) * 0.5 * (x[i] + 1.0);
      double wc = (hi - lo) * 0.5 * w[i];
      double s = std::sqrt(std::max(0.0, 1.0 - c * c));
      for (int j = 0; j < phi_nodes; ++j) {
        double phi = (j + 0.5) * dphi;
        nodes.push_back({glm::vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(c)), wc * dphi});
      }
    }
  }
  return nodes;
}

}  // namespace icvk::test
