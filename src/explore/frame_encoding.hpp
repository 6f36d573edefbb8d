#pragma once
// Internal: how the frame loop encodes frames for a browser tab. Moving frames are JPEG
// (libturbojpeg), the settled frame is PNG (stb); either goes out behind its header.
//
// Index:
//   JpegEncoder - one libturbojpeg compressor (GL thread only: not thread-safe).
//   encodePng   - the settled frame, lossless.
//   packFrame   - a binary frame message: header length, header JSON, encoded picture.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "voxbench/core/error.hpp"
#include "voxbench/render/image.hpp"

namespace voxbench::explore::detail {

class JpegEncoder {
 public:
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  /// Appends the JPEG of `img` (RGBA) at `quality` (1-100) to `out`.
  core::Status encode(const render::Image& img, int quality, std::string& out);

 private:
  void* handle_;  // a tjhandle
};

/// Appends the PNG of `img` to `out` (the settled frame: lossless, so it is the rendered picture).
core::Status encodePng(const render::Image& img, std::string& out);

/// The binary message of one frame: the header's length (4 bytes, little-endian), the header's
/// JSON, then `encoded` (the JPEG or PNG).
[[nodiscard]] std::shared_ptr<const std::string> packFrame(const nlohmann::json& header,
                                                           const std::string& encoded);

}  // namespace voxbench::explore::detail
