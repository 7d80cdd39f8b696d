#include "ic/cpu_cache.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <optional>
#include <thread>

#include "render/cpu_shading.h"

namespace icvk {
namespace {

// The strata of the record being made on this thread (the kernel's shared memory).
struct StrataView {
  glm::vec4* strata = nullptr;
  const glm::vec3* dirs = nullptr;
  uint32_t n = 0;
};
thread_local StrataView t_strata;

// A view of strata the shared code only reads (only refine_like_kernel writes through a view).
StrataView read_only(const std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs, uint32_t n) {
  return {const_cast<glm::vec4*>(strata.data()), dirs.data(), n};
}

// The records and tiles being splatted on this thread (the kernel's buffers).
struct SplatView {
  const gpu::IcRecord* records = nullptr;
  const uint32_t* offsets = nullptr;
  const uint32_t* entries = nullptr;
};
thread_local SplatView t_splat;

}  // namespace
}  // namespace icvk

namespace icvk::gpu {
inline vec4 ic_stratum(uint j, uint k) { return t_strata.strata[j * t_strata.n + k]; }
inline vec3 ic_stratum_dir(uint j, uint k) { return t_strata.dirs[j * t_strata.n + k]; }
inline IcRecord ic_record(uint i) { return t_splat.records[i]; }
inline uint ic_tile_entry(uint i) { return t_splat.entries[i]; }
inline uvec2 ic_tile_range(uint tile) { return uvec2(t_splat.offsets[tile], t_splat.offsets[tile + 1]); }
}  // namespace icvk::gpu

#include "shared/ic_gather.h"
#include "shared/ic_gradients.h"

namespace icvk {
namespace {
// Super-sample c >= 1 of stratum (j, k) of the record being refined on this thread (the kernel's
// ic_gather_sample at the record's site).
thread_local std::function<gpu::IcGatherSample(uint32_t j, uint32_t k, uint32_t c)> t_refine_sample;
}  // namespace
}  // namespace icvk

namespace icvk::gpu {
inline void ic_set_stratum(uint j, uint k, vec4 v) { t_strata.strata[j * t_strata.n + k] = v; }
inline IcGatherSample ic_refine_sample(uint j, uint k, uint c) { return t_refine_sample(j, k, c); }
}  // namespace icvk::gpu

#include "shared/ic_hessian_record.h"
#include "shared/ic_refine.h"
#include "shared/ic_interpolate.h"
#include "shared/pixel_tiles.h"
#include "shared/rc_record.h"

