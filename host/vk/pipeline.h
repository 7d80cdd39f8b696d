#pragma once
// Compute pipelines from embedded SPIR-V plus specialization constants. Each distinct
// (shader, bindings, push size, constants) is created once per process and kept; the driver's
// VkPipelineCache is loaded from and saved to the user's cache directory.
//
// Note for lavapipe: Mesa compiles with LLVM at the first dispatch, not here, so the first
// dispatch of each pipeline is the slow one; Mesa's own disk cache (MESA_SHADER_CACHE_DIR)
// makes later processes fast.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shared/layout.h"
#include "util/embedded_shader.h"
#include "vk/handle.h"

namespace icvk::vk {

class Context;

struct SpecConstant {
  uint32_t id = 0;
  uint32_t value = 0;  // 32-bit pattern: uint, int, VkBool32, or float bits
};

struct PipelineDesc {
  const EmbeddedShader* shader = nullptr;
  std::vector<VkDescriptorType> bindings;  // binding i has type bindings[i], set 0
  uint32_t push_constant_size = 0;
  uint32_t local_size_x = ICVK_DEFAULT_LOCAL_SIZE_X;  // specialization constant ICVK_SPEC_LOCAL_SIZE_X
  std::vector<SpecConstant> constants;  // ids other than the framework's

  std::string key() const;
};

class ComputePipeline {
 public:
  ComputePipeline(Context& ctx, VkPipelineCache cache, const PipelineDesc& desc);

  const std::string& name() const { return name_; }
  VkPipeline handle() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  uint32_t local_size_x() const { return local_size_x_; }
  const std::vector<VkDescriptorType>& bindings() const { return bindings_; }
  uint32_t push_constant_size() const { return push_size_; }
  const std::string& constants() const { return key_; }  // "id=value,..." of its specialization
  // First-dispatch bookkeeping (CommandBatch): whether it was dispatched, and the wall time of
  // the pass it was first dispatched in (its compile included where the driver compiles at the
  // first dispatch, as lavapipe does; -1 until measured).
  bool dispatched() const { return dispatched_; }
  void mark_dispatched() const { dispatched_ = true; }
  double first_dispatch_ms() const { return first_dispatch_ms_; }
  void set_first_dispatch_ms(double ms) const { first_dispatch_ms_ = ms; }

 private:
  std::string name_;
  uint32_t local_size_x_;
  std::vector<VkDescriptorType> bindings_;
  uint32_t push_size_;
  std::string key_;
  mutable bool dispatched_ = false;
  mutable double first_dispatch_ms_ = -1.0;
  UniqueDescriptorSetLayout set_layout_;
  UniquePipelineLayout layout_;
  UniquePipeline pipeline_;
};

class PipelineLibrary {
 public:
  // The pipeline cache file lives in `cache_dir` (default: user_cache_dir(); empty: none).
  explicit PipelineLibrary(Context& ctx);
  PipelineLibrary(Context& ctx, const std::filesystem::path& cache_dir);
  ~PipelineLibrary();  // saves the pipeline cache
  PipelineLibrary(const PipelineLibrary&) = delete;
  PipelineLibrary& operator=(const PipelineLibrary&) = delete;

  const ComputePipeline& get(const PipelineDesc& desc);
  size_t created() const { return pipelines_.size(); }
  // Every pipeline made so far, in key order.
  std::vector<const ComputePipeline*> all() const;
  size_t reused() const { return reused_; }
  bool loaded_from_disk() const { return loaded_bytes_ > 0; }
  const std::filesystem::path& cache_file() const { return cache_file_; }
  // Writes the driver's cache data atomically (temp file + rename); false, with a warning, on failure.
  bool save() const;

 private:
  Context& ctx_;
  std::filesystem::path cache_file_;
  size_t loaded_bytes_ = 0;
  size_t reused_ = 0;
  UniquePipelineCache cache_;
  std::map<std::string, std::unique_ptr<ComputePipeline>> pipelines_;
};

}  // namespace icvk::vk
