// study_results.h: what `icvk study` measured, per scene and run; written as CSV, JSON and HTML
// by study_report.h, plotted by scripts/study_plots.py from the JSON.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "metrics/image_metrics.h"
#include "render/render_types.h"

namespace icvk {

struct StudyRun {
  std::string method, label, family;  // family: "pt" or "cache"
  std::string knob;                   // "spp", "accuracy", "error" (Hessian eps) or "budget"
  double knob_value = 0;
  uint32_t spp = 0;
  double accuracy = 0;
  double error = 0;                   // Hessian methods: the eps the records were sized with
  uint32_t budget = 0;                // asked records ("budget" runs)
  uint64_t records = 0, rays = 0, fallback_pixels = 0, surface_pixels = 0;
  double wall_ms = 0, gpu_ms = 0, compile_ms = 0;
  std::vector<PassTime> passes, host_passes;
  ImageMetrics full, indirect;  // against the reference's image and its indirect part
  ImageMetrics indirect_blocks; // ... the indirect part's means over 8 x 8 pixel blocks (issue #15's splotches)
  ImageMetrics glossy;          // the image on glossy surfaces alone (pixels whose material is glossy; empty: none)
  ImageMetrics volume;          // the light media scatter to the camera (the volume AOV; empty: no media)
  ImageMetrics volume_blocks;   // ... its means over 8 x 8 pixel blocks
  uint64_t volume_records = 0, volume_bytes = 0;  // volumetric radiance records, and their memory with the lookup grid
  bool finite = true;           // every value of the image was finite
  bool headline = false;        // the run the headline sentence is about (default settings)
  std::string image, heatmap;   // PNG paths relative to the study directory (some runs only)
};

struct StudyReferenceInfo {
  std::string file;  // relative to the study directory, or absolute
  uint32_t spp = 0;
  double rel_std_error = 0, wall_ms = 0;
  bool reused = false;
  std::string image, indirect_image;  // PNGs
};

struct StudyScene {
  std::string name, file, what;  // what: a hard case's one-line description
  uint32_t width = 0, height = 0;
  StudyReferenceInfo reference;
  std::vector<StudyRun> runs;
  std::vector<std::string> findings;  // the equal-error and equal-time comparisons, in sentences
  std::string headline;               // the headline method's equal-error speed-up, one sentence
  double headline_speedup = 0;        // of the indirect light at the headline run (0: none)
  std::vector<std::string> crops;     // "x,y,w,h" windows the report shows
  std::vector<std::string> crop_images;  // per crop: "<label>|<png>" entries
};

struct StudyResults {
  std::string device, version, command;
  bool quick = false;
  double total_s = 0;
  std::vector<std::pair<std::string, double>> cold_compile_ms;  // per method: a cheap render's cold - warm wall time
  std::vector<StudyScene> scenes;
};

}  // namespace icvk
