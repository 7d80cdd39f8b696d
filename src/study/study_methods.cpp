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

}  // namespace

const std::vector<StudyMethod>& study_methods() {
  static const std::vector<StudyMethod> methods = {
      {"pt", "path tracer", StudyFamily::PathTracer, [](RenderOptions& o) { o.method = RenderMethod::PathTrace; }},
      cache("ic-ward-grad", "IC split sphere + gradients", IcMetric::Ward, true, false, true, true),
      cache("ic-ward", "IC split sphere, no gradients", IcMetric::Ward, false, false, true),
      cache("ic-ward-grad-nc", "IC split sphere + gradients + neighbour clamp", IcMetric::Ward, true, true, false),
      cache("ic-ward-nc", "IC split sphere + neighbour clamp, no gradients", IcMetric::Ward, false, true, false),
      cache("ic-tl-grad", "IC Tabellion-Lamorlette + gradients", IcMetric::TabellionLamorlette, true, false, true),
      cache("ic-tl", "IC Tabellion-Lamorlette, no gradients", IcMetric::TabellionLamorlette, false, false, false),
      cache("ic-tl-grad-nc", "IC Tabellion-Lamorlette + gradients + neighbour clamp", IcMetric::TabellionLamorlette,
            true, true, false),
      cache("ic-tl-nc", "IC Tabellion-Lamorlette + neighbour clamp, no gradients", IcMetric::TabellionLamorlette,
            false, true, false),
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
    l.budgets = {500, 1000, 2000};
  } else {
    l.spp = {4, 8, 16, 32, 64, 128, 256, 512, 1024};
    l.accuracies = {0.8f, 0.6f, 0.5f, 0.4f, 0.3f, 0.2f, 0.15f};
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
