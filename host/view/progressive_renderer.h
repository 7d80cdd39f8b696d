// progressive_renderer.h: the preview's renderer. It runs on its own thread with its own Vulkan
// device (the window's device only copies and presents), so the frame loop never waits for it.
// Work comes in slices that fit the job's frame budget (util/slice_budget.h): the path tracer
// and the cache's direct pass one sample at a time, each cut into parts of the image, added on the
// host in the order the headless render adds them (so the finished image has the same bits); the
// cache's levels in slices of records. The cache shows an image as soon as the direct pass has
// one sample, and again after each level of the build, so records appear as they land. A new job
// (camera or settings) supersedes the running one at its next slice. The cache's records are
// world-space and are kept from camera to camera: each new view starts from them
// (RenderOptions::ic_initial_records) and adds records only where they leave pixels uncovered.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "render/render_types.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace icvk::view {

// What the window asks for: the scene's camera (with the job's resolution) and render options.
struct ViewJob {
  Camera camera;
  RenderOptions options;
  double frame_budget_ms = 0.0;  // the longest submission wanted (0: whole passes)
};

// Where the running job is, for the panel.
struct ViewProgress {
  std::string stage;                 // "primary pass", "ic: level 3 of 7", "direct pass", "done"
  uint32_t levels_done = 0, levels = 0;  // the cache's build (levels 0: not a cache job, or not yet known)
  uint32_t records = 0;
  uint32_t samples = 0, spp = 0;     // of the per-pixel pass (the path tracer, the cache's direct pass)
  double budget_ms = 0.0;            // the job's frame budget
  double slice_ms = 0.0;             // the last submission's time
};

// The cache's records and the options they were made with: kept from view to view, and across a
// new renderer of another image size (a window resize), since records are world-space.
struct KeptRecords {
  std::shared_ptr<const CacheRecords> records;  // radiance records with their coefficients
  RenderOptions options;
};

// A finished or partial image of one job.
struct ViewSnapshot {
  uint64_t job = 0;       // the generation submit() returned for it
  RenderOptions options;  // without ic_initial_records
  RenderResult result;    // colour, AOVs; for ic the cache's layers, records and stats
  bool complete = false;  // all spp (pt), or the cache built and splatted (ic)
  double job_ms = 0.0;    // wall time from the job's start to this snapshot
  // A cache image: the levels of the build it interpolates (levels_done < levels while it builds).
  uint32_t levels_done = 0, levels = 0;
  std::string stage;  // what it shows: "direct pass, 1 record level of 6", "final"
  // A cache image: the G-buffer points and the weights' parameters, for the pixel inspector
  // (pixel_inspector.h); shared by the job's snapshots.
  std::shared_ptr<const std::vector<glm::vec4>> position_depth, normal_material;
  gpu::IcPush push{};
  gpu::FrameUniforms frame{};  // the camera (the level overlay projects the records with it)
};

class ProgressiveRenderer {
 public:
  // Creates the render device and the scene's tables and buffers for width x height images.
  // `initial`: records to start from (another renderer's kept_records()).
  ProgressiveRenderer(const vk::ContextOptions& options, const Scene& scene, uint32_t width, uint32_t height,
                      KeptRecords initial = {});
  ~ProgressiveRenderer();
  ProgressiveRenderer(const ProgressiveRenderer&) = delete;
  ProgressiveRenderer& operator=(const ProgressiveRenderer&) = delete;

  // Starts `job` (the running one stops at its next slice); returns its generation.
  uint64_t submit(const ViewJob& job);
  // The latest image (null before the first); check() first to see errors.
  std::shared_ptr<const ViewSnapshot> snapshot() const;
  // What the renderer is doing now, for the panel ("ic: level 3 of 7, 1204 records").
  std::string status() const;
  ViewProgress progress() const;
  // Rethrows on the caller's thread an error the render thread met.
  void check() const;
  const std::string& device_name() const { return device_name_; }
  // The frame budget that suits the render device: 50 ms on a CPU device (lavapipe), 8 ms on a GPU.
  double default_frame_budget_ms() const { return cpu_device_ ? 50.0 : 8.0; }
  // Stops the render thread: the running job ends at its next slice, keeping its records. The
  // destructor calls it; snapshot() and kept_records() still answer afterwards.
  void stop();
  // The records made so far (those of an interrupted job included), for a successor renderer.
  KeptRecords kept_records() const;

 private:
  struct State;
  void run();
  void run_job(const ViewJob& job, uint64_t generation);
  struct JobContext;
  void run_cache_job(JobContext& j);
  void run_sample_job(JobContext& j);
  bool superseded(uint64_t generation) const;
  void publish(std::shared_ptr<const ViewSnapshot> s);
  void set_status(std::string s);
  void update_progress(const std::function<void(ViewProgress&)>& change);

  std::unique_ptr<State> state_;  // the device, tables and buffers, used by the render thread only
  std::string device_name_;
  bool cpu_device_ = false;
  uint32_t width_, height_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<ViewJob> pending_;
  uint64_t generation_ = 0;
  bool stop_ = false;
  std::shared_ptr<const ViewSnapshot> snapshot_;
  KeptRecords kept_;  // the cache's records so far (written by the render thread)
  ViewProgress progress_ = {"starting"};  // its stage is status()
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace icvk::view
