// Fuzzes the explorer's WebSocket message decoder (explore::parseClientMessage): every text message
// a browser tab sends goes through it. A decoded event must be within the bounds the frame loop
// relies on; anything else must be an error with a message, never a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "voxbench/explore/protocol.hpp"

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using voxbench::explore::ClientEvent;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto e = voxbench::explore::parseClientMessage(text);
  if (!e) {
    require(!e.error().message.empty());
    return 0;
  }
  require(size <= voxbench::explore::kMaxMessageBytes);
  require(e->seq >= 0);
  require(std::isfinite(e->x) && std::isfinite(e->y) && std::abs(e->x) <= 1e5 && std::abs(e->y) <= 1e5);
  require(std::isfinite(e->wheelY) && std::abs(e->wheelY) <= 1e4);
  require(e->button >= 0 && e->button <= 2);
  if (e->kind == ClientEvent::Kind::kSize) {
    require(e->width >= 16 && e->width <= voxbench::explore::kMaxFrameSide);
    require(e->height >= 16 && e->height <= voxbench::explore::kMaxFrameSide);
  }
  if (e->kind == ClientEvent::Kind::kText) require(e->key.size() <= 16);
  if (e->kind == ClientEvent::Kind::kKey) require(e->key.size() <= 32);
  if (e->kind == ClientEvent::Kind::kSet) {
    require(e->path.size() <= 200);
    if (const double* v = std::get_if<double>(&e->value)) require(std::isfinite(*v));
    if (const auto* s = std::get_if<std::string>(&e->value)) require(s->size() <= 200);
  }
  return 0;
}
