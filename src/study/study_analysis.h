// study_analysis.h: equal-error and equal-time comparisons against the path tracer. The path
// tracer's error-vs-time curve is interpolated in log-log between its runs (made monotone, since a
// noisy run can beat the next); beyond its ends it is extended with slope -1/2, the rate of an
// unbiased Monte Carlo estimator, and the sentence says so.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "study/study_results.h"

namespace icvk {

struct TimeErrorPoint {
  double time_ms = 0, error = 0;
};

class PathTracerCurve {
 public:
  explicit PathTracerCurve(std::vector<TimeErrorPoint> points);  // any order; non-positive points dropped
  bool empty() const { return points_.empty(); }
  // Time the path tracer needs for `error`; `extrapolated` says whether it is off the measured range.
  double time_for_error(double error, bool& extrapolated) const;
  double error_at_time(double time_ms, bool& extrapolated) const;

 private:
  std::vector<TimeErrorPoint> points_;  // by time, errors non-increasing
};

// Glossy: the image on the glossy surfaces alone (the light they reflect; issue #17's measure).
// Volume: the light media scatter to the camera, per pixel; VolumeBlocks: the same over 8 x 8 blocks;
// IndirectBlocks: the indirect light over 8 x 8 blocks (the splotches a per-pixel error hides in noise).
enum class ErrorPart { Full, Indirect, Glossy, Volume, VolumeBlocks, IndirectBlocks };

// The Pareto frontier of (time, error) points: by time, each point with a lower error than every
// faster one (ties in time keep the lower error). What a method's knobs can buy: the best error at
// each time.
std::vector<TimeErrorPoint> pareto_frontier(std::vector<TimeErrorPoint> points);

// "Does more time buy accuracy": among the cache runs (every cache method), the fastest run's
// error and the best error of the runs within `factor` times its time (issue #15: at 8x, at most
// half). nullopt without two cache runs with an error.
struct AccuracyForTime {
  TimeErrorPoint fastest, best;
  double factor = 0;
};
std::optional<AccuracyForTime> accuracy_for_time(const StudyScene& scene, ErrorPart part, double factor);

// The error a comparison uses: the noise-corrected relative RMSE when the reference has variance.
double study_error(const StudyRun& run, ErrorPart part);

PathTracerCurve path_tracer_curve(const StudyScene& scene, ErrorPart part);

// Fills scene.findings and scene.headline: at the headline run (the headline method at the default
// accuracy) the equal-error and equal-time sentences for the indirect light (the headline) and the
// full image, then every cache method's best equal-error speed-up on the indirect light.
void analyse_study_scene(StudyScene& scene);

}  // namespace icvk
