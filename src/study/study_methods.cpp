#include "study/study_methods.h"

#include <algorithm>
#include <cmath>

namespace icvk {
namespace {

// A cache method: the irradiance cache with one combination of weights, gradients and clamping.
StudyMethod cache(std::string id, std::string label, IcMetric metric, bool gradients, bool neighbor_clamp,
                  bool budgets, bool headline = false) {
  return {std::move(id), std::move(label), StudyFamily::Cache,
          [=](RenderOptions& o) {
            o.method = RenderMethod::IrradianceCache;
            o.ic.metric = metric;
            o.ic.gradients = gradients;
            o.ic.neighbor_clamp = neighbor_clamp;
          },
          budgets, headline};
}

// The split sphere without its bounds: no gradient limit and no screen-space clamps, the records
// sized by the harmonic mean distance alone (Schwarzhaupt et al.'s "pure split-sphere"; the world
// clamp stays, or records in corners would shrink to nothing).
StudyMethod pure_split_sphere() {
  StudyMethod m = cache("ic-ward-pure", "IC pure split sphere + gradients", IcMetric::Ward, true, false, true);
  m.configure = [](RenderOptions& o) {
    o.method = RenderMethod::IrradianceCache;
    o.ic.metric = IcMetric::Ward;
    o.ic.gradient_limit = false;
    o.ic.screen_clamp = false;
  };
  return m;
}

// Hessian error control with one of the three Hessians (triangle gradients with the occlusion one).
StudyMethod hessian(std::string id, std::string label, IcHessian h, IcGradient g, bool second_order = false) {
  StudyMethod m{std::move(id), std::move(label), StudyFamily::Cache,
                [=](RenderOptions& o) {
                  o.method = RenderMethod::IrradianceCache;
                  use_metric(o.ic, IcMetric::Hessian);
                  o.ic.hessian = h;
                  o.ic.gradient = g;
                  o.ic.second_order = second_order;
                },
                true, false};
  m.hessian = true;
  return m;
}

// Glossy scenes: the split sphere with gradients, its glossy lobes served by radiance records
// of one order (0: each material's own, the default, which ic-ward-grad is), or path-traced per
// pixel (`rest`: radiance caching off).
StudyMethod radiance(std::string id, std::string label, uint32_t order, bool rest = false) {
  StudyMethod m = cache(std::move(id), std::move(label), IcMetric::Ward, true, false, false);
  m.configure = [=](RenderOptions& o) {
    o.method = RenderMethod::IrradianceCache;
    o.ic.metric = IcMetric::Ward;
    o.ic.radiance_cache = !rest;
    o.ic.rc_order = order;
  };
  m.glossy_only = true;
  return m;
}

// Glossy scenes: radiance records of one order sized by the occlusion Hessian of their irradiance
// (W&H gradients, as the coefficients' own): does the Hessian metric help radiance records too?
StudyMethod radiance_hessian(std::string id, std::string label, uint32_t order) {
  StudyMethod m = hessian(std::move(id), std::move(label), IcHessian::Occlusion, IcGradient::WardHeckbert);
  const auto base = m.configure;
  m.configure = [=](RenderOptions& o) {
    base(o);
    o.ic.rc_order = order;
  };
  m.glossy_only = true;
  m.budgets = false;  // its error ladder against rc-order-3's accuracies: the budget search re-traces radiance records
  return m;
}

// The split sphere with gradients, each record super-sampled towards a stated error (issue #15,
// --ic-record-error, shared/ic_refine.h).
StudyMethod refined(std::string id, std::string label, float record_error, float record_budget) {
  StudyMethod m = cache(std::move(id), std::move(label), IcMetric::Ward, true, false, false);
  m.configure = [=](RenderOptions& o) {
    o.method = RenderMethod::IrradianceCache;
    o.ic.metric = IcMetric::Ward;
    o.ic.record_error = record_error;
    o.ic.record_budget = record_budget;
  };
  return m;
}

// Scenes with media: --method ic, volumetric radiance records for the light the media scatter (the
// surfaces path-traced), swept over a.
StudyMethod volume_records() {
  StudyMethod m = cache("ic-volume", "IC volumetric radiance records (surfaces path-traced)", IcMetric::Ward, true, false,
                        false);
  m.media_only = true;
  return m;
}

}  // namespace

const std::vector<StudyMethod>& study_methods() {
  static const std::vector<StudyMethod> methods = {
      {"pt", "path tracer", StudyFamily::PathTracer, [](RenderOptions& o) { o.method = RenderMethod::PathTrace; }},
      cache("ic-ward-grad", "IC split sphere + gradients (glossy lobes: radiance records, order per lobe)", IcMetric::Ward,
            true, false, true, true),
      radiance("ic-ward-grad-pt-rest", "IC split sphere + gradients, glossy rest path-traced per pixel", 0, true),
      radiance("rc-order-3", "IC split sphere + gradients, radiance records of order 3", 3),
      radiance("rc-order-6", "IC split sphere + gradients, radiance records of order 6", 6),
      radiance("rc-order-10", "IC split sphere + gradients, radiance records of order 10", 10),
      radiance_hessian("rc-order-3-hessian", "IC occlusion Hessian + W&H gradients, radiance records of order 3", 3),
      refined("ic-ward-grad-e2", "IC split sphere + gradients, records super-sampled to 2 % (budget 4)", 0.02f, 4.0f),
      refined("ic-ward-grad-e1", "IC split sphere + gradients, records super-sampled to 1 % (budget 8)", 0.01f, 8.0f),
      pure_split_sphere(),
      hessian("ic-hessian-occlusion", "IC occlusion Hessian + triangle gradients", IcHessian::Occlusion,
              IcGradient::Triangles),
      hessian("ic-hessian-occlusion-wh", "IC occlusion Hessian + W&H gradients", IcHessian::Occlusion,
              IcGradient::WardHeckbert),
      hessian("ic-hessian-radiometric", "IC radiometric Hessian (occlusion-unaware)", IcHessian::Radiometric,
              IcGradient::WardHeckbert),
      hessian("ic-hessian-geometric", "IC geometric Hessian", IcHessian::Geometric, IcGradient::WardHeckbert),
      hessian("ic-hessian-occlusion-2nd", "IC occlusion Hessian + second-order extrapolation", IcHessian::Occlusion,
              IcGradient::Triangles, true),
      cache("ic-ward", "IC split sphere, no gradients", IcMetric::Ward, false, false, true),
      cache("ic-ward-grad-nc", "IC split sphere + gradients + neighbour clamp", IcMetric::Ward, true, true, false),
      cache("ic-ward-nc", "IC split sphere + neighbour clamp, no gradients", IcMetric::Ward, false, true, false),
      cache("ic-tl-grad", "IC Tabellion-Lamorlette + gradients", IcMetric::TabellionLamorlette, true, false, true),
      cache("ic-tl", "IC Tabellion-Lamorlette, no gradients", IcMetric::TabellionLamorlette, false, false, false),
      cache("ic-tl-grad-nc", "IC Tabellion-Lamorlette + gradients + neighbour clamp", IcMetric::TabellionLamorlette,
            true, true, false),
      cache("ic-tl-nc", "IC Tabellion-Lamorlette + neighbour clamp, no gradients", IcMetric::TabellionLamorlette,
            false, true, false),
      volume_records(),
  };
  return methods;
}

const StudyMethod* find_study_method(const std::string& id) {
  for (const StudyMethod& m : study_methods())
    if (m.id == id) return &m;
  return nullptr;
}

StudyLadders study_ladders(bool quick) {
  StudyLadders l;
  if (quick) {
    l.spp = {4, 8, 16, 32, 64, 128};
    l.accuracies = {0.6f, 0.4f, 0.25f};
    l.errors = {1e-3f, 2.5e-4f, 6e-5f};
    l.budgets = {500, 1000, 2000, 4000};
  } else {
    l.spp = {4, 8, 16, 32, 64, 128, 256, 512, 1024};
    l.accuracies = {0.8f, 0.6f, 0.5f, 0.4f, 0.3f, 0.2f, 0.15f};
    l.errors = {4e-3f, 1e-3f, 5e-4f, 2.5e-4f, 1.2e-4f, 6e-5f, 3e-5f};
    l.budgets = {500, 1000, 2000, 4000, 8000};
  }
  return l;
}

}  // namespace icvk