namespace icvk {
namespace {

template <class Body>
void parallel_for(size_t count, const SceneTables* tables, Body body) {
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < threads; ++w) {
    pool.emplace_back([&] {
      std::optional<CpuShadingBinding> bind;
      if (tables) bind.emplace(*tables);
      for (size_t i; (i = next.fetch_add(1)) < count;) body(i);
    });
  }
  for (std::thread& t : pool) t.join();
}

// cache_sample.comp stores its lanes' sums (11 vec4 each, and 7 for the mesh sums) over the strata
// in shared memory.
static_assert((11 + 7) * gpu::k_ic_record_lanes <= gpu::k_ic_max_strata, "the record kernel's lane sums must fit its strata");

bool refines(const gpu::IcPush& push) { return gpu::ic_refines(push.record_error, push.record_budget); }

// The kernel's refinement (cache_sample.glsl with c_refine, shared/ic_refine.h), lane l holding
// strata l, l + lanes, ...: the pilots' sums, Neyman's lambda, each lane's share of the budget, every
// count from the pilots, then the super-samples. The strata change in place; the lanes' noise,
// rays and super-sample counts go into lane_sums, in each lane's order.
void refine_like_kernel(std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs, uint32_t m, uint32_t n,
                        const gpu::IcPush& push, std::vector<gpu::IcSums>& lane_sums,
                        const std::function<gpu::IcGatherSample(uint32_t, uint32_t, uint32_t)>& sample) {
  const uint32_t lanes = gpu::k_ic_record_lanes, count = m * n;
  t_strata = {strata.data(), dirs.data(), n};
  t_refine_sample = sample;
  std::vector<glm::vec2> pilot(lanes, glm::vec2(0.0f));
  for (uint32_t s = 0; s < count; ++s) pilot[s % lanes] += gpu::ic_stratum_pilot(s / n, s % n, m, n);
  glm::vec2 total(0.0f);
  for (uint32_t l = 0; l < lanes; ++l) total += pilot[l];
  const float lambda = gpu::ic_refine_lambda(total, push.record_error, push.record_budget, count);
  std::vector<uint32_t> demand(lanes, 0), sampled(lanes, 0);
  for (uint32_t s = 0; s < count; ++s) {
    if (strata[s].w != gpu::k_ic_no_sample) ++sampled[s % lanes];
    demand[s % lanes] += gpu::ic_refine_extra(gpu::ic_stratum_pilot(s / n, s % n, m, n).x, lambda);
  }
  std::vector<uint32_t> extra(count, 0);
  for (uint32_t s = 0; s < count; ++s) {
    const float lane_lambda = gpu::ic_lane_lambda(lambda, demand[s % lanes], sampled[s % lanes], push.record_budget);
    extra[s] = gpu::ic_refine_extra(gpu::ic_stratum_pilot(s / n, s % n, m, n).x, lane_lambda);
    if (extra[s] == 0) {
      const glm::vec3 p = gpu::ic_pilot_noise(s / n, s % n, n);
      lane_sums[s % lanes].noise += glm::vec2(p.x, p.y);
    }
  }
  for (uint32_t s = 0; s < count; ++s)
    if (extra[s] != 0) gpu::ic_refine_stratum(lane_sums[s % lanes], s / n, s % n, extra[s]);
  t_refine_sample = nullptr;
  t_strata = {};
}

// The kernel's reduction: lane l sums strata l, l + lanes, ...; the lanes are merged in order.
// lane_sums holds what the refinement summed (or empty sums); with it, the noise is the
// refinement's. Hessian records come out raw, as the kernel writes them (the caller shapes them).
gpu::IcRecord finish_like_kernel(const std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs,
                                 const std::vector<uint32_t>& rays, uint32_t m, uint32_t n, const glm::vec3& position,
                                 const glm::vec3& ns, const glm::vec3& t, const glm::vec3& b, float pixel_width,
                                 uint32_t site, const gpu::IcPush& push, uint32_t* total_rays,
                                 std::vector<gpu::IcSums> lane_sums) {
  const uint32_t lanes = gpu::k_ic_record_lanes;
  const bool refined = refines(push);
  std::vector<glm::vec2> luminance(lanes, glm::vec2(0.0f));
  for (uint32_t s = 0; s < m * n; ++s) {
    gpu::IcSums& ls = lane_sums[s % lanes];
    gpu::ic_add_sample(ls, dirs[s], glm::vec3(strata[s]), strata[s].w, gpu::ic_rotation_min_cos(m));
    ls.rays += rays[s];
    if (strata[s].w != gpu::k_ic_no_sample) luminance[s % lanes] += glm::vec2(gpu::ic_luminance(glm::vec3(strata[s])), 1.0f);
  }
  t_strata = read_only(strata, dirs, n);
  for (uint32_t s = 0; s < m * n; ++s) {
    gpu::ic_add_walls(lane_sums[s % lanes], s / n, s % n, m, n);
    if (!refined) gpu::ic_add_noise(lane_sums[s % lanes], s / n, s % n, n);
  }
  gpu::IcSums total = lane_sums[0];
  for (uint32_t l = 1; l < lanes; ++l) gpu::ic_merge_sums(total, lane_sums[l]);
  if (total_rays) *total_rays = total.rays;
  glm::vec2 total_y(0.0f);
  for (uint32_t l = 0; l < lanes; ++l) total_y += luminance[l];
  const float mean_y = total_y.y > 0.0f ? total_y.x / total_y.y : 0.0f;
  const uint32_t mode = gpu::ic_mesh_mode(push.hessian, mean_y);
  gpu::IcMeshSums mesh_total = gpu::ic_mesh_empty();
  if (mode != gpu::k_ic_hessian_none) {
    const uint32_t pole = gpu::ic_mesh_pole_sector(n);
    std::vector<gpu::IcMeshSums> mesh(lanes, gpu::ic_mesh_empty());
    for (uint32_t s = 0; s < m * n; ++s)
      gpu::ic_mesh_add_stratum(mesh[s % lanes], mode, s / n, s % n, m, n, pole, push.far_distance);
    mesh_total = mesh[0];
    for (uint32_t l = 1; l < lanes; ++l) gpu::ic_mesh_merge(mesh_total, mesh[l]);
  }
  return gpu::ic_record_from_sums(total, mesh_total, mode, mean_y, m, n, position, ns, t, b, pixel_width, site, push);
}

}  // namespace

