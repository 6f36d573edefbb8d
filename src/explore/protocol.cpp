// Decoding of the tab's JSON messages: every field checked for type and range.
#include "voxbench/explore/protocol.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace voxbench::explore {
namespace {

using json = nlohmann::json;

core::Result<double> number(const json& j, const char* key, double lo, double hi) {
  auto it = j.find(key);
  if (it == j.end()) return core::Error{std::string("missing \"") + key + "\""};
  if (!it->is_number()) return core::Error{std::string("\"") + key + "\" must be a number"};
  const double v = it->get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    return core::Error{std::string("\"") + key + "\" = " + it->dump() + " is out of range [" +
                       std::to_string(static_cast<long long>(lo)) + ", " +
                       std::to_string(static_cast<long long>(hi)) + "]"};
  }
  return v;
}

core::Result<bool> flag(const json& j, const char* key, bool fallback) {
  auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_boolean()) return core::Error{std::string("\"") + key + "\" must be true or false"};
  return it->get<bool>();
}

core::Result<std::string> text(const json& j, const char* key, std::size_t maxBytes) {
  auto it = j.find(key);
  if (it == j.end()) return core::Error{std::string("missing \"") + key + "\""};
  if (!it->is_string()) return core::Error{std::string("\"") + key + "\" must be a string"};
  std::string s = it->get<std::string>();
  if (s.size() > maxBytes) {
    return core::Error{std::string("\"") + key + "\" is longer than " + std::to_string(maxBytes) + " bytes"};
  }
  return s;
}

constexpr double kMaxCoord = 100000.0;

core::Status readPointer(const json& j, ClientEvent& e) {
  auto x = number(j, "x", -kMaxCoord, kMaxCoord);
  if (!x) return x.error();
  auto y = number(j, "y", -kMaxCoord, kMaxCoord);
  if (!y) return y.error();
  e.x = *x;
  e.y = *y;
  for (auto [name, out] : {std::pair{"shift", &e.shift}, {"ctrl", &e.ctrl}, {"alt", &e.alt}}) {
    auto f = flag(j, name, false);
    if (!f) return f.error();
    *out = *f;
  }
  return {};
}

core::Status decode(const json& j, ClientEvent& e) {
  if (!j.is_object()) return core::Error{"a message must be a JSON object"};
  auto t = text(j, "t", 16);
  if (!t) return t.error();
  auto seq = number(j, "seq", 0, 9e15);
  if (!seq) return seq.error();
  e.seq = static_cast<long long>(*seq);
  const std::string& kind = *t;
  using K = ClientEvent::Kind;
  if (kind == "size") {
    e.kind = K::kSize;
    auto w = number(j, "w", 16, kMaxFrameSide);
    if (!w) return w.error();
    auto h = number(j, "h", 16, kMaxFrameSide);
    if (!h) return h.error();
    e.width = static_cast<int>(*w);
    e.height = static_cast<int>(*h);
    return {};
  }
  if (kind == "down" || kind == "up") {
    e.kind = kind == "down" ? K::kDown : K::kUp;
    if (auto st = readPointer(j, e); !st) return st;
    auto b = number(j, "b", 0, 2);
    if (!b) return b.error();
    e.button = static_cast<int>(*b);
    return {};
  }
  if (kind == "move" || kind == "dbl") {
    e.kind = kind == "move" ? K::kMove : K::kDoubleClick;
    return readPointer(j, e);
  }
  if (kind == "wheel") {
    e.kind = K::kWheel;
    if (auto st = readPointer(j, e); !st) return st;
    auto dy = number(j, "dy", -10000, 10000);
    if (!dy) return dy.error();
    e.wheelY = *dy;
    return {};
  }
  if (kind == "key") {
    e.kind = K::kKey;
    auto key = text(j, "key", 32);
    if (!key) return key.error();
    e.key = *key;
    auto down = flag(j, "down", true);
    if (!down) return down.error();
    e.down = *down;
    for (auto [name, out] : {std::pair{"shift", &e.shift}, {"ctrl", &e.ctrl}, {"alt", &e.alt}}) {
      auto f = flag(j, name, false);
      if (!f) return f.error();
      *out = *f;
    }
    return {};
  }
  if (kind == "text") {
    e.kind = K::kText;
    auto s = text(j, "text", 16);
    if (!s) return s.error();
    e.key = *s;
    return {};
  }
  if (kind == "set") {
    e.kind = K::kSet;
    auto path = text(j, "path", 200);
    if (!path) return path.error();
    e.path = *path;
    auto it = j.find("value");
    if (it == j.end()) return core::Error{"missing \"value\""};
    if (it->is_boolean()) {
      e.value = it->get<bool>();
    } else if (it->is_number_integer()) {
      e.value = it->get<long long>();
    } else if (it->is_number()) {
      const double v = it->get<double>();
      if (!std::isfinite(v)) return core::Error{"\"value\" must be finite"};
      e.value = v;
    } else if (it->is_string()) {
      if (it->get_ref<const std::string&>().size() > 200) return core::Error{"\"value\" is too long"};
      e.value = it->get<std::string>();
    } else {
      return core::Error{"\"value\" must be a boolean, a number or a string"};
    }
    return {};
  }
  if (kind == "play") {
    e.kind = K::kPlay;
    auto on = flag(j, "on", true);
    if (!on) return on.error();
    e.down = *on;
    return {};
  }
  if (kind == "save") {
    e.kind = K::kSave;
    return {};
  }
  return core::Error{"unknown message type \"" + kind +
                     "\" (expected size, down, up, move, wheel, dbl, key, text, set, play or save)"};
}

}  // namespace

core::Result<ClientEvent> parseClientMessage(std::string_view message) {
  if (message.size() > kMaxMessageBytes) {
    return core::Error{"message of " + std::to_string(message.size()) + " bytes is over the limit of " +
                       std::to_string(kMaxMessageBytes)};
  }
  json j = json::parse(message, nullptr, false);
  if (j.is_discarded()) return core::Error{"not JSON"};
  ClientEvent e;
  if (auto st = decode(j, e); !st) return st.error();
  return e;
}

}  // namespace voxbench::explore
