#include "vk/pipeline.h"

#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "util/hash.h"
#include "util/paths.h"
#include "vk/check.h"
#include "vk/context.h"

namespace icvk::vk {
namespace {

std::string hex(const uint8_t* bytes, size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += digits[bytes[i] >> 4];
    s += digits[bytes[i] & 15];
  }
  return s;
}

// The cache file is the driver's data followed by our trailer: its length, its FNV-1a hash and
// a magic word. A file whose trailer does not match (truncated, corrupted, not ours) is ignored.
constexpr uint64_t k_trailer_magic = 0x3130435043564349ull;  // "ICVKPC01"
struct CacheTrailer {
  uint64_t size;
  uint64_t hash;
  uint64_t magic;
};


// The driver data inside a cache file, or nothing when the file is not an intact cache written by
// this very device and driver (VkPipelineCacheHeaderVersionOne: 32 bytes, ids and UUID must match).
std::vector<char> valid_cache_data(std::vector<char> file, const DeviceInfo& info) {
  constexpr size_t header_size = 16 + VK_UUID_SIZE;
  if (file.size() < sizeof(CacheTrailer) + header_size) return {};
  CacheTrailer t;
  std::memcpy(&t, file.data() + file.size() - sizeof t, sizeof t);
  size_t data_size = file.size() - sizeof t;
  if (t.magic != k_trailer_magic || t.size != data_size || t.hash != fnv1a(file.data(), data_size)) return {};
  uint32_t header[4];
  std::memcpy(header, file.data(), sizeof header);
  if (header[0] != header_size || header[1] != VK_PIPELINE_CACHE_HEADER_VERSION_ONE || header[2] != info.vendor_id ||
      header[3] != info.device_id || std::memcmp(file.data() + 16, info.pipeline_cache_uuid, VK_UUID_SIZE) != 0)
    return {};
  file.resize(data_size);
  return file;
}

}  // namespace

std::string PipelineDesc::key() const {
  std::ostringstream k;
  k << (shader ? shader->name : "?") << "|ls=" << local_size_x << "|pc=" << push_constant_size << "|b=";
  for (VkDescriptorType t : bindings) k << static_cast<int>(t) << ",";
  k << "|c=";
  for (const SpecConstant& c : constants) k << c.id << ":" << c.value << ",";
  return k.str();
}

ComputePipeline::ComputePipeline(Context& ctx, VkPipelineCache cache, const PipelineDesc& desc)
    : name_(desc.shader ? std::string(desc.shader->name) : std::string("?")),
      local_size_x_(desc.local_size_x),
      bindings_(desc.bindings),
      push_size_(desc.push_constant_size) {
  for (const SpecConstant& c : desc.constants) key_ += (key_.empty() ? "" : ",") + std::to_string(c.id) + "=" + std::to_string(c.value);
  if (!desc.shader) throw std::invalid_argument("pipeline without a shader");
  const DeviceInfo& info = ctx.info();
  if (desc.local_size_x == 0 || desc.local_size_x > info.max_workgroup_invocations)
    throw std::invalid_argument("pipeline '" + name_ + "': workgroup size " + std::to_string(desc.local_size_x) +
                                " outside 1.." + std::to_string(info.max_workgroup_invocations));
  if (desc.push_constant_size > info.max_push_constants || desc.push_constant_size % 4 != 0)
    throw std::invalid_argument("pipeline '" + name_ + "': push constants of " + std::to_string(desc.push_constant_size) +
                                " bytes (the device allows " + std::to_string(info.max_push_constants) + ", multiple of 4)");
  if (desc.bindings.size() > info.max_push_descriptors)
    throw std::invalid_argument("pipeline '" + name_ + "': " + std::to_string(desc.bindings.size()) +
                                " bindings; push descriptors allow " + std::to_string(info.max_push_descriptors) + " on " +
                                info.name);
  for (const SpecConstant& c : desc.constants)
    if (c.id == ICVK_SPEC_LOCAL_SIZE_X)
      throw std::invalid_argument("pipeline '" + name_ + "': specialization constant id 0 is the workgroup size");

  VkDevice dev = ctx.device();
  std::vector<VkDescriptorSetLayoutBinding> lb;
  for (uint32_t i = 0; i < desc.bindings.size(); ++i)
    lb.push_back({i, desc.bindings[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  sl.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  sl.bindingCount = static_cast<uint32_t>(lb.size());
  sl.pBindings = lb.data();
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorSetLayout(dev, &sl, nullptr, &set_layout));
  set_layout_ = UniqueDescriptorSetLayout(dev, set_layout);

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.push_constant_size};
  VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pl.setLayoutCount = 1;
  pl.pSetLayouts = &set_layout;
  pl.pushConstantRangeCount = desc.push_constant_size ? 1 : 0;
  pl.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VK_CHECK(vkCreatePipelineLayout(dev, &pl, nullptr, &layout));
  layout_ = UniquePipelineLayout(dev, layout);

  VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  mi.codeSize = desc.shader->word_count * sizeof(uint32_t);
  mi.pCode = desc.shader->words;
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(dev, &mi, nullptr, &module));
  UniqueShaderModule module_owner(dev, module);

  std::vector<SpecConstant> constants = desc.constants;
  constants.push_back({ICVK_SPEC_LOCAL_SIZE_X, desc.local_size_x});
  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> values;
  for (const SpecConstant& c : constants) {
    entries.push_back({c.id, static_cast<uint32_t>(values.size() * sizeof(uint32_t)), sizeof(uint32_t)});
    values.push_back(c.value);
  }
  VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(), values.size() * sizeof(uint32_t), values.data()};

  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module;
  ci.stage.pName = "main";
  ci.stage.pSpecializationInfo = &spec;
  ci.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VK_CHECK(vkCreateComputePipelines(dev, cache, 1, &ci, nullptr, &pipeline));
  pipeline_ = UniquePipeline(dev, pipeline);
  ctx.name_object(VK_OBJECT_TYPE_PIPELINE, reinterpret_cast<uint64_t>(pipeline), name_);
}

