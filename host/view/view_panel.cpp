#include "view/view_panel.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <stdexcept>

#include "view/presenter.h"
#include "vk/check.h"

namespace icvk::view {
Panel::Panel(GLFWwindow* window, vk::Context& ctx, const Presenter& presenter) : ctx_(ctx) {
  // The 1.86 backend allocates its descriptor sets (the font texture) from a pool we own.
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  pi.maxSets = 8;
  pi.poolSizeCount = 1;
  pi.pPoolSizes = &size;
  VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pi, nullptr, &pool_));

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForVulkan(window, true);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = ctx.instance();
  info.PhysicalDevice = ctx.physical_device();
  info.Device = ctx.device();
  info.QueueFamily = ctx.queue_family();
  info.Queue = ctx.queue();
  info.DescriptorPool = pool_;
  info.MinImageCount = presenter.min_image_count();
  info.ImageCount = std::max(presenter.image_count(), presenter.min_image_count());
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = nullptr;
  if (!ImGui_ImplVulkan_Init(&info, presenter.render_pass())) throw std::runtime_error("ImGui's Vulkan backend failed to start");

  // The font atlas, uploaded once.
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  ImGui_ImplVulkan_CreateFontsTexture(cmd);
  VK_CHECK(vkEndCommandBuffer(cmd));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(ctx.queue(), 1, &si, VK_NULL_HANDLE));
  VK_CHECK(vkQueueWaitIdle(ctx.queue()));
  vkFreeCommandBuffers(ctx.device(), ctx.command_pool(), 1, &cmd);
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Panel::~Panel() {
  vkDeviceWaitIdle(ctx_.device());
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr);
}

bool Panel::wants_mouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool Panel::wants_keyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

void Panel::set_scale(float content_scale) {
  scale_ = content_scale > 0.0f ? content_scale : 1.0f;
  // From the unscaled style each time: ScaleAllSizes multiplies what is there. The font is the
  // built-in one, scaled when drawn (a rebuilt atlas would need a new font texture upload).
  ImGuiStyle style;
  ImGui::StyleColorsDark(&style);
  style.ScaleAllSizes(scale_);
  ImGui::GetStyle() = style;
  ImGui::GetIO().FontGlobalScale = scale_;
}

