// study_report.h: writes a study's results: DIR/results.csv (a row per run), DIR/results.json
// (everything, the plot script's input) and DIR/report.html (plots, images, crops, heatmaps and
// the comparisons in sentences). Files are written atomically; errors name the file.
#pragma once
#include <filesystem>
#include <string>

#include "study/study_results.h"

namespace icvk {

void write_study_csv(const std::filesystem::path& path, const StudyResults& results);
void write_study_json(const std::filesystem::path& path, const StudyResults& results);
// `plots` lists, per scene, the plot PNGs that exist (relative paths); missing ones are skipped
// with a note in the report saying why (`plot_note`).
void write_study_html(const std::filesystem::path& path, const StudyResults& results, const std::string& plot_note);

// The plots the script writes for a scene, relative to the study directory (PNG; SVG beside).
std::vector<std::string> study_plot_files(const StudyScene& scene);

// A file-name-safe form of a name ("hard/corner-90" -> "hard-corner-90").
std::string study_slug(const std::string& name);

}  // namespace icvk
