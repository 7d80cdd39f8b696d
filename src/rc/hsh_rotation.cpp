#include "rc/hsh_rotation.h"

#include <atomic>
#include <thread>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "util/gauss_legendre.h"

namespace icvk {

TiltTable tabulate_tilts(uint32_t order, uint32_t samples, float max_tilt, uint32_t cos_nodes) {
  if (!(max_tilt > 0.0f && max_tilt <= 0.5f * std::numbers::pi_v<float>))
    throw std::invalid_argument("tilt table: the largest tilt must lie in (0, pi/2] radians, not " + std::to_string(max_tilt));
  TiltTable t;
  t.header.base = 0;
  t.header.order = std::clamp(order, 1u, gpu::k_hsh_max_order);
  t.header.samples = std::max(samples, 2u);
  t.header.max_tilt = max_tilt;
  const uint32_t n = t.header.order;
  const uint32_t ne = gpu::rc_even_count(n), no = gpu::rc_odd_count(n);
  const uint32_t size = gpu::rc_tilt_slice_size(n);
  t.entries.assign(size_t(size) * t.header.samples, 0.0f);
  std::vector<double> gx, gw;
  gauss_legendre(int(cos_nodes), gx, gw);
  const uint32_t phi_nodes = 2 * cos_nodes;
  const double dphi = 2.0 * std::numbers::pi / phi_nodes;
  // The tilts are independent: spread over the host's threads (each has its own sums).
  std::atomic<uint32_t> next{0};
  const auto work = [&] {
  float hq[gpu::k_hsh_max_count], hr[gpu::k_hsh_max_count];
  std::vector<double> even(size_t(ne) * ne), odd(size_t(no) * no);
  for (uint32_t s; (s = next.fetch_add(1)) < t.header.samples;) {
    const double beta = double(max_tilt) * s / double(t.header.samples - 1);
    const double cb = std::cos(beta), sb = std::sin(beta);
    std::fill(even.begin(), even.end(), 0.0);
    std::fill(odd.begin(), odd.end(), 0.0);
    for (uint32_t i = 0; i < cos_nodes; ++i) {
      const double c = 0.5 * (gx[i] + 1.0), wc = 0.5 * gw[i];
      const double r = std::sqrt(std::max(0.0, 1.0 - c * c));
      for (uint32_t k = 0; k < phi_nodes; ++k) {
        const double phi = (k + 0.5) * dphi;
        const glm::dvec3 w(r * std::cos(phi), r * std::sin(phi), c);
        // R_y(beta) w: the direction in the record's frame.
        const glm::dvec3 v(cb * w.x + sb * w.z, w.y, -sb * w.x + cb * w.z);
        if (v.z <= 0.0) continue;
        const double weight = wc * dphi;
        gpu::hsh_eval(n, glm::vec3(w), hq);
        gpu::hsh_eval(n, glm::vec3(v), hr);
        for (int li = 0; li < int(n); ++li)
          for (int mi = 0; mi <= li; ++mi) {
            const double a = weight * double(hq[gpu::hsh_index(li, mi)]);
            const double ao = mi > 0 ? weight * double(hq[gpu::hsh_index(li, -mi)]) : 0.0;
            for (int lj = 0; lj < int(n); ++lj)
              for (int mj = 0; mj <= lj; ++mj) {
                even[gpu::rc_even_index(li, mi) * ne + gpu::rc_even_index(lj, mj)] += a * double(hr[gpu::hsh_index(lj, mj)]);
                if (mi > 0 && mj > 0)
                  odd[gpu::rc_odd_index(li, -mi) * no + gpu::rc_odd_index(lj, -mj)] += ao * double(hr[gpu::hsh_index(lj, -mj)]);
              }
          }
      }
    }
    float* out = t.entries.data() + size_t(s) * size;
    for (size_t i = 0; i < even.size(); ++i) out[i] = float(even[i]);
    for (size_t i = 0; i < odd.size(); ++i) out[even.size() + i] = float(odd[i]);
  }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < std::max(1u, std::thread::hardware_concurrency()); ++w) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  return t;
}

}  // namespace icvk
