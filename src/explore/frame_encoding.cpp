// Frame encoding: moving frames as JPEG (libturbojpeg), the settled frame as PNG (stb).
#include "frame_encoding.hpp"

#include <stb_image_write.h>
#include <turbojpeg.h>

#include <cstddef>
#include <cstdint>

namespace voxbench::explore::detail {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {}

JpegEncoder::~JpegEncoder() {
  if (handle_) tjDestroy(handle_);
}

core::Status JpegEncoder::encode(const render::Image& img, int quality, std::string& out) {
  if (!handle_) return core::Error{"libturbojpeg could not start"};
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(handle_, img.pixels.data(), img.width, 0, img.height, TJPF_RGBA, &buf, &size,
                             TJSAMP_420, quality, TJFLAG_FASTDCT);
  if (rc != 0) {
    if (buf) tjFree(buf);
    return core::Error{std::string("JPEG encoding failed: ") + tjGetErrorStr2(handle_)};
  }
  out.append(reinterpret_cast<const char*>(buf), size);
  tjFree(buf);
  return {};
}

core::Status encodePng(const render::Image& img, std::string& out) {
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
  };
  // No row filter: the heuristic tries all five on every row, which doubles the time and,
  // on flat-shaded frames, gives larger files (render::writePng makes the same choice).
  stbi_write_png_compression_level = 1;
  stbi_write_force_png_filter = 0;
  if (!stbi_write_png_to_func(append, &out, img.width, img.height, 4, img.pixels.data(), img.width * 4)) {
    return core::Error{"PNG encoding failed"};
  }
  return {};
}

std::shared_ptr<const std::string> packFrame(const nlohmann::json& header, const std::string& encoded) {
  const std::string h = header.dump();
  auto out = std::make_shared<std::string>();
  out->reserve(4 + h.size() + encoded.size());
  const auto n = static_cast<std::uint32_t>(h.size());
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  out->append(h);
  out->append(encoded);
  return out;
}

}  // namespace voxbench::explore::detail
