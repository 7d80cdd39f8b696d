#include "study/study_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace icvk {

PathTracerCurve::PathTracerCurve(std::vector<TimeErrorPoint> points) {
  std::erase_if(points, [](const TimeErrorPoint& p) { return !(p.time_ms > 0 && p.error > 0); });
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.time_ms < b.time_ms; });
  // A longer run that measured a larger error (noise in the error estimate) would make the curve
  // ambiguous; the best error reached by any time is the honest reading of "time to that error".
  for (size_t i = 1; i < points.size(); ++i) points[i].error = std::min(points[i].error, points[i - 1].error);
  points_ = std::move(points);
}

double PathTracerCurve::time_for_error(double error, bool& extrapolated) const {
  extrapolated = false;
  if (points_.empty() || !(error > 0)) return 0;
  const TimeErrorPoint &first = points_.front(), &last = points_.back();
  if (error >= first.error) {
    extrapolated = error > first.error;
    return first.time_ms * std::pow(first.error / error, 2.0);
  }
  if (error < last.error) {
    extrapolated = true;
    return last.time_ms * std::pow(last.error / error, 2.0);
  }
  for (size_t i = 1; i < points_.size(); ++i) {
    const TimeErrorPoint &a = points_[i - 1], &b = points_[i];
    if (error <= a.error && error >= b.error) {
      if (a.error == b.error) return a.time_ms;
      const double f = std::log(a.error / error) / std::log(a.error / b.error);
      return std::exp(std::log(a.time_ms) + f * std::log(b.time_ms / a.time_ms));
    }
  }
  return last.time_ms;
}

double PathTracerCurve::error_at_time(double time_ms, bool& extrapolated) const {
  extrapolated = false;
  if (points_.empty() || !(time_ms > 0)) return 0;
  const TimeErrorPoint &first = points_.front(), &last = points_.back();
  if (time_ms <= first.time_ms) {
    extrapolated = time_ms < first.time_ms;
    return first.error * std::sqrt(first.time_ms / time_ms);
  }
  if (time_ms >= last.time_ms) {
    extrapolated = time_ms > last.time_ms;
    return last.error * std::sqrt(last.time_ms / time_ms);
  }
  for (size_t i = 1; i < points_.size(); ++i) {
    const TimeErrorPoint &a = points_[i - 1], &b = points_[i];
    if (time_ms <= b.time_ms) {
      const double f = std::log(time_ms / a.time_ms) / std::log(b.time_ms / a.time_ms);
      return std::exp(std::log(a.error) + f * std::log(b.error / a.error));
    }
  }
  return last.error;
}

double study_error(const StudyRun& run, ErrorPart part) {
  const ImageMetrics& m = part == ErrorPart::Full       ? run.full
                          : part == ErrorPart::Indirect ? run.indirect
                          : part == ErrorPart::Glossy   ? run.glossy
                          : part == ErrorPart::Volume   ? run.volume
                          : part == ErrorPart::VolumeBlocks ? run.volume_blocks
                                                            : run.indirect_blocks;
  return m.has_variance ? m.nrmse_corrected : m.nrmse;
}

PathTracerCurve path_tracer_curve(const StudyScene& scene, ErrorPart part) {
  std::vector<TimeErrorPoint> points;
  for (const StudyRun& r : scene.runs)
    if (r.family == "pt") points.push_back({r.wall_ms, study_error(r, part)});
  return PathTracerCurve(std::move(points));
}

namespace {

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof text, fmt, a, b, c, d);
  return text;
}

std::string describe(const StudyRun& r) {
  if (r.knob == "spp") return std::to_string(r.spp) + " spp";
  if (r.knob == "budget")
    return "a budget of " + std::to_string(r.budget) + " records (" + std::to_string(r.records) + " made)";
  if (r.knob == "error") return format("eps = %.2g", r.error) + " (" + std::to_string(r.records) + " records)";
  return format("a = %.2f", r.accuracy) + " (" + std::to_string(r.records) + " records)";
}

std::string part_name(ErrorPart part) {
  return part == ErrorPart::Full       ? "the image"
         : part == ErrorPart::Indirect ? "the indirect light"
         : part == ErrorPart::Glossy   ? "the light glossy surfaces reflect"
         : part == ErrorPart::Volume   ? "the light media scatter"
                                       : "the light media scatter at 8-pixel blocks";
}

