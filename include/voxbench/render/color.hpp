#pragma once
// voxbench::render colours and colour maps.
//
// Index:
//   Color            - linear-in-file sRGB colour with alpha, components in [0, 1].
//   rgb()            - a Color from 8-bit sRGB components.
//   viridis()        - the perceptual viridis colour map, t in [0, 1] (clamped).
//   kViridisPoints   - the control points viridis() interpolates (also uploaded to shaders).
//   okabeIto()       - the Okabe-Ito colour-blind-safe palette, in the order used for planners.
//   kStartColor, kGoalColor - the robot box at the start (green) and goal (red).
#include <array>
#include <cstddef>
#include <cstdint>

namespace voxbench::render {

/// An sRGB colour with straight (not premultiplied) alpha; components in [0, 1].
struct Color {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
  friend bool operator==(const Color&, const Color&) = default;
};

/// A Color from 8-bit sRGB components.
[[nodiscard]] constexpr Color rgb(std::uint8_t r, std::uint8_t g, std::uint8_t b, float a = 1.0f) noexcept {
  return {r / 255.0f, g / 255.0f, b / 255.0f, a};
}

/// Nine evenly spaced samples of matplotlib's viridis (t = 0, 1/8, ..., 1).
inline constexpr std::array<Color, 9> kViridisPoints = {
    rgb(68, 1, 84),    rgb(72, 40, 120),  rgb(62, 73, 137),  rgb(49, 104, 142), rgb(38, 130, 142),
    rgb(31, 158, 137), rgb(53, 183, 121), rgb(110, 206, 88), rgb(253, 231, 37)};

/// Viridis at `t` (clamped to [0, 1]), piecewise-linear between kViridisPoints. Thread-safe.
[[nodiscard]] Color viridis(double t) noexcept;

/// Okabe-Ito colours for planners, ordered for contrast against viridis terrain:
/// blue, orange, reddish purple, sky blue, vermillion, yellow, bluish green, black (cycles).
[[nodiscard]] Color okabeIto(std::size_t index) noexcept;

/// Start box (Okabe-Ito bluish green) and goal box (vermillion).
inline constexpr Color kStartColor = rgb(0, 158, 115);
inline constexpr Color kGoalColor = rgb(213, 94, 0);

}  // namespace voxbench::render
