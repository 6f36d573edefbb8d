// A tab's input steps fed to ImGui, one per ImGui frame.
#include "frame_input.hpp"

#include <imgui.h>

#include <cctype>
#include <map>

namespace voxbench::explore::detail {
namespace {

// Our own key indices for io.KeyMap.
const std::map<std::string, ImGuiKey_> kKeys = {{"Tab", ImGuiKey_Tab},
                                                {"ArrowLeft", ImGuiKey_LeftArrow},
                                                {"ArrowRight", ImGuiKey_RightArrow},
                                                {"ArrowUp", ImGuiKey_UpArrow},
                                                {"ArrowDown", ImGuiKey_DownArrow},
                                                {"PageUp", ImGuiKey_PageUp},
                                                {"PageDown", ImGuiKey_PageDown},
                                                {"Home", ImGuiKey_Home},
                                                {"End", ImGuiKey_End},
                                                {"Delete", ImGuiKey_Delete},
                                                {"Backspace", ImGuiKey_Backspace},
                                                {"Enter", ImGuiKey_Enter},
                                                {"Escape", ImGuiKey_Escape},
                                                {"a", ImGuiKey_A},
                                                {"c", ImGuiKey_C},
                                                {"v", ImGuiKey_V},
                                                {"x", ImGuiKey_X},
                                                {"z", ImGuiKey_Z}};

}  // namespace

int imguiKey(const std::string& key) {
  auto k = kKeys.find(key.size() == 1 ? std::string(1, static_cast<char>(std::tolower(key[0]))) : key);
  return k == kKeys.end() ? -1 : k->second;
}

void feedImGui(std::deque<InputStep>& steps, InputStep& current) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.KeyMap[ImGuiKey_Tab] != ImGuiKey_Tab) {
    for (int k = 0; k < ImGuiKey_COUNT; ++k) io.KeyMap[k] = k;
  }
  if (!steps.empty()) {
    current = steps.front();
    steps.pop_front();
  } else {
    current.wheel = 0.0f;
    current.text.clear();
    current.key = -1;
  }
  io.MousePos = ImVec2(current.x, current.y);
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = current.buttons[b];
  io.MouseWheel = current.wheel;
  io.KeyShift = current.shift;
  io.KeyCtrl = current.ctrl;
  io.KeyAlt = current.alt;
  if (current.key >= 0) io.KeysDown[current.key] = current.keyDown;
  if (!current.text.empty()) io.AddInputCharactersUTF8(current.text.c_str());
  // A key's press is seen by this frame; later frames keep it down until its release.
  current.text.clear();
  current.wheel = 0.0f;
}

}  // namespace voxbench::explore::detail
