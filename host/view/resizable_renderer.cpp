#include "view/resizable_renderer.h"

namespace icvk::view {

ResizableRenderer::ResizableRenderer(const vk::ContextOptions& options, const Scene& scene, Size2 size)
    : options_(options), scene_(scene),
      renderer_(std::make_unique<ProgressiveRenderer>(options, scene, size.width, size.height)),
      debounce_(size, k_settle) {}

bool ResizableRenderer::want(Size2 size, Clock::time_point now) {
  const std::optional<Size2> next = debounce_.update(size, now);
  if (!next) return false;
  const Clock::time_point start = Clock::now();
  // The old renderer stops first (its running job at its next slice, keeping the records it
  // finished), then hands over every record; and it goes before the new one is made: two render
  // devices at once would double the memory.
  renderer_->stop();
  KeptRecords kept = renderer_->kept_records();
  RendererChange change;
  change.size = *next;
  change.kept_records = kept.records ? static_cast<uint32_t>(kept.records->size()) : 0u;
  renderer_.reset();
  renderer_ = std::make_unique<ProgressiveRenderer>(options_, scene_, next->width, next->height, std::move(kept));
  change.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  changes_.push_back(change);
  debounce_.taken(*next);
  job_base_ += last_job_;
  last_job_ = 0;
  return true;
}

uint64_t ResizableRenderer::submit(const ViewJob& job) {
  last_job_ = renderer_->submit(job);
  return job_base_ + last_job_;
}

ShownImage ResizableRenderer::snapshot() const {
  ShownImage s;
  s.snapshot = renderer_->snapshot();
  if (s.snapshot) s.job = job_base_ + s.snapshot->job;
  return s;
}

}  // namespace icvk::view
