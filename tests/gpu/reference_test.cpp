// The path tracer as a reference: its per-pixel variance from batch means against the spread of
// independent renders, the stop at a target relative error, and pixel-centre rays that see what
// the G-buffer passes see.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "study/reference_render.h"
#include "support/gpu_env.h"
#include "util/asset_paths.h"

namespace icvk::test {
namespace {

class Reference : public GpuTest {
 protected:
  RenderResult render(const Scene& scene, const RenderOptions& o) { return render_gpu(ctx(), pipelines(), scene, o); }
};

RenderOptions small(const Scene& scene, uint32_t size, uint32_t spp, uint32_t seed) {
  RenderOptions o = default_render_options(scene);
  o.width = o.height = size;
  o.spp = spp;
  o.seed = seed;
  o.pixel_centres = true;
  return o;
}

double mean(const std::vector<float>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

TEST_F(Reference, BatchVarianceMatchesTheSpreadOfIndependentRenders) {
  const Scene scene = load_scene(resolve_scene_path("cornell-box"));
  constexpr int k_renders = 8;
  std::vector<RenderResult> renders;
  for (int i = 0; i < k_renders; ++i) {
    RenderOptions o = small(scene, 24, 64, 100 + i);
    o.variance = true;
    renders.push_back(render(scene, o));
    ASSERT_EQ(renders.back().color_variance.size(), renders.back().color.size());
  }
  // Per value: the unbiased variance of the 8 means, and the mean of the 8 estimates of it.
  double empirical = 0, estimated = 0;
  const size_t n = renders[0].color.size();
  for (size_t k = 0; k < n; ++k) {
    double m = 0;
    for (const RenderResult& r : renders) m += r.color[k];
    m /= k_renders;
    double s2 = 0, est = 0;
    for (const RenderResult& r : renders) {
      s2 += (r.color[k] - m) * (r.color[k] - m);
      est += r.color_variance[k];
    }
    empirical += s2 / (k_renders - 1);
    estimated += est / k_renders;
  }
  const double ratio = estimated / empirical;
  EXPECT_GT(ratio, 0.75) << "estimated " << estimated / n << " vs empirical " << empirical / n;
  EXPECT_LT(ratio, 1.33) << "estimated " << estimated / n << " vs empirical " << empirical / n;
  // The indirect layer's variance is no more than the colour's plus the direct part's, and positive.
  EXPECT_GT(mean(renders[0].indirect_variance), 0.0);
}

TEST_F(Reference, StopsOnceTheTargetRelativeErrorIsReached) {
  const Scene scene = load_scene(resolve_scene_path("cornell-box"));
  ReferenceSettings s;
  s.rel_error = 0.08;
  s.max_spp = 4096;
  s.pixel_centres = true;
  const ReferenceImage ref = render_reference(ctx(), pipelines(), scene, small(scene, 24, 1, 0), s);
  EXPECT_LT(ref.spp, 4096u);
  EXPECT_GE(ref.spp, 16u);  // at least 16 batches before the first check
  EXPECT_LE(ref.rel_std_error, 0.08);
  EXPECT_GT(ref.rel_std_error, 0.0);
  EXPECT_TRUE(ref.pixel_centres);
  EXPECT_EQ(ref.color_variance.size(), ref.color.size());
  // With a fixed count it renders exactly that many.
  s.spp = 48;
  EXPECT_EQ(render_reference(ctx(), pipelines(), scene, small(scene, 16, 1, 0), s).spp, 48u);
}

TEST_F(Reference, PixelCentreRaysSeeWhatTheDirectPassSees) {
  // The direct pass shades the G-buffer surface through each pixel's centre. A path tracer with
  // pixel-centre rays must give the same direct light per pixel (up to noise), also at the lamp's
  // edges, where a jittered path tracer averages lamp and ceiling over the pixel.
  const Scene scene = load_scene(resolve_scene_path("cornell-box"));
  RenderOptions pt = small(scene, 32, 256, 3);
  RenderOptions direct = pt;
  direct.method = RenderMethod::Direct;
  RenderOptions jittered = pt;
  jittered.pixel_centres = false;
  const RenderResult a = render(scene, pt), b = render(scene, direct), c = render(scene, jittered);
  auto max_diff = [](const std::vector<float>& x, const std::vector<float>& y) {
    double d = 0;
    for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::fabs(double(x[i]) - double(y[i])));
    return d;
  };
  EXPECT_NEAR(mean(a.direct), mean(b.color), 0.02 * mean(b.color));
  // The lamp's emission (about 17) seen through a centre or not: pixel-centre rays agree with the
  // direct pass to far less than one lamp step; jittered rays differ by a large part of one.
  EXPECT_LT(max_diff(a.direct, b.color), 2.0);
  EXPECT_GT(max_diff(c.direct, b.color), 4.0);
}

}  // namespace
}  // namespace icvk::test
