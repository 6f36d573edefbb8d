// The `collide` command's inputs: box sizes and pose files, with file:line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "voxbench/collision/tools/pose_file.hpp"

namespace voxbench::collision {
namespace {

std::filesystem::path writeFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(PoseFile, ReadsOnePosePerLineSkippingBlanksAndComments) {
  const auto path = writeFile("voxbench_poses_ok.csv",
                              "# x,y,z,roll,pitch,yaw\n1,2,3,0.1,0.2,0.3\n\n -1 , 0 ,0.5,0,0,3.14\n");
  auto poses = readPoseFile(path);
  ASSERT_TRUE(poses.ok()) << poses.error().describe();
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_EQ(poses.value()[0], (core::Pose{1, 2, 3, 0.1, 0.2, 0.3}));
  EXPECT_EQ(poses.value()[1].yaw, 3.14);
}

TEST(PoseFile, BadLineIsAnErrorNamingFileAndLine) {
  const auto path = writeFile("voxbench_poses_bad.csv", "1,2,3,0,0,0\n1,2,x,0,0,0\n");
  auto poses = readPoseFile(path);
  ASSERT_FALSE(poses.ok());
  EXPECT_NE(poses.error().message.find(path.string() + ":2:"), std::string::npos) << poses.error().message;
  EXPECT_NE(poses.error().message.find("'x'"), std::string::npos);
}

TEST(PoseFile, LineWithTooFewFieldsIsAnError) {
  const auto path = writeFile("voxbench_poses_short.csv", "1,2,3\n");
  auto poses = readPoseFile(path);
  ASSERT_FALSE(poses.ok());
  EXPECT_NE(poses.error().message.find(":1: expected 6"), std::string::npos) << poses.error().message;
}

TEST(PoseFile, BoxSizeNeedsThreePositiveNumbers) {
  ASSERT_TRUE(parseBoxSize("4,0.4,0.4").ok());
  EXPECT_EQ(parseBoxSize("4,0.4,0.4").value(), (core::BoxSize{4, 0.4, 0.4}));
  EXPECT_FALSE(parseBoxSize("4,0.4").ok());
  EXPECT_FALSE(parseBoxSize("4,-1,1").ok());
  EXPECT_FALSE(parseBoxSize("a,b,c").ok());
}

}  // namespace
}  // namespace voxbench::collision
