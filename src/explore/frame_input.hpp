#pragma once
// Internal: a tab's mouse and keyboard input as ImGui sees it. ImGui 1.86 reads io state, not
// events, so the frame loop queues one InputStep per ImGui frame and feeds them in order.
//
// Index:
//   InputStep - the io state of one ImGui frame.
//   imguiKey  - the io.KeysDown index of a browser key name.
//   feedImGui - the overlay's input hook: the next step into ImGui's io.
#include <cfloat>
#include <deque>
#include <string>

namespace voxbench::explore::detail {

/// One ImGui input step: the io state of one ImGui frame (a click's press and release must fall
/// in different frames).
struct InputStep {
  float x = -FLT_MAX, y = -FLT_MAX;
  bool buttons[3] = {false, false, false};  // ImGui order: left, right, middle
  float wheel = 0.0f;
  int key = -1;  // index into io.KeysDown, with keyDown
  bool keyDown = false;
  bool shift = false, ctrl = false, alt = false;
  std::string text;
};

/// The io.KeysDown index of the browser's KeyboardEvent.key `key` (a single letter in either
/// case), or -1 for a key ImGui is not told of.
[[nodiscard]] int imguiKey(const std::string& key);

/// Takes the next of `steps` as `current` (none queued: `current` stays, without its wheel turn,
/// text or key press) and sets the current ImGui context's io from it. Call at the start of
/// an ImGui frame (the overlay's input hook).
void feedImGui(std::deque<InputStep>& steps, InputStep& current);

}  // namespace voxbench::explore::detail
