#pragma once
// voxbench::render images: RGBA8 pixels, PNG files and golden-image comparison.
//
// Index:
//   Image           - width x height RGBA8, top row first, straight alpha.
//   writePng()      - writes through a temp file + rename: never leaves a half-written PNG.
//   readPng()       - reads any PNG as RGBA8.
//   CompareOptions  - per-channel tolerance and the thresholds a comparison must stay within.
//   CompareResult   - share of differing pixels, largest and mean difference, a diff image.
//   compareImages() - compares an image with a reference (e.g. a golden file).
//
// All functions are thread-safe (they touch no shared state).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"

namespace voxbench::render {

/// RGBA8 pixels, row-major with the top row first; alpha is straight (not premultiplied).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 4

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 4, 0) {}
  [[nodiscard]] bool empty() const noexcept { return width <= 0 || height <= 0; }
  /// Pointer to the 4 bytes of pixel (x, y); asserts bounds.
  [[nodiscard]] std::uint8_t* at(int x, int y);
  [[nodiscard]] const std::uint8_t* at(int x, int y) const;
};

/// Writes `image` as PNG to `path` via "<path>.tmp-<pid>" and a rename. Errors name the path
/// (missing directory, permission denied, disk full) and remove the temp file.
[[nodiscard]] core::Status writePng(const Image& image, const std::filesystem::path& path);

/// Reads a PNG (any channel count) as RGBA8. Errors name the path.
[[nodiscard]] core::Result<Image> readPng(const std::filesystem::path& path);

/// Comparison thresholds. A pixel "differs" when any channel differs by more than
/// `channelTolerance` (0-255). The comparison passes when at most `maxDifferingFraction` of
/// pixels differ and the mean absolute channel difference is at most `maxMeanDifference`.
struct CompareOptions {
  int channelTolerance = 40;
  double maxDifferingFraction = 0.004;
  double maxMeanDifference = 1.0;
};

/// The outcome of compareImages().
struct CompareResult {
  bool sizeMatches = true;
  std::size_t differingPixels = 0;
  double differingFraction = 0.0;  // differingPixels / pixel count
  int maxDifference = 0;           // largest channel difference, 0-255
  double meanDifference = 0.0;     // mean absolute channel difference over all channels
  bool passed = false;
  Image diff;  // differing pixels in red over a faded copy of `expected`

  /// One line: "12 of 76800 pixels (0.016%) differ by > 40, max 255, mean 0.03: FAILED".
  [[nodiscard]] std::string summary(const CompareOptions& options) const;
};

/// Compares `actual` with `expected` under `options`; different sizes never pass.
[[nodiscard]] CompareResult compareImages(const Image& actual, const Image& expected,
                                          const CompareOptions& options = {});

}  // namespace voxbench::render
