#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "voxbench/render/camera.hpp"

namespace voxbench::render {
namespace {

glm::vec3 project(const Camera& cam, double aspect, glm::dvec3 p) {
  const glm::vec4 q = cam.projectionMatrix(aspect) * cam.viewMatrix() * glm::vec4(glm::vec3(p), 1.0f);
  return glm::vec3(q) / q.w;
}

TEST(OrbitCamera, YawZeroPutsTheEyeOnPlusX) {
  OrbitView v;
  v.target = {1, 2, 3};
  v.yawDeg = 0;
  v.pitchDeg = 0;
  v.distance = 5;
  const Camera c = orbitCamera(v, 1.0);
  EXPECT_NEAR(c.eye.x, 6.0, 1e-9);
  EXPECT_NEAR(c.eye.y, 2.0, 1e-9);
  EXPECT_NEAR(c.eye.z, 3.0, 1e-9);
}

TEST(OrbitCamera, PositivePitchLooksDown) {
  OrbitView v;
  v.pitchDeg = 30;
  v.distance = 10;
  const Camera c = orbitCamera(v, 1.0);
  EXPECT_NEAR(c.eye.z, 5.0, 1e-9);
}

TEST(OrbitCamera, TargetProjectsToTheImageCentre) {
  OrbitView v;
  v.target = {3, -2, 1};
  const Camera c = orbitCamera(v, 2.0);
  const glm::vec3 p = project(c, 1.5, {3, -2, 1});
  EXPECT_NEAR(p.x, 0.0, 1e-5);
  EXPECT_NEAR(p.y, 0.0, 1e-5);
}

TEST(FitOrbit, KeepsEveryCornerInsideTheFrustumAndOneOnItsEdge) {
  const core::Aabb box{{-5, -2, 0}, {5, 2, 3}};
  for (double yaw : {-60.0, 0.0, 45.0, 135.0}) {
    const OrbitView v = fitOrbit(box, 16.0 / 9.0, yaw, 30.0, 40.0, 1.0);
    Camera c = orbitCamera(v, 10.0);
    double extreme = 0.0;
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 p{(i & 1) ? 5.0 : -5.0, (i & 2) ? 2.0 : -2.0, (i & 4) ? 3.0 : 0.0};
      const glm::vec3 q = project(c, 16.0 / 9.0, p);
      EXPECT_LE(std::abs(q.x), 1.0 + 1e-4);
      EXPECT_LE(std::abs(q.y), 1.0 + 1e-4);
      extreme = std::max({extreme, static_cast<double>(std::abs(q.x)), static_cast<double>(std::abs(q.y))});
    }
    EXPECT_NEAR(extreme, 1.0, 1e-3) << "yaw " << yaw;
  }
}

TEST(TopDownCamera, PutsPlusXRightAndPlusYUp) {
  const core::Aabb box{{0, 0, 0}, {10, 10, 2}};
  const Camera c = topDownCamera(box, 1.0);
  const glm::vec3 right = project(c, 1.0, {9, 5, 1});
  const glm::vec3 up = project(c, 1.0, {5, 9, 1});
  EXPECT_GT(right.x, 0.5);
  EXPECT_NEAR(right.y, 0.0, 1e-5);
  EXPECT_GT(up.y, 0.5);
}

TEST(CheckCamera, RejectsACameraLookingAway) {
  const core::Aabb box{{-1, -1, -1}, {1, 1, 1}};
  Camera c;
  c.eye = {10, 0, 0};
  c.target = {20, 0, 0};
  auto st = checkCamera(c, box, 1.0);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("looks at nothing"), std::string::npos);
  c.target = {0, 0, 0};
  EXPECT_TRUE(checkCamera(c, box, 1.0));
}

TEST(CheckCamera, RejectsDegenerateCameras) {
  Camera c;
  c.eye = c.target = {1, 1, 1};
  EXPECT_FALSE(checkCamera(c, {{0, 0, 0}, {1, 1, 1}}, 1.0));
  c.eye = {0, 0, 10};
  c.target = {0, 0, 0};
  c.up = {0, 0, 1};
  EXPECT_FALSE(checkCamera(c, {{0, 0, 0}, {1, 1, 1}}, 1.0));
}

TEST(BoundsOfPoints, GrowsByThePad) {
  const std::vector<core::Vec3> pts{{1, 2, 3}, {-1, 0, 5}};
  const core::Aabb b = boundsOfPoints(pts, 0.5);
  EXPECT_EQ(b.min, (core::Vec3{-1.5, -0.5, 2.5}));
  EXPECT_EQ(b.max, (core::Vec3{1.5, 2.5, 5.5}));
}

}  // namespace
}  // namespace voxbench::render