gpu::IcRecord shape_record(const gpu::IcRecord& raw, const gpu::IcPush& push) {
  return push.metric == gpu::k_ic_metric_hessian ? gpu::ic_shape_hessian_record(raw, push) : raw;
}

std::vector<gpu::IcRecord> cpu_records(const SceneTables& tables, const gpu::FrameUniforms& frame, const gpu::IcPush& push,
                                       const GBufferView& g, const std::vector<uint32_t>& sites, uint32_t level,
                                       std::vector<uint32_t>* rays, uint32_t rc_order, std::vector<float>* coefficients) {
  std::vector<gpu::IcRecord> out(sites.size());
  if (rays) rays->assign(sites.size(), 0);
  const size_t per_record = size_t{rc_order} * rc_order * gpu::k_rc_coefficient_floats;
  if (coefficients) coefficients->assign(sites.size() * per_record, 0.0f);
  gpu::IcPush p = push;
  p.level = level;
  const gpu::FrameUniforms gf = gpu::ic_gather_frame(frame, p.bounces);
  const uint32_t m = p.strata_m, n = p.strata_n;
  parallel_for(sites.size(), &tables, [&](size_t r) {
    const uint32_t site = sites[r];
    const glm::vec3 position((*g.position_depth)[site]);
    const glm::vec3 ns((*g.normal_material)[site]);
    const glm::vec4 geo = (*g.geometry_cone)[site];
    const glm::vec3 ng(geo);
    glm::vec3 t, b;
    gpu::frame_from_normal(ns, t, b);
    std::vector<glm::vec4> strata(m * n);
    std::vector<glm::vec3> dirs(m * n);
    std::vector<uint32_t> ray_counts(m * n);
    for (uint32_t s = 0; s < m * n; ++s) {
      const gpu::IcGatherSample gs =
          gpu::ic_gather(gf, tables.feature_mask, p.flags, site, s / n, s % n, m, n, position, ng, t, b, ns);
      strata[s] = glm::vec4(gs.radiance, gs.distance);
      dirs[s] = gs.local_dir;
      ray_counts[s] = gs.rays;
    }
    std::vector<gpu::IcSums> lane_sums(gpu::k_ic_record_lanes, gpu::ic_empty_sums());
    if (refines(p))
      refine_like_kernel(strata, dirs, m, n, p, lane_sums, [&](uint32_t j, uint32_t k, uint32_t c) {
        return gpu::ic_gather_sample(gf, tables.feature_mask, p.flags, site, j, k, m, n, c, position, ng, t, b, ns);
      });
    if (coefficients && rc_order > 0) {
      // rc_sample.comp's coefficient step, coefficient c in hsh_index order.
      t_strata = {strata.data(), dirs.data(), n};
      for (uint32_t c = 0; c < rc_order * rc_order; ++c) {
        const gpu::RcCoefficient k = gpu::rc_coefficient_at(c, m, n);
        float* dst = coefficients->data() + r * per_record + c * gpu::k_rc_coefficient_floats;
        for (uint32_t part = 0; part < 5; ++part)
          for (int ch = 0; ch < 3; ++ch) *dst++ = gpu::rc_coefficient_part(k, part)[ch];
      }
      t_strata = {};
    }
    uint32_t total = 0;
    const float pixel_width = gpu::ic_pixel_width(geo.w, glm::normalize(position - frame.cam_position), ng);
    out[r] = shape_record(
        finish_like_kernel(strata, dirs, ray_counts, m, n, position, ns, t, b, pixel_width, site, p, &total, std::move(lane_sums)),
        p);
    if (rays) (*rays)[r] = total;
  });
  return out;
}