namespace icvk {

float accuracy_for_budget(const std::vector<std::pair<float, uint64_t>>& tried, uint32_t budget) {
  auto clamp_a = [](double a) { return static_cast<float>(std::clamp(a, 0.02, 1.0)); };
  std::vector<std::pair<float, uint64_t>> runs;
  for (const auto& t : tried)
    if (t.first > 0 && t.second > 0) runs.push_back(t);
  if (runs.empty()) return 0.4f;
  // Records grow about as a^(-3/2) (the splat covers the image with discs of radius ~ a); with one
  // run that exponent gives the step, with more the runs themselves do.
  if (runs.size() == 1)
    return clamp_a(double(runs[0].first) * std::pow(double(runs[0].second) / budget, 2.0 / 3.0));
  // The two runs nearest the budget in log records.
  std::sort(runs.begin(), runs.end(), [&](const auto& x, const auto& y) {
    return std::fabs(std::log(double(x.second) / budget)) < std::fabs(std::log(double(y.second) / budget));
  });
  const auto &p = runs[0], &q = runs[1];
  const double dr = std::log(double(q.second) / double(p.second));
  if (std::fabs(dr) < 1e-9 || p.first == q.first)
    return clamp_a(double(p.first) * std::pow(double(p.second) / budget, 2.0 / 3.0));
  double slope = std::log(double(q.first) / double(p.first)) / dr;  // d log a / d log records
  if (!(slope < -0.1) || slope < -5.0) slope = -2.0 / 3.0;  // noise in the counts: the usual law
  return clamp_a(double(p.first) * std::exp(slope * std::log(double(budget) / double(p.second))));
}

}  // namespace icvk
