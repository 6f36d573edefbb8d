// ImGui overlay panels with a null platform backend (like ImGui's example_null).
#include "voxbench/ui/overlay.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace voxbench::ui {
namespace {

ImU32 toImColor(const render::Color& c) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a));
}

// Window position and pivot for a corner, inset by `pad` pixels.
void placeAt(Corner corner, float w, float h, float pad) {
  const bool right = corner == Corner::kTopRight || corner == Corner::kBottomRight;
  const bool bottom = corner == Corner::kBottomLeft || corner == Corner::kBottomRight;
  ImGui::SetNextWindowPos(ImVec2(right ? w - pad : pad, bottom ? h - pad : pad), ImGuiCond_Always,
                          ImVec2(right ? 1.0f : 0.0f, bottom ? 1.0f : 0.0f));
}

constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
    ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs;

}  // namespace

Overlay::Overlay(render::Renderer& renderer, OverlayOptions options)
    : renderer_(renderer), options_(std::move(options)) {}

Overlay::~Overlay() {
  if (context_) ImGui::DestroyContext(context_);
}

core::Result<std::unique_ptr<Overlay>> Overlay::create(render::Renderer& renderer,
                                                       const OverlayOptions& options) {
  if (!std::filesystem::exists(options.fontPath)) {
    return core::Error{"font " + options.fontPath + " not found (install fonts-dejavu-core)"};
  }
  auto overlay = std::unique_ptr<Overlay>(new Overlay(renderer, options));
  overlay->context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(overlay->context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
  ImGui::StyleColorsLight();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 4.0f;
  style.WindowBorderSize = 1.0f;
  style.Colors[ImGuiCol_WindowBg] = ImVec4(1.0f, 1.0f, 1.0f, 0.88f);
  style.Colors[ImGuiCol_Border] = ImVec4(0.0f, 0.0f, 0.0f, 0.25f);
  style.Colors[ImGuiCol_Text] = ImVec4(0.08f, 0.08f, 0.08f, 1.0f);
  return overlay;
}

core::Status Overlay::buildFont(float size) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFontConfig config;
  config.OversampleH = 2;
  config.OversampleV = 2;
  config.PixelSnapH = false;
  if (!io.Fonts->AddFontFromFileTTF(options_.fontPath.c_str(), size, &config)) {
    return core::Error{"cannot load font " + options_.fontPath};
  }
  if (!io.Fonts->Build()) return core::Error{"cannot build the font atlas of " + options_.fontPath};
  if (auto st = renderer_.setFontAtlas(*io.Fonts); !st) return st;
  fontSize_ = size;
  return {};
}

core::Status Overlay::draw(int width, int height, const std::function<void(Overlay&)>& build) {
  ImGui::SetCurrentContext(context_);
  const float size = options_.fontSizePx > 0
                         ? options_.fontSizePx
                         : std::clamp(std::round(static_cast<float>(height) / 38.0f), 13.0f, 96.0f);
  if (size != fontSize_) {
    if (auto st = buildFont(size); !st) return st;
  }
  for (int pass = 0; pass < 2; ++pass) {
    newFrame(width, height);
    build(*this);
    if (pass == 0) {
      ImGui::EndFrame();
    } else {
      ImGui::Render();
      renderer_.drawImGui(*ImGui::GetDrawData());
    }
  }
  return {};
}

void Overlay::newFrame(int width, int height) {
  const float size = fontSize_;
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 60.0f;
  ImGuiStyle& style = ImGui::GetStyle();
  const float s = size / 13.0f;
  style.WindowPadding = ImVec2(8 * s, 6 * s);
  style.ItemSpacing = ImVec2(8 * s, 3 * s);
  style.CellPadding = ImVec2(6 * s, 2 * s);
  width_ = width;
  height_ = height;
  panelCount_ = 0;
  if (inputHook_) inputHook_();
  ImGui::NewFrame();
}

void Overlay::title(std::string_view text) {
  const std::string label(text);
  ImGui::PushFont(ImGui::GetFont());
  const ImVec2 sz = ImGui::CalcTextSize(label.c_str());
  ImDrawList& dl = drawList();
  const ImVec2 pos((static_cast<float>(width_) - sz.x) / 2, fontSize_ * 0.5f);
  const float pad = fontSize_ * 0.3f;
  dl.AddRectFilled(ImVec2(pos.x - pad * 2, pos.y - pad), ImVec2(pos.x + sz.x + pad * 2, pos.y + sz.y + pad),
                   IM_COL32(255, 255, 255, 210), pad);
  dl.AddText(pos, IM_COL32(20, 20, 20, 255), label.c_str());
  ImGui::PopFont();
}

void Overlay::legend(const std::vector<LegendEntry>& entries, Corner corner) {
  if (entries.empty()) return;
  const float pad = fontSize_ * 0.6f;
  placeAt(corner, static_cast<float>(width_), static_cast<float>(height_),
          pad + (corner <= Corner::kTopRight ? fontSize_ * 1.8f : 0));
  ImGui::Begin(("##legend" + std::to_string(panelCount_++)).c_str(), nullptr, kPanelFlags);
  const float swatch = fontSize_ * 1.8f;
  for (const auto& e : entries) {
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float mid = p.y + ImGui::GetTextLineHeight() * 0.5f;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float thick = std::max(2.0f, fontSize_ * 0.28f);
    if (e.box) {
      const float half = ImGui::GetTextLineHeight() * 0.32f;
      const ImVec2 c(p.x + swatch * 0.5f, mid);
      dl->AddRectFilled(ImVec2(c.x - half, c.y - half), ImVec2(c.x + half, c.y + half), toImColor(e.color));
      dl->AddRect(ImVec2(c.x - half, c.y - half), ImVec2(c.x + half, c.y + half), IM_COL32(20, 20, 20, 255),
                  0.0f, 0, std::max(1.0f, fontSize_ / 16.0f));
    } else {
      dl->AddLine(ImVec2(p.x, mid), ImVec2(p.x + swatch, mid), IM_COL32(255, 255, 255, 255), thick + 2.0f);
      dl->AddLine(ImVec2(p.x, mid), ImVec2(p.x + swatch, mid), toImColor(e.color), thick);
    }
    ImGui::Dummy(ImVec2(swatch, ImGui::GetTextLineHeight()));
    ImGui::SameLine();
    ImGui::TextUnformatted(e.label.c_str());
  }
  ImGui::End();
}

void Overlay::metrics(const MetricsTable& table, Corner corner) {
  if (table.columns.empty()) return;
  const float pad = fontSize_ * 0.6f;
  placeAt(corner, static_cast<float>(width_), static_cast<float>(height_), pad);
  ImGui::Begin(("##metrics" + std::to_string(panelCount_++)).c_str(), nullptr, kPanelFlags);
  const auto cols = static_cast<int>(table.columns.size());
  if (ImGui::BeginTable("##table", cols, ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& c : table.columns) ImGui::TableSetupColumn(c.c_str());
    ImGui::TableHeadersRow();
    for (const auto& row : table.rows) {
      ImGui::TableNextRow();
      for (int i = 0; i < cols; ++i) {
        ImGui::TableSetColumnIndex(i);
        if (static_cast<std::size_t>(i) < row.size())
          ImGui::TextUnformatted(row[static_cast<std::size_t>(i)].c_str());
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

ImDrawList& Overlay::drawList() {
  return *ImGui::GetForegroundDrawList();
}

}  // namespace voxbench::ui
