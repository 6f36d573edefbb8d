#pragma once
// Internal: the GL thread shared by every tab. It owns the GL context; each tab has its own
// renderer, explorer (widgets, camera, ImGui context) and input state on it. The io thread hands
// it events (coalesced) and gets frames back through each tab's Deliver callback.
//
// Index:
//   Outgoing  - a message for a tab: a frame (binary; a newer one replaces it) or text.
//   FrameLoop - start() makes the context on a new thread; openTab / push / closeTab from any
//               thread; the thread sleeps on a condition variable while nothing is due.
#include <functional>
#include <memory>
#include <string>

#include "voxbench/explore/protocol.hpp"
#include "voxbench/explore/server.hpp"
#include "voxbench/render/image.hpp"

namespace voxbench::explore::detail {

struct Outgoing {
  bool binary = false;  // a frame; text otherwise
  std::shared_ptr<const std::string> data;
  /// A raw tab's frame: the rendered picture itself (data is then the frame's header JSON).
  std::shared_ptr<const render::Image> image;
};
/// Called on the GL thread; must not block (it posts to the io thread).
using Deliver = std::function<void(Outgoing)>;

class FrameLoop {
 public:
  [[nodiscard]] static core::Result<std::unique_ptr<FrameLoop>> start(const ServerOptions& options,
                                                                      Dataset dataset,
                                                                      const octomap::OcTree& tree);
  ~FrameLoop();  // stops the thread and frees every tab
  FrameLoop(const FrameLoop&) = delete;
  FrameLoop& operator=(const FrameLoop&) = delete;

  [[nodiscard]] std::string glDescription() const;
  /// A new tab; its first frame follows its first "size" event. A raw tab (the window) gets
  /// its frames as images, not encoded.
  [[nodiscard]] int openTab(Deliver deliver, bool raw = false);
  /// Queues an event of `tab` (mouse moves and wheel turns merge with the one before).
  void push(int tab, const ClientEvent& event);
  /// Frees the tab's state on the GL thread; its Deliver is not called again.
  void closeTab(int tab);
  void stop();

  struct State;

 private:
  explicit FrameLoop(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace voxbench::explore::detail
