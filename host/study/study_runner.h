// study_runner.h: runs `icvk study`'s sweep: per scene a converged reference (reused when one on
// disk fits), then every method of src/study/study_methods.h over its ladders, each run measured
// against the reference; images, crops and heatmaps of the runs the report shows.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "study/reference.h"
#include "study/study_methods.h"
#include "study/study_results.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk {

struct StudySceneSpec {
  std::filesystem::path file;
  std::string name, what;        // name: for files and headings ("cornell-box", "hard/corner-90")
  uint32_t width = 0, height = 0;  // 0: the study's default size
  bool hard = false;             // a hard case: a short sweep (path tracer + the headline method)
};

struct StudySettings {
  std::filesystem::path out;
  bool quick = false;
  uint32_t width = 0, height = 0;  // default size (0: 256x256 quick, 512x512 full)
  ReferenceSettings reference;
  bool quiet = false;
  std::string command;
  StudyLadders ladders;              // study_ladders(quick) unless the command line changed them
  std::vector<std::string> methods;  // only these method ids (empty: every method)
};

StudyResults run_study(vk::Context& ctx, vk::PipelineLibrary& pipelines, const std::vector<StudySceneSpec>& scenes,
                       const StudySettings& settings);

// The hard cases of assets/scenes/hard/cases.json (src/util/asset_paths.h's search), as specs.
std::vector<StudySceneSpec> hard_case_specs();

}  // namespace icvk