// "At 2.10 % relative RMSE of the image, IC ... (a = 0.40, 2589 records) takes 3.1 s; the path tracer
// needs 106 s to reach it: the cache is 34x faster."
std::string equal_error_sentence(const StudyRun& r, ErrorPart part, const PathTracerCurve& pt, double& speedup) {
  bool extrapolated = false;
  const double e = study_error(r, part);
  speedup = 0;
  // Exact (a black or all-sky scene), below the reference's own noise (the corrected error is
  // clamped at 0), or no path tracer curve to read: no speed-up can be stated.
  if (!(e > 0) || pt.empty())
    return r.label + " at " + describe(r) + " shows no error in " + part_name(part) +
           " above the reference's own noise: there is no equal-error speed-up to state (a more converged "
           "reference would measure one).";
  const double t_pt = pt.time_for_error(e, extrapolated);
  speedup = r.wall_ms > 0 ? t_pt / r.wall_ms : 0;
  return format("At %.2f %% relative RMSE of ", 100 * e) + part_name(part) + ", " + r.label + " at " + describe(r) +
         format(" takes %.2f s; the path tracer needs %.2f s to reach that error", r.wall_ms / 1e3, t_pt / 1e3) +
         (extrapolated ? " (extrapolated beyond its measured runs at slope -1/2)" : "") +
         format(": the cache is %.1fx faster.", speedup);
}

std::string equal_time_sentence(const StudyRun& r, ErrorPart part, const PathTracerCurve& pt) {
  bool extrapolated = false;
  if (!(study_error(r, part) > 0) || pt.empty()) return {};
  const double e_pt = pt.error_at_time(r.wall_ms, extrapolated);
  return format("In the same %.2f s the path tracer reaches %.2f %% relative RMSE of ", r.wall_ms / 1e3, 100 * e_pt) +
         part_name(part) + (extrapolated ? " (extrapolated)" : "") +
         format(" against the cache's %.2f %% (%.1fx lower error).", 100 * study_error(r, part),
                study_error(r, part) > 0 ? e_pt / study_error(r, part) : 0.0);
}

}  // namespace

std::vector<TimeErrorPoint> pareto_frontier(std::vector<TimeErrorPoint> points) {
  std::erase_if(points, [](const TimeErrorPoint& p) { return !(p.time_ms > 0) || !(p.error > 0); });
  std::sort(points.begin(), points.end(), [](const TimeErrorPoint& a, const TimeErrorPoint& b) {
    return a.time_ms != b.time_ms ? a.time_ms < b.time_ms : a.error < b.error;
  });
  std::vector<TimeErrorPoint> out;
  for (const TimeErrorPoint& p : points)
    if (out.empty() || p.error < out.back().error) out.push_back(p);
  return out;
}

std::optional<AccuracyForTime> accuracy_for_time(const StudyScene& scene, ErrorPart part, double factor) {
  std::vector<TimeErrorPoint> points;
  for (const StudyRun& r : scene.runs)
    if (r.family != "pt") points.push_back({r.wall_ms, study_error(r, part)});
  const std::vector<TimeErrorPoint> front = pareto_frontier(points);
  if (front.size() < 2) return std::nullopt;
  AccuracyForTime a;
  a.fastest = front.front();
  a.best = a.fastest;
  a.factor = factor;
  for (const TimeErrorPoint& p : front)
    if (p.time_ms <= factor * a.fastest.time_ms) a.best = p;
  return a;
}

