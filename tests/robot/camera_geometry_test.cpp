// robot/camera_geometry: floor points and pixel scale through the B21's mounting chain, checked
// against the chain's own numbers (camera height and tilt) and against a projection round trip.

#include "robot/camera_geometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace fovea {
namespace {

RobotDescription b21() {
  RobotDescription robot;
  Diagnostics d = load_robot_description(FOVEA_SOURCE_DIR "/graphs/robots/b21.json", robot);
  EXPECT_TRUE(d.empty()) << (d.empty() ? "" : d.front().message);
  return robot;
}

TEST(CameraGeometry, NoTiltNoView) {
  const RobotDescription robot = b21();
  EXPECT_FALSE(camera_view(robot, Pose{}).has_value());
}

TEST(CameraGeometry, PrincipalRayMeetsTheFloorWhereTheTiltSays) {
  const RobotDescription robot = b21();
  Pose pose;
  pose.pan = 0;
  pose.tilt = -0.5;  // looking down
  auto view = camera_view(robot, pose, 0);
  ASSERT_TRUE(view);
  const auto& K = robot.left.K;
  auto p = floor_point(*view, K(0, 2), K(1, 2));
  ASSERT_TRUE(p);
  const Eigen::Vector3d c = camera_centre(*view);
  // The optical axis leaves the camera 0.5 rad below the horizon, straight ahead.
  EXPECT_NEAR(p->z(), 0, 1e-9);
  EXPECT_NEAR(p->y(), c.y(), 1e-9);
  EXPECT_NEAR(p->x() - c.x(), c.z() / std::tan(0.5), 1e-9);
  EXPECT_NEAR(optical_depth(*view, *p), c.z() / std::sin(0.5), 1e-9);
}

TEST(CameraGeometry, FloorPointProjectsBackToItsPixel) {
  const RobotDescription robot = b21();
  Pose pose;
  pose.pan = 0.3;
  pose.tilt = -0.4;
  pose.x = 1.0;
  pose.y = -2.0;
  pose.heading = 0.7;
  auto view = camera_view(robot, pose, 1);
  ASSERT_TRUE(view && view->in_odometry);
  auto p = floor_point(*view, 100, 400);
  ASSERT_TRUE(p);
  const Eigen::Vector3d q = view->optical_to_world.inverse() * *p;
  // Project back with the right camera's lens distortion (k1 k2 p1 p2 [k3], OpenCV's model).
  const auto& K = robot.right.K;
  const auto& d = robot.right.dist;
  const double x = q.x() / q.z(), y = q.y() / q.z(), r2 = x * x + y * y;
  const double k3 = d.size() > 4 ? d[4] : 0.0;
  const double radial = d.empty() ? 1.0 : 1 + d[0] * r2 + d[1] * r2 * r2 + k3 * r2 * r2 * r2;
  const double p1 = d.empty() ? 0.0 : d[2], p2 = d.empty() ? 0.0 : d[3];
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  EXPECT_NEAR(K(0, 0) * xd + K(0, 2), 100, 1e-3);  // undistortPoints iterates: sub-millipixel
  EXPECT_NEAR(K(1, 1) * yd + K(1, 2), 400, 1e-3);
}

TEST(CameraGeometry, AboveTheHorizonHasNoFloorPoint) {
  const RobotDescription robot = b21();
  Pose pose;
  pose.tilt = 0.2;  // looking up: the principal ray never reaches the floor
  auto view = camera_view(robot, pose, 0);
  ASSERT_TRUE(view);
  EXPECT_FALSE(floor_point(*view, robot.left.K(0, 2), robot.left.K(1, 2)).has_value());
}

TEST(CameraGeometry, PixelAreaGrowsWithTheSquareOfDepth) {
  const RobotDescription robot = b21();
  Pose pose;
  pose.tilt = 0;
  auto view = camera_view(robot, pose, 0);
  ASSERT_TRUE(view);
  EXPECT_NEAR(pixel_area_at(*view, 2.0) / pixel_area_at(*view, 1.0), 4.0, 1e-12);
  EXPECT_NEAR(pixel_area_at(*view, 1.0), 1.0 / (robot.left.K(0, 0) * robot.left.K(1, 1)), 1e-15);
}

}  // namespace
}  // namespace fovea
