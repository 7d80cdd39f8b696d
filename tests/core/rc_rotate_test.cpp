// A radiance record read in another frame (shaders/shared/rc_rotate.h, src/rc/hsh_rotation.cpp):
//  - the Euler split reproduces the frame change, tilted or not;
//  - T(0) is the identity, and a record turned about its normal only needs no tilt;
//  - the reflected light through the tilt matrices equals that of the brute-force re-projection
//    of the record's function onto the query's harmonics (the printed table), at tilts between
//    the table's samples too;
//  - against the true reflected light: reading the record in its own frame is far off, turning
//    it without the cosine's change leaves the record's cosine in place of the query's, and with
//    the change (from the rotational gradients) only the sliver below the record's horizon is
//    missing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "rc/bsdf_projection.h"
#include "rc/hsh_rotation.h"
#include "rc/record_reads.h"
#include "shared/frame.h"
#include "shared/rc_frames.h"
#include "support/hemisphere_quadrature.h"

namespace {
using namespace icvk;
using namespace icvk::gpu;
using icvk::test::hemisphere_quadrature;
using icvk::test::QuadratureNode;

constexpr uint32_t k_order = 6;
constexpr float k_max_tilt = 0.785398163f;  // 45 degrees

glm::dmat3 axis_rotation(glm::dvec3 axis, double a) {
  axis = glm::normalize(axis);
  double c = std::cos(a), s = std::sin(a);
  glm::dmat3 k(0.0, axis.z, -axis.y, -axis.z, 0.0, axis.x, axis.y, -axis.x, 0.0);  // columns
  return glm::dmat3(1.0) + s * k + (1.0 - c) * k * k;
}

// The world's incident radiance: a dim floor, a broad bright lobe, a tighter one.
double radiance(glm::dvec3 w) {
  glm::dvec3 d1 = glm::normalize(glm::dvec3(0.4, -0.3, 0.8)), d2 = glm::normalize(glm::dvec3(-0.5, 0.2, 0.6));
  return 0.3 + 2.0 * std::exp(4.0 * (glm::dot(w, d1) - 1.0)) + 1.0 * std::exp(12.0 * (glm::dot(w, d2) - 1.0));
}

const std::vector<QuadratureNode>& quadrature() {
  static const std::vector<QuadratureNode> q = hemisphere_quadrature(48, 96, 2);
  return q;
}

TEST(RcRotate, EulerSplitReproducesTheFrameChange) {
  glm::mat3 fr = glm::mat3(axis_rotation({0.2, 0.9, 0.1}, 0.7));
  // Tiny tilts too, where alpha and gamma alone are rounding noise and only their sum counts.
  for (double tilt : {0.0, 1e-7, 2e-6, 1e-5, 1e-4, 0.3, 1.2}) {
    glm::mat3 fq = glm::mat3(axis_rotation(glm::dvec3(fr[2]), 0.8) * axis_rotation(glm::dvec3(fr[0]) + glm::dvec3(fr[1]), tilt)) * fr;
    RcEuler e = rc_euler(fr[0], fr[1], fr[2], fq[0], fq[1], fq[2]);
    auto rz = [](glm::vec2 cs) { return glm::mat3(cs.x, cs.y, 0, -cs.y, cs.x, 0, 0, 0, 1); };
    glm::mat3 ry(std::cos(e.beta), 0, -std::sin(e.beta), 0, 1, 0, std::sin(e.beta), 0, std::cos(e.beta));
    glm::mat3 q = glm::transpose(fr) * fq;
    glm::mat3 rebuilt = rz(e.alpha) * ry * rz(e.gamma);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(rebuilt[a][b], q[a][b], 2e-6f) << "tilt " << tilt;
    EXPECT_NEAR(e.beta, float(tilt), 2e-6f);
  }
}

TEST(RcRotate, NoTiltIsTheIdentity) {
  TiltTable t = tabulate_tilts(k_order, 4, k_max_tilt, 32);
  uint32_t ne = rc_even_count(k_order), no = rc_odd_count(k_order);
  double worst = 0.0;
  for (uint32_t i = 0; i < ne; ++i)
    for (uint32_t j = 0; j < ne; ++j) worst = std::max(worst, std::abs(double(t.entries[i * ne + j]) - (i == j ? 1.0 : 0.0)));
  for (uint32_t i = 0; i < no; ++i)
    for (uint32_t j = 0; j < no; ++j)
      worst = std::max(worst, std::abs(double(t.entries[ne * ne + i * no + j]) - (i == j ? 1.0 : 0.0)));
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(t.bytes(), size_t(4) * (ne * ne + no * no) * sizeof(float));
}

// The record's coefficients in frame f by quadrature: L cos (mu), L w_x and L w_y (its rotational
// gradients).
RecordCoefficients record_of(const glm::dmat3& f) {
  RecordCoefficients r;
  float h[k_hsh_max_count];
  for (const QuadratureNode& node : quadrature()) {
    hsh_eval(k_order, node.w, h);
    double l = radiance(f * glm::dvec3(node.w)) * node.weight;
    for (uint32_t i = 0; i < hsh_count(k_order); ++i) {
      r.mu[i] += glm::vec3(float(l * double(node.w.z) * h[i]));
      r.rot_x[i] += glm::vec3(float(l * double(node.w.x) * h[i]));
      r.rot_y[i] += glm::vec3(float(l * double(node.w.y) * h[i]));
    }
  }
  return r;
}

TEST(RcRotate, TiltMatricesMatchBruteForceReprojection) {
  GpuMaterial m{};
  m.flags = k_material_conductor;
  m.specular = vec3(0.9f, 0.7f, 0.5f);
  m.roughness = 0.4f;
  BsdfTableShape shape;
  shape.order = k_order;
  shape.roughness_lo = shape.roughness_hi = m.roughness;
  BsdfTable table = tabulate_bsdf(m, k_feature_glossy, shape);
  Bsdf b = material_bsdf(k_feature_glossy, m);
  TiltTable tilts = tabulate_tilts(k_order, 16, k_max_tilt);
  std::printf("tilt table: order %u, 16 tilts to 45 degrees, %zu bytes\n", k_order, tilts.bytes());

  const glm::dmat3 fr = axis_rotation({0.3, -0.5, 0.8}, 0.9);
  const RecordCoefficients rec = record_of(fr);
  const glm::vec3 wo = glm::normalize(glm::vec3(0.6f, 0.35f, 0.7f));
  std::printf("GGX r=0.4 at a query tilted from the record, L_o against the truth (int L f cos_q):\n");
  std::printf("  tilt  record's frame  turned only  turned, cos_q  matrices vs re-projection\n");
  for (double deg : {0.0, 4.0, 10.0, 17.0, 25.0, 40.0}) {
    const double beta = deg * std::numbers::pi / 180.0;
    const glm::dmat3 fq = axis_rotation(fr[2], 1.1) * axis_rotation(fr[0] * 0.6 + fr[1] * 0.8, beta) * fr;
    const glm::dmat3 q = glm::transpose(fr) * fq;
    // Without the cosine's change: rc_cosine_mu would give n_z mu with the rotational gradients
    // left out, so mu over n_z keeps the record's own cosine.
    RecordCoefficients plain = rec;
    for (uint32_t i = 0; i < k_hsh_max_count; ++i) {
      plain.rot_x[i] = plain.rot_y[i] = glm::vec3(0.0f);
      plain.mu[i] = rec.mu[i] / float(q[2].z);
    }
    double truth = 0.0;
    for (const QuadratureNode& node : quadrature())
      truth += radiance(fq * glm::dvec3(node.w)) * double(luminance(bsdf_eval(b, wo, node.w))) * double(node.w.z) *
               node.weight;
    // Brute force: the record's function with the query's cosine (its reconstruction, 0 below the
    // record's horizon) re-projected onto the query's harmonics.
    const glm::dvec3 nq = q[2];  // the query's normal in the record's frame
    glm::vec3 cq[k_hsh_max_count] = {};
    float hq[k_hsh_max_count], hr[k_hsh_max_count];
    for (const QuadratureNode& node : quadrature()) {
      glm::dvec3 v = q * glm::dvec3(node.w);
      if (v.z <= 0.0) continue;
      hsh_eval(k_order, glm::vec3(v), hr);
      glm::vec3 g(0.0f);
      for (uint32_t i = 0; i < hsh_count(k_order); ++i)
        g += (rec.mu[i] * float(nq.z) + rec.rot_x[i] * float(nq.x) + rec.rot_y[i] * float(nq.y)) * hr[i];
      hsh_eval(k_order, node.w, hq);
      for (uint32_t i = 0; i < hsh_count(k_order); ++i) cq[i] += g * float(hq[i] * node.weight);
    }
    double reprojected = luminance(table_reflected(table, m.roughness, wo, cq));
    double rotated = luminance(rotated_reflected(table, tilts, m.roughness, wo, rec, glm::mat3(fr), glm::mat3(fq)));
    double turned = luminance(rotated_reflected(table, tilts, m.roughness, wo, plain, glm::mat3(fr), glm::mat3(fq)));
    // The record read in its own frame, as if its normal were the query's.
    glm::vec3 wo_r = glm::vec3(q * glm::dvec3(wo));
    double naive = wo_r.z > 0.0f ? luminance(table_reflected(table, m.roughness, wo_r, rec.mu)) : 0.0;
    double vs_brute = std::abs(rotated - reprojected) / reprojected;
    std::printf("  %4.0f  %12.2f%%  %10.2f%%  %12.2f%%  %10.3f%%\n", deg, 100.0 * (naive - truth) / truth,
                100.0 * (turned - truth) / truth, 100.0 * (rotated - truth) / truth, 100.0 * vs_brute);
    EXPECT_LT(vs_brute, 0.005) << deg;
    if (deg >= 10.0) {
      EXPECT_GT(std::abs(naive - truth), 3.0 * std::abs(rotated - truth)) << deg;
      EXPECT_GT(std::abs(turned - truth), 2.0 * std::abs(rotated - truth)) << deg;
    }
    EXPECT_LT(std::abs(rotated - truth), 0.02 * truth) << deg;
  }
}

}  // namespace
