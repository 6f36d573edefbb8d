#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "voxbench/render/image.hpp"

namespace voxbench::render {
namespace {

Image gradient(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / w), p[1] = static_cast<std::uint8_t>(y * 255 / h),
      p[2] = 128, p[3] = 255;
    }
  return img;
}

TEST(CompareImages, IdenticalImagesPass) {
  const Image a = gradient(64, 48);
  const CompareResult r = compareImages(a, a);
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.differingPixels, 0u);
  EXPECT_EQ(r.maxDifference, 0);
}

TEST(CompareImages, SmallDifferencesWithinToleranceStillPass) {
  const Image a = gradient(64, 48);
  Image b = a;
  for (std::size_t i = 0; i < b.pixels.size(); i += 4)
    b.pixels[i] = static_cast<std::uint8_t>(std::min(255, b.pixels[i] + 3));
  const CompareResult r = compareImages(b, a);
  EXPECT_TRUE(r.passed) << r.summary({});
  EXPECT_EQ(r.maxDifference, 3);
}

TEST(CompareImages, ABlockOfWrongPixelsFailsAndIsMarkedInTheDiff) {
  const Image a = gradient(100, 100);
  Image b = a;
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) b.at(x, y)[2] = 0;
  const CompareResult r = compareImages(b, a);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.differingPixels, 100u);
  EXPECT_NEAR(r.differingFraction, 0.01, 1e-12);
  EXPECT_EQ(r.maxDifference, 128);
  EXPECT_EQ(r.diff.at(15, 15)[0], 255);
  EXPECT_EQ(r.diff.at(15, 15)[1], 0);
  EXPECT_NE(r.summary({}).find("FAILED"), std::string::npos);
}

TEST(CompareImages, DifferentSizesNeverPass) {
  EXPECT_FALSE(compareImages(gradient(10, 10), gradient(10, 11)).passed);
}

TEST(Png, RoundTripsExactly) {
  const auto path =
      std::filesystem::temp_directory_path() / ("voxbench-png-" + std::to_string(::getpid()) + ".png");
  const Image a = gradient(33, 17);
  ASSERT_TRUE(writePng(a, path));
  auto b = readPng(path);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->pixels, a.pixels);
  std::filesystem::remove(path);
}

TEST(Png, AnUnwritableDirectoryIsAnErrorAndLeavesNoFile) {
  const std::filesystem::path path = "/nonexistent-dir/out.png";
  auto st = writePng(gradient(4, 4), path);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("/nonexistent-dir/out.png"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Png, ReadingAMissingFileNamesIt) {
  auto r = readPng("/nonexistent-dir/in.png");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("in.png"), std::string::npos);
}

}  // namespace
}  // namespace voxbench::render