gpu::IcRecord cpu_record_from(const std::function<glm::vec4(const glm::vec3& local_dir)>& radiance, uint32_t m, uint32_t n,
                              const glm::vec3& position, const glm::vec3& normal, uint32_t site, uint32_t seed,
                              const gpu::IcPush& push) {
  glm::vec3 t, b;
  gpu::frame_from_normal(normal, t, b);
  std::vector<glm::vec4> strata(m * n);
  std::vector<glm::vec3> dirs(m * n);
  std::vector<uint32_t> rays(m * n, 1u);
  for (uint32_t s = 0; s < m * n; ++s) {
    dirs[s] = gpu::ic_sample_dir(site, s / n, s % n, m, n, 0u, seed ^ gpu::k_ic_seed_salt);
    strata[s] = radiance(dirs[s]);
  }
  std::vector<gpu::IcSums> lane_sums(gpu::k_ic_record_lanes, gpu::ic_empty_sums());
  if (refines(push))
    refine_like_kernel(strata, dirs, m, n, push, lane_sums, [&](uint32_t j, uint32_t k, uint32_t c) {
      gpu::IcGatherSample gs{};
      gs.local_dir = gpu::ic_sample_dir(site, j, k, m, n, c, seed ^ gpu::k_ic_seed_salt);
      const glm::vec4 l = radiance(gs.local_dir);
      gs.radiance = glm::vec3(l);
      gs.distance = l.w;
      gs.rays = 1u;
      return gs;
    });
  return shape_record(
      finish_like_kernel(strata, dirs, rays, m, n, position, normal, t, b, 0.0f, site, push, nullptr, std::move(lane_sums)),
      push);
}

StrataSums cpu_ic_sums(const std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs, uint32_t m, uint32_t n) {
  t_strata = read_only(strata, dirs, n);
  gpu::IcSums s = gpu::ic_empty_sums();
  for (uint32_t i = 0; i < m * n; ++i) gpu::ic_add_sample(s, dirs[i], glm::vec3(strata[i]), strata[i].w, gpu::ic_rotation_min_cos(m));
  for (uint32_t i = 0; i < m * n; ++i) gpu::ic_add_walls(s, i / n, i % n, m, n);
  t_strata = {};
  return {s.irradiance, {s.rot_r, s.rot_g, s.rot_b}, {s.trans_r, s.trans_g, s.trans_b}};
}

gpu::RcCoefficient cpu_rc_coefficient(const std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs,
                                      uint32_t m, uint32_t n, int l, int mm) {
  t_strata = read_only(strata, dirs, n);
  gpu::RcCoefficient c = gpu::rc_coefficient(l, mm, m, n, gpu::ic_rotation_min_cos(m));
  t_strata = {};
  return c;
}

std::vector<glm::vec4> cpu_splat(const gpu::FrameUniforms& frame, const gpu::IcPush& push, const GBufferView& g,
                                 const std::vector<gpu::IcRecord>& records, const TileBins& bins, bool with_value) {
  const uint32_t w = frame.width, h = frame.height;
  std::vector<glm::vec4> out(size_t{w} * h, glm::vec4(0.0f));
  gpu::IcPush p = push;
  p.tiles_x = bins.tiles_x;
  parallel_for(h, nullptr, [&](size_t y) {
    t_splat = {records.data(), bins.offsets.data(), bins.entries.data()};
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = y * w + x;
      const glm::vec4 nm = (*g.normal_material)[i];
      if (glm::floatBitsToUint(nm.w) == gpu::k_no_hit) continue;
      const uint32_t tile = static_cast<uint32_t>(y / gpu::k_ic_tile_size) * bins.tiles_x + x / gpu::k_ic_tile_size;
      out[i] = gpu::ic_splat_point(glm::vec3((*g.position_depth)[i]), glm::vec3(nm), tile, p, with_value, glm::vec3(p.fallback));
    }
  });
  return out;
}

std::vector<RecordAtPoint> records_at(const std::vector<gpu::IcRecord>& records, const gpu::IcPush& push, const glm::vec3& x,
                                      const glm::vec3& n) {
  std::vector<RecordAtPoint> out;
  for (uint32_t i = 0; i < records.size(); ++i) {
    const float w = gpu::ic_weight(records[i], x, n, push);
    if (w > 0.0f) out.push_back({i, w, gpu::ic_extrapolate(records[i], x, n, push.flags)});
  }
  std::stable_sort(out.begin(), out.end(), [](const RecordAtPoint& a, const RecordAtPoint& b) { return a.weight > b.weight; });
  return out;
}

}  // namespace icvk
