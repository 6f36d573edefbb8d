#include <gtest/gtest.h>

#include "voxbench/render/color.hpp"

namespace voxbench::render {
namespace {

TEST(Viridis, EndsAreTheFirstAndLastControlPoints) {
  EXPECT_EQ(viridis(0.0), kViridisPoints.front());
  EXPECT_EQ(viridis(1.0), kViridisPoints.back());
}

TEST(Viridis, ClampsOutOfRangeAndNaN) {
  EXPECT_EQ(viridis(-3.0), kViridisPoints.front());
  EXPECT_EQ(viridis(7.0), kViridisPoints.back());
  EXPECT_EQ(viridis(std::numeric_limits<double>::quiet_NaN()), kViridisPoints.front());
}

TEST(Viridis, InterpolatesBetweenControlPoints) {
  const Color mid = viridis(1.0 / 16.0);  // halfway between points 0 and 1
  EXPECT_NEAR(mid.g, (kViridisPoints[0].g + kViridisPoints[1].g) / 2, 1e-6);
}

TEST(Viridis, LightnessGrowsMonotonically) {
  double last = -1.0;
  for (int i = 0; i <= 64; ++i) {
    const Color c = viridis(i / 64.0);
    const double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(luma, last) << "at t=" << i / 64.0;
    last = luma;
  }
}

TEST(OkabeIto, CyclesThroughEightDistinctColours) {
  for (std::size_t i = 0; i < 8; ++i) {
    for (std::size_t j = i + 1; j < 8; ++j) EXPECT_NE(okabeIto(i), okabeIto(j));
  }
  EXPECT_EQ(okabeIto(0), okabeIto(8));
}

}  // namespace
}  // namespace voxbench::render
