// study_methods.h: the methods `icvk study` sweeps, in one table. A method is a name, how it sets
// up a render, and the ladders it is swept over (samples per pixel for the path tracer; accuracies
// and record budgets for caches). A later method (Hessian error control, glossy, media) joins every
// study, plot and report by adding a row here.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/render_types.h"

namespace icvk {

enum class StudyFamily { PathTracer, Cache };

struct StudyMethod {
  std::string id;     // "ic-ward-grad": file names, CSV, plot legends
  std::string label;  // "IC split sphere + gradients": the report's prose
  StudyFamily family = StudyFamily::Cache;
  std::function<void(RenderOptions&)> configure;  // from the scene's defaults to this method
  bool budgets = false;                           // also swept over record budgets
  bool headline = false;                          // the method the report's headline speaks of
  bool hessian = false;  // swept over the error threshold eps (StudyLadders::errors), not a
  bool glossy_only = false;  // differs from another method only on glossy scenes: run only there
  // The cache method of scenes with participating media (volumetric radiance records), run only
  // there; no other cache method renders media (docs/media.md).
  bool media_only = false;
};

// Every method, the path tracer first.
const std::vector<StudyMethod>& study_methods();
const StudyMethod* find_study_method(const std::string& id);

struct StudyLadders {
  std::vector<uint32_t> spp;            // path tracer
  std::vector<float> accuracies;        // split-sphere caches
  std::vector<float> errors;            // Hessian caches (eps)
  std::vector<uint32_t> budgets;        // caches with `budgets`
  uint32_t cache_direct_spp = 0;        // the cache's per-pixel direct pass (0: ic_default_direct_spp, per scene)
};

// The full sweep and the --quick one (a few minutes on lavapipe at 256x256).
StudyLadders study_ladders(bool quick);

// Accuracy a to try for `budget` records, from (a, records) runs made so far: log-log interpolation
// between the two runs that bracket the budget (or extrapolation from the two nearest), clamped to
// [0.02, 1]. With fewer than two runs: 0.4 * (records/budget)^(2/3) from the one, or 0.4.
float accuracy_for_budget(const std::vector<std::pair<float, uint64_t>>& tried, uint32_t budget);

}  // namespace icvk