bool Panel::build(PanelControls& c, const PanelFigures& f) {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  bool changed = false;
  if (c.visible) {
    // ImGui's coordinates are the window's; the layout is in framebuffer pixels (HiDPI: larger).
    const ImVec2 fb_scale = ImGui::GetIO().DisplayFramebufferScale;
    const float sx = fb_scale.x > 0.0f ? fb_scale.x : 1.0f, sy = fb_scale.y > 0.0f ? fb_scale.y : 1.0f;
    ImGuiWindowFlags flags = 0;
    if (c.docked && f.layout.column_width > 0) {
      // The column: fixed, the whole height; collapsing still works (the title bar stays).
      ImGui::SetNextWindowPos(ImVec2(static_cast<float>(f.layout.column_x) / sx, 0.0f), ImGuiCond_Always);
      const ImVec2 size(static_cast<float>(f.layout.column_width) / sx, static_cast<float>(f.framebuffer.height) / sy);
      ImGui::SetNextWindowSize(size, ImGuiCond_Always);
      ImGui::SetNextWindowBgAlpha(1.0f);
      flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize;
      was_docked_ = true;
    } else {
      // Back over the image at its corner after the column; where the user drags it otherwise.
      ImGui::SetNextWindowPos(ImVec2(8.0f * scale_, 8.0f * scale_), was_docked_ ? ImGuiCond_Always : ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowBgAlpha(0.8f);
      flags = ImGuiWindowFlags_AlwaysAutoResize;
      was_docked_ = false;
    }
    // Collapsed (the title bar's arrow), Begin returns false and only the title bar is drawn;
    // ImGui keeps the state from frame to frame, docked or not.
    if (ImGui::Begin("icvk view", &c.visible, flags)) {
      int method = c.method == RenderMethod::IrradianceCache ? 1 : 0;
      changed |= ImGui::RadioButton("pt", &method, 0);
      ImGui::SameLine();
      changed |= ImGui::RadioButton("ic", &method, 1);
      c.method = method == 1 ? RenderMethod::IrradianceCache : RenderMethod::PathTrace;
      changed |= ImGui::SliderInt("bounces", &c.max_depth, 1, 16);
      if (c.method == RenderMethod::IrradianceCache) {
        int metric = static_cast<int>(c.metric);
        changed |= ImGui::Combo("metric", &metric, "ward\0tl\0hessian\0");
        c.metric = static_cast<IcMetric>(metric);
        // Applied on release: every value while dragging would restart the build.
        if (c.metric == IcMetric::Hessian)
          ImGui::SliderFloat("eps", &c.error, 1e-6f, 1e-2f, "%.1e", ImGuiSliderFlags_Logarithmic);
        else
          ImGui::SliderFloat("accuracy", &c.accuracy, 0.05f, 1.0f, "%.2f");
        changed |= ImGui::IsItemDeactivatedAfterEdit();
        changed |= ImGui::Checkbox("gradients", &c.gradients);
        changed |= ImGui::Checkbox("neighbour clamping", &c.neighbor_clamp);
      }
      int mode = static_cast<int>(c.mode);
      ImGui::Combo("view", &mode, "final image\0indirect only\0coverage heatmap\0records\0error vs reference\0");
      c.mode = static_cast<ViewMode>(mode);
      if (c.mode == ViewMode::Records && f.snapshot && f.snapshot->levels > 0) {
        const int levels = static_cast<int>(f.snapshot->levels);
        c.overlay_level = std::clamp(c.overlay_level, 0, levels);
        ImGui::SliderInt("level", &c.overlay_level, 0, levels, c.overlay_level == 0 ? "all levels" : "level %d");
        ImGui::TextDisabled("colour: level; kind: irradiance (the only record kind so far)");
      }
      ImGui::SliderFloat("exposure", &c.exposure, -8.0f, 8.0f, "%.1f EV");
      ImGui::Checkbox("dock beside the image (F2)", &c.docked);
      ImGui::Separator();
      ImGui::Text("%s", f.device.c_str());
      ImGui::Text("frame %.1f ms (mean %.1f), image %ux%u", f.frame_ms, f.frame_ms_mean, f.image.width,
                  f.image.height);
      const ViewProgress& progress = f.progress;
      if (progress.budget_ms > 0.0)
        ImGui::Text("frame budget %.0f ms, last submission %.1f ms", progress.budget_ms, progress.slice_ms);
      else
        ImGui::Text("no frame budget (whole passes), last submission %.1f ms", progress.slice_ms);
      ImGui::TextWrapped("%s", f.status.c_str());
      if (progress.levels > 0) {
        const std::string label = "level " + std::to_string(progress.levels_done) + " of " +
                                  std::to_string(progress.levels) + ", " + std::to_string(progress.records) + " records";
        ImGui::ProgressBar(static_cast<float>(progress.levels_done) / static_cast<float>(progress.levels),
                           ImVec2(-1.0f, 0.0f), label.c_str());
      }
      if (progress.spp > 0) {
        const std::string label = std::to_string(progress.samples) + " of " + std::to_string(progress.spp) + " spp";
        ImGui::ProgressBar(static_cast<float>(progress.samples) / static_cast<float>(progress.spp), ImVec2(-1.0f, 0.0f),
                           label.c_str());
      }
      if (!f.note.empty()) ImGui::TextWrapped("%s", f.note.c_str());
      if (const ViewSnapshot* s = f.snapshot) {
        const RenderResult& r = s->result;
        ImGui::Text("%s, %u spp%s, %.0f ms", s->options.method == RenderMethod::IrradianceCache ? "ic" : "pt",
                    r.samples_done, s->complete ? " (done)" : "", s->job_ms);
        if (!s->stage.empty()) ImGui::Text("shown: %s", s->stage.c_str());
        if (s->options.method == RenderMethod::IrradianceCache)
          ImGui::Text("records %u (%u kept, %u new), fallback %u px", r.ic.records, r.ic.initial_records,
                      r.ic.records - r.ic.initial_records, r.ic.fallback_pixels);
        if (ImGui::BeginTable("passes", 2)) {
          for (const PassTime& p : r.passes) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(p.name.c_str());
            ImGui::TableNextColumn();
            ImGui::Text("%.1f ms", p.ms);
          }
          ImGui::EndTable();
        }
      }
      if (const PixelRecords* px = f.pixel) {
        ImGui::Separator();
        if (!px->surface) {
          ImGui::Text("pixel %u,%u: no surface point of a cache image", px->x, px->y);
        } else {
          ImGui::Text("pixel %u,%u: %zu records, sum w %.3g", px->x, px->y, px->records.size(),
                      static_cast<double>(px->weight_sum));
          ImGui::Text("E = (%.3g, %.3g, %.3g)%s", static_cast<double>(px->value.x), static_cast<double>(px->value.y),
                      static_cast<double>(px->value.z),
                      px->records.empty() ? " (none: the fallback)" : "");
          if (ImGui::BeginTable("pixel records", 4)) {
            ImGui::TableSetupColumn("record");
            ImGui::TableSetupColumn("level");
            ImGui::TableSetupColumn("weight");
            ImGui::TableSetupColumn("share");
            ImGui::TableHeadersRow();
            constexpr size_t k_rows = 12;  // the heaviest; the rest are summed above
            for (size_t k = 0; k < std::min(px->records.size(), k_rows); ++k) {
              ImGui::TableNextRow();
              ImGui::TableNextColumn();
              ImGui::Text("%u", px->records[k].index);
              ImGui::TableNextColumn();
              ImGui::Text("%u", px->levels[k]);
              ImGui::TableNextColumn();
              const double w = static_cast<double>(px->records[k].weight);
              ImGui::Text("%.3g", w);
              ImGui::TableNextColumn();
              ImGui::Text("%.0f %%", 100.0 * w / static_cast<double>(px->weight_sum));
            }
            ImGui::EndTable();
          }
        }
      }
      ImGui::TextDisabled("click: the records at a pixel");
      ImGui::TextDisabled("drag: orbit  right-drag: look  WASD/QE: fly  scroll: zoom");
      ImGui::TextDisabled("R reset  +/- exposure  1-5 view  P png  H exr  Tab panel  F2 dock");
    }
    ImGui::End();
  }
  ImGui::Render();
  drawn_ = true;
  return changed;
}

void Panel::draw(VkCommandBuffer cmd) {
  if (drawn_) ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
}

}  // namespace icvk::view
