#pragma once
// A deterministic product quadrature over the upper hemisphere, independent of the samplers under
// test: Gauss-Legendre in cos theta on [0, 1] times the trapezoid rule in phi (exact for
// trigonometric polynomials of degree below the phi count). Integrates f(w) dw.
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "util/gauss_legendre.h"

namespace icvk::test {

struct QuadratureNode {
  glm::vec3 w;
  double weight;  // solid angle
};

// cos_nodes Gauss-Legendre nodes in cos theta, optionally split in `pieces` equal intervals of
// cos theta (for peaked integrands), times phi_nodes.
inline std::vector<QuadratureNode> hemisphere_quadrature(int cos_nodes, int phi_nodes, int pieces = 1) {
  std::vector<double> x, w;
  icvk::gauss_legendre(cos_nodes, x, w);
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
