// PNG I/O with stb_image(_write), atomic writes, and image comparison.
#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>

#include "voxbench/render/image.hpp"

namespace voxbench::render {

std::uint8_t* Image::at(int x, int y) {
  assert(x >= 0 && y >= 0 && x < width && y < height);
  return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 4;
}
const std::uint8_t* Image::at(int x, int y) const {
  assert(x >= 0 && y >= 0 && x < width && y < height);
  return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 4;
}

namespace {

struct WriteState {
  std::FILE* file = nullptr;
  bool failed = false;
};

void writeChunk(void* context, void* data, int size) {
  auto* state = static_cast<WriteState*>(context);
  if (state->failed) return;
  if (std::fwrite(data, 1, static_cast<std::size_t>(size), state->file) != static_cast<std::size_t>(size)) {
    state->failed = true;
  }
}

}  // namespace

// stb's defaults (zlib level 8, every row filter tried) cost ~310 ms for a 1920x1080 render;
// no filter at level 5 takes ~140 ms and gives smaller files for flat-shaded renders on a
// plain background. stb keeps these as globals: set them once.
namespace {
void configurePngEncoder() {
  static std::once_flag once;
  std::call_once(once, [] {
    stbi_write_png_compression_level = 5;
    stbi_write_force_png_filter = 0;
  });
}
}  // namespace

core::Status writePng(const Image& image, const std::filesystem::path& path) {
  configurePngEncoder();
  if (image.empty() || image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    return core::Error{"cannot write " + path.string() + ": the image is empty or malformed"};
  }
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  WriteState state;
  errno = 0;
  state.file = std::fopen(tmp.c_str(), "wb");
  if (!state.file) {
    return core::Error{"cannot write " + path.string() + ": " + std::strerror(errno)};
  }
  const int ok = stbi_write_png_to_func(&writeChunk, &state, image.width, image.height, 4,
                                        image.pixels.data(), image.width * 4);
  const bool closed = std::fclose(state.file) == 0;
  if (!ok || state.failed || !closed) {
    const std::string why = errno ? std::strerror(errno) : "PNG encoding failed";
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return core::Error{"cannot write " + path.string() + ": " + why};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return core::Error{"cannot write " + path.string() + ": " + ec.message()};
  }
  return {};
}

core::Result<Image> readPng(const std::filesystem::path& path) {
  int w = 0, h = 0, n = 0;
  std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load(path.c_str(), &w, &h, &n, 4), &stbi_image_free);
  if (!data) {
    const char* why = stbi_failure_reason();
    return core::Error{"cannot read PNG " + path.string() + ": " +
                       (std::filesystem::exists(path) ? (why ? why : "decode failed") : "no such file")};
  }
  Image img(w, h);
  std::memcpy(img.pixels.data(), data.get(), img.pixels.size());
  return img;
}

std::string CompareResult::summary(const CompareOptions& options) const {
  if (!sizeMatches) return "image sizes differ: FAILED";
  char buf[256];
  std::snprintf(
      buf, sizeof buf, "%zu pixels (%.3f%%) differ by > %d, max %d, mean %.3f (limits %.3f%%, %.3f): %s",
      differingPixels, differingFraction * 100.0, options.channelTolerance, maxDifference, meanDifference,
      options.maxDifferingFraction * 100.0, options.maxMeanDifference, passed ? "passed" : "FAILED");
  return buf;
}

CompareResult compareImages(const Image& actual, const Image& expected, const CompareOptions& options) {
  CompareResult r;
  if (actual.width != expected.width || actual.height != expected.height || actual.empty()) {
    r.sizeMatches = false;
    r.passed = false;
    return r;
  }
  r.diff = Image(expected.width, expected.height);
  const std::size_t count = static_cast<std::size_t>(actual.width) * actual.height;
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* a = actual.pixels.data() + i * 4;
    const std::uint8_t* e = expected.pixels.data() + i * 4;
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int(a[c]) - int(e[c]));
      worst = std::max(worst, d);
      sum += d;
    }
    r.maxDifference = std::max(r.maxDifference, worst);
    std::uint8_t* out = r.diff.pixels.data() + i * 4;
    if (worst > options.channelTolerance) {
      ++r.differingPixels;
      out[0] = 255, out[1] = 0, out[2] = 0, out[3] = 255;
    } else {
      const int grey = (e[0] + e[1] + e[2]) / 3;
      const auto faded = static_cast<std::uint8_t>(191 + grey / 4);
      out[0] = out[1] = out[2] = faded, out[3] = 255;
    }
  }
  r.differingFraction = static_cast<double>(r.differingPixels) / static_cast<double>(count);
  r.meanDifference = sum / static_cast<double>(count * 4);
  r.passed =
      r.differingFraction <= options.maxDifferingFraction && r.meanDifference <= options.maxMeanDifference;
  return r;
}

}  // namespace voxbench::render