void analyse_study_scene(StudyScene& scene) {
  scene.findings.clear();
  scene.headline.clear();
  scene.headline_speedup = 0;
  const PathTracerCurve full = path_tracer_curve(scene, ErrorPart::Full);
  const PathTracerCurve indirect = path_tracer_curve(scene, ErrorPart::Indirect);
  // Per cache method: its run with the largest equal-error speed-up on the indirect light.
  std::map<std::string, std::pair<double, const StudyRun*>> best;
  // (Volume records: their light is the volume's, stated below; their "indirect" is mostly the
  // path-traced surfaces'.)
  for (const StudyRun& r : scene.runs) {
    if (r.family == "pt" || r.volume.values > 0) continue;
    double s = 0;
    equal_error_sentence(r, ErrorPart::Indirect, indirect, s);
    auto& b = best[r.method];
    if (!b.second || s > b.first) b = {s, &r};
  }
  // The headline is about the indirect light, what the cache computes: both methods estimate the
  // emission seen and the direct light the same way (the cache's direct pass is the path tracer's
  // first bounce), and in the full image that part's noise (at emitter edges above all) can dominate.
  const StudyRun* head = nullptr;
  for (const StudyRun& r : scene.runs)
    if (r.headline) head = &r;
  if (head) {
    double s = 0;
    scene.headline = equal_error_sentence(*head, ErrorPart::Indirect, indirect, s);
    scene.headline_speedup = s;
    scene.findings.push_back(scene.headline);
    double sf = 0;
    for (std::string sentence : {equal_time_sentence(*head, ErrorPart::Indirect, indirect),
                                 equal_error_sentence(*head, ErrorPart::Full, full, sf),
                                 equal_time_sentence(*head, ErrorPart::Full, full)})
      if (!sentence.empty()) scene.findings.push_back(std::move(sentence));
    // Glossy scenes: the light their glossy surfaces reflect, at equal time (issue #17's target).
    if (head->glossy.values > 0) {
      const PathTracerCurve glossy = path_tracer_curve(scene, ErrorPart::Glossy);
      const std::string sentence = equal_time_sentence(*head, ErrorPart::Glossy, glossy);
      if (!sentence.empty()) scene.findings.push_back(sentence);
    }
  }
  for (const auto& [method, b] : best) {
    double s = 0;
    scene.findings.push_back("Best run of " + method + ": " +
                             equal_error_sentence(*b.second, ErrorPart::Indirect, indirect, s));
  }
  // Scenes with media: what the path tracer's light scattered in media costs, the baseline of
  // issue #18's target (a volume cache at a third of its error at equal time).
  const StudyRun* fastest = nullptr;
  const StudyRun* slowest = nullptr;
  for (const StudyRun& r : scene.runs) {
    if (r.family != "pt" || r.volume.values == 0) continue;
    if (!fastest || r.wall_ms < fastest->wall_ms) fastest = &r;
    if (!slowest || r.wall_ms > slowest->wall_ms) slowest = &r;
  }
  if (fastest && slowest != fastest)
    scene.findings.push_back(
        format("The light media scatter: the path tracer has %.2f %% relative RMSE at %.2f s (", 100 * study_error(*fastest, ErrorPart::Volume),
               fastest->wall_ms / 1e3) +
        describe(*fastest) + format(") and %.2f %% at %.2f s (", 100 * study_error(*slowest, ErrorPart::Volume), slowest->wall_ms / 1e3) +
        describe(*slowest) + ").");
  // The volumetric radiance records against it at equal time, per pixel and at 8-pixel blocks
  // (the target: at most a third of the path tracer's error), with what they cost.
  const PathTracerCurve volume = path_tracer_curve(scene, ErrorPart::Volume);
  const PathTracerCurve volume_blocks = path_tracer_curve(scene, ErrorPart::VolumeBlocks);
  for (const StudyRun& r : scene.runs) {
    if (r.family != "cache" || r.volume.values == 0) continue;
    std::string sentence = r.label + " at " + describe(r) +
                           format(": %.0f KiB with the lookup grid, %.2f s in all. ", double(r.volume_bytes) / 1024.0,
                                  r.wall_ms / 1e3);
    for (const std::string& part : {equal_time_sentence(r, ErrorPart::Volume, volume),
                                    equal_time_sentence(r, ErrorPart::VolumeBlocks, volume_blocks)})
      sentence += part.empty() ? "" : part + " ";
    scene.findings.push_back(sentence.substr(0, sentence.find_last_not_of(' ') + 1));
  }
  const bool media = std::any_of(scene.runs.begin(), scene.runs.end(), [](const StudyRun& r) { return r.volume.values > 0; });
  if (const auto a = media ? std::nullopt : accuracy_for_time(scene, ErrorPart::Indirect, 8.0))
    scene.findings.push_back(
        format("Time buys accuracy: the fastest cache run (%.2f s) has %.2f %% relative RMSE of the indirect light; ",
               a->fastest.time_ms / 1e3, 100 * a->fastest.error) +
        format("the best cache run within %.0fx its time (%.2f s) has %.2f %%, %.2fx less (the goal of issue #15: "
               "at least 2x).",
               a->factor, a->best.time_ms / 1e3, 100 * a->best.error,
               a->best.error > 0 ? a->fastest.error / a->best.error : 0.0));
}

}  // namespace icvk
