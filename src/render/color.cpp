// Viridis interpolation and the Okabe-Ito palette.
#include <algorithm>
#include <cmath>

#include "voxbench/render/color.hpp"

namespace voxbench::render {

Color viridis(double t) noexcept {
  if (!(t >= 0.0)) t = 0.0;  // also maps NaN to 0
  t = std::min(t, 1.0);
  const double x = t * static_cast<double>(kViridisPoints.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), kViridisPoints.size() - 2);
  const float f = static_cast<float>(x - static_cast<double>(i));
  const Color& a = kViridisPoints[i];
  const Color& b = kViridisPoints[i + 1];
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 1.0f};
}

Color okabeIto(std::size_t index) noexcept {
  static constexpr std::array<Color, 8> kPalette = {rgb(0, 114, 178),  rgb(230, 159, 0), rgb(204, 121, 167),
                                                    rgb(86, 180, 233), rgb(213, 94, 0),  rgb(240, 228, 66),
                                                    rgb(0, 158, 115),  rgb(0, 0, 0)};
  return kPalette[index % kPalette.size()];
}

}  // namespace voxbench::render
