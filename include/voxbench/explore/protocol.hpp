#pragma once
// voxbench::explore protocol: the JSON text messages a browser tab sends over the WebSocket.
//
// Index:
//   ClientEvent         - one decoded message (mouse, wheel, key, text, widget set, play, save...).
//   parseClientMessage()- decodes and bounds-checks one message; errors say what was wrong.
//   kMaxMessageBytes    - the largest message accepted (bigger ones close the connection).
//
// Messages (every one has "t" and a client sequence number "seq" >= 0, echoed in the frames):
//   {"t":"size","seq":0,"w":1280,"h":720}           the canvas size in pixels
//   {"t":"down"|"up","seq":1,"x":10,"y":20,"b":0,"shift":false,"ctrl":false,"alt":false}
//                                                   b: 0 left, 1 middle, 2 right; modifiers optional
//   {"t":"move","seq":2,"x":11,"y":20}
//   {"t":"wheel","seq":3,"x":11,"y":20,"dy":-120}
//   {"t":"dbl","seq":4,"x":11,"y":20}               double-click: frame the map
//   {"t":"key","seq":5,"key":"ArrowLeft","down":true,"shift":false,"ctrl":false,"alt":false}
//   {"t":"text","seq":6,"text":"a"}
//   {"t":"set","seq":7,"path":"Replay/Time","value":0.5}   a widget, as a scene script sets it
//   {"t":"play","seq":8,"on":true}                   replay play / pause
//   {"t":"save","seq":9}                             save the scene script of the current view
// Pure and thread-safe.
#include <cstddef>
#include <string>
#include <string_view>

#include "voxbench/core/error.hpp"
#include "voxbench/ui/widgets.hpp"

namespace voxbench::explore {

inline constexpr std::size_t kMaxMessageBytes = 4096;
inline constexpr int kMaxFrameSide = 4096;

struct ClientEvent {
  enum class Kind { kSize, kDown, kUp, kMove, kWheel, kDoubleClick, kKey, kText, kSet, kPlay, kSave };
  Kind kind = Kind::kMove;
  long long seq = 0;
  double x = 0, y = 0;  // pixels, top-left origin
  int button = 0;       // 0 left, 1 middle, 2 right
  bool shift = false, ctrl = false, alt = false;
  double wheelY = 0;  // browser deltaY: positive scrolls down (zooms out)
  int width = 0, height = 0;
  std::string key;    // kKey: KeyboardEvent.key; kText: UTF-8 text (at most 16 bytes)
  bool down = false;  // kKey; kPlay: on
  std::string path;   // kSet
  ui::WidgetValue value;
};

/// Decodes one text message. Errors (the server closes the connection with them): not JSON,
/// not an object, unknown "t", a missing or mistyped field, a value out of range.
[[nodiscard]] core::Result<ClientEvent> parseClientMessage(std::string_view text);

}  // namespace voxbench::explore
