#include "methods/render_methods.h"

#include <array>
#include <stdexcept>

#include "ic/ic_render.h"
#include "shared/features.h"

namespace icvk {
namespace {

// clang-format off
const std::array<MethodInfo, 3> k_methods = {{
    // method                         name      description              kernel              pass         media kernel               cache render  cache steps    cpu    preview
    {RenderMethod::PathTrace,       "pt",     "path tracer",           "passes/pathtrace", "pathtrace", "passes/pathtrace_media",  nullptr,      nullptr,       true,  true},
    {RenderMethod::Direct,          "direct", "direct lighting only",  "passes/direct",    "direct",    nullptr,                   nullptr,      nullptr,       true,  false},
    {RenderMethod::IrradianceCache, "ic",     "irradiance cache",      nullptr,            nullptr,     "passes/pathtrace_media",  render_ic,    make_ic_steps, false, true},
}};
// clang-format on

bool in_set(const MethodInfo& m, MethodSet set) {
  return set == MethodSet::All || (set == MethodSet::Preview && m.preview) || (set == MethodSet::CpuBackend && m.cpu_backend);
}

}  // namespace

std::span<const MethodInfo> render_methods() { return k_methods; }

void check_renders_media(const MethodInfo& m, uint32_t feature_mask, const std::string& scene_name) {
  if ((feature_mask & gpu::k_feature_media) == 0u || m.media_kernel) return;
  std::string able;
  for (const MethodInfo& info : k_methods)
    if (info.media_kernel) able += (able.empty() ? "" : ", ") + std::string("--method ") + info.name;
  throw std::invalid_argument(scene_name + ": the scene has participating media, which --method " + m.name +
                              " does not render yet (" + able + (able.find(",") == std::string::npos ? " does)" : " do)"));
}

SampleKernel sample_kernel(const MethodInfo& m, uint32_t feature_mask, const std::string& scene_name) {
  check_renders_media(m, feature_mask, scene_name);
  if ((feature_mask & gpu::k_feature_media) != 0u) return {m.media_kernel, &k_media_render_bindings};
  return {m.kernel, &k_render_bindings};
}

const MethodInfo& method_info(RenderMethod m) {
  for (const MethodInfo& info : k_methods)
    if (info.method == m) return info;
  throw std::logic_error("render method " + std::to_string(static_cast<int>(m)) + " has no row in the method table");
}

const MethodInfo* find_method(std::string_view name) {
  for (const MethodInfo& info : k_methods)
    if (name == info.name) return &info;
  return nullptr;
}

RenderMethod parse_method(std::string_view name, MethodSet set) {
  const MethodInfo* m = find_method(name);
  if (!m || !in_set(*m, set))
    throw std::invalid_argument("unknown method '" + std::string(name) + "' (" + method_list(set, true) + ")");
  return m->method;
}

std::vector<std::string> method_names(MethodSet set) {
  std::vector<std::string> names;
  for (const MethodInfo& m : k_methods)
    if (in_set(m, set)) names.emplace_back(m.name);
  return names;
}

std::string method_list(MethodSet set, bool descriptions) {
  std::vector<std::string> items;
  for (const MethodInfo& m : k_methods)
    if (in_set(m, set)) items.push_back(descriptions ? std::string(m.name) + " (" + m.description + ")" : std::string(m.name));
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += i + 1 == items.size() ? " or " : ", ";
    s += items[i];
  }
  return s;
}

}  // namespace icvk