PipelineLibrary::PipelineLibrary(Context& ctx) : PipelineLibrary(ctx, user_cache_dir()) {}

PipelineLibrary::PipelineLibrary(Context& ctx, const std::filesystem::path& dir) : ctx_(ctx) {
  const DeviceInfo& info = ctx.info();
  if (!dir.empty())
    cache_file_ = dir / ("pipelines-" + std::to_string(info.vendor_id) + "-" + std::to_string(info.device_id) + "-" +
                         hex(info.pipeline_cache_uuid, VK_UUID_SIZE) + ".bin");
  std::vector<char> data;
  if (!cache_file_.empty()) {
    std::ifstream in(cache_file_, std::ios::binary);
    if (in) data = valid_cache_data({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()}, info);
  }
  VkPipelineCacheCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  ci.initialDataSize = data.size();
  ci.pInitialData = data.empty() ? nullptr : data.data();
  VkPipelineCache cache = VK_NULL_HANDLE;
  VK_CHECK(vkCreatePipelineCache(ctx.device(), &ci, nullptr, &cache));
  cache_ = UniquePipelineCache(ctx.device(), cache);
  loaded_bytes_ = data.size();
}

PipelineLibrary::~PipelineLibrary() {
  if (!ctx_.device_lost() && !pipelines_.empty()) save();
}

const ComputePipeline& PipelineLibrary::get(const PipelineDesc& desc) {
  std::string key = desc.key();
  auto it = pipelines_.find(key);
  if (it != pipelines_.end()) {
    ++reused_;
    return *it->second;
  }
  auto p = std::make_unique<ComputePipeline>(ctx_, cache_.get(), desc);
  return *pipelines_.emplace(key, std::move(p)).first->second;
}

std::vector<const ComputePipeline*> PipelineLibrary::all() const {
  std::vector<const ComputePipeline*> out;
  for (const auto& [key, p] : pipelines_) out.push_back(p.get());
  return out;
}

bool PipelineLibrary::save() const {
  if (cache_file_.empty()) return false;
  size_t size = 0;
  if (vkGetPipelineCacheData(ctx_.device(), cache_.get(), &size, nullptr) != VK_SUCCESS) return false;
  std::vector<char> data(size);
  if (vkGetPipelineCacheData(ctx_.device(), cache_.get(), &size, data.data()) != VK_SUCCESS) return false;
  std::error_code ec;
  std::filesystem::create_directories(cache_file_.parent_path(), ec);
  // Concurrent processes (parallel tests) may save at once: each writes its own temp file and
  // renames it into place, which is atomic.
  std::filesystem::path tmp = cache_file_;
  tmp += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    CacheTrailer trailer{size, fnv1a(data.data(), size), k_trailer_magic};
    out.write(data.data(), static_cast<std::streamsize>(size));
    out.write(reinterpret_cast<const char*>(&trailer), sizeof trailer);
    if (!out) {
      std::cerr << "icvk: warning: could not write pipeline cache " << tmp << "\n";
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::filesystem::rename(tmp, cache_file_, ec);
  if (ec) {
    std::cerr << "icvk: warning: could not save pipeline cache " << cache_file_ << ": " << ec.message() << "\n";
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace icvk::vk
