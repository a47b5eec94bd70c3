// Projection measured on rendered pixels: a small bright sphere at known 3-D points has its image
// centroid within 0.5 px of cv::projectPoints with the same intrinsics and pose; a box standing on
// the floor at a known distance is as many pixels tall as the pinhole model predicts.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "hw/sim/renderer.hpp"
#include "hw/sim/world.hpp"
#include "tests/hw/hw_test_support.hpp"

namespace fovea::testing {
namespace {

struct Projection {
  cv::Mat rvec, tvec;
};

Projection world_to_camera(const Eigen::Isometry3d& camera_in_world) {
  Eigen::Isometry3d cw = camera_in_world.inverse();
  cv::Matx33d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = cw.linear()(i, j);
  Projection p;
  cv::Rodrigues(cv::Mat(R), p.rvec);
  p.tvec = (cv::Mat_<double>(3, 1) << cw.translation().x(), cw.translation().y(), cw.translation().z());
  return p;
}

cv::Point2d centroid(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::Moments m = cv::moments(gray, false);
  EXPECT_GT(m.m00, 0) << "the sphere is not in the image";
  return {m.m10 / m.m00, m.m01 / m.m00};
}

void check_sphere_centroids(bool distortion) {
  sim::Scenario s = scenario_from(dark_world(R"(, "ptu": {"pan": 0.3, "tilt": 0.1})"));
  if (!distortion) s.robot.left.dist.clear();
  else ASSERT_FALSE(s.robot.left.dist.empty()) << "the shipped B21 camera has distortion";
  sim::World world(s);
  sim::RobotState r = world.robot_at(0);
  Eigen::Isometry3d cam_pose = world.camera_pose(r, 0);
  sim::CameraModel cam(s.robot.left);
  sim::Renderer renderer;
  Projection proj = world_to_camera(cam_pose);
  int checked = 0;
  // Points spread over the field of view at 1.5 to 4 m, given in the camera frame, placed in the world.
  for (double depth : {1.5, 2.5, 4.0})
    for (double x : {-0.45, -0.2, 0.0, 0.25, 0.45})
      for (double y : {-0.3, 0.0, 0.32}) {
        Eigen::Vector3d pw = cam_pose * Eigen::Vector3d(x * depth, y * depth, depth);
        ASSERT_GT(pw.z(), 0.1) << "a test point under the floor would be hidden";
        sim::Scene scene = world.scene_at(0);
        sim::Primitive ball = sim::make_sphere(pw, 0.012 * depth, sim::Color(1, 1, 1));
        ball.emissive = true;
        scene.prims.push_back(ball);
        cv::Mat img = renderer.render(scene, cam, cam_pose, {});
        std::vector<cv::Point3d> obj{{pw.x(), pw.y(), pw.z()}};
        std::vector<cv::Point2d> expected;
        cv::projectPoints(obj, proj.rvec, proj.tvec, cv::Mat(s.robot.left.K), s.robot.left.dist, expected);
        cv::Point2d got = centroid(img);
        EXPECT_LT(cv::norm(got - expected[0]), 0.5) << "point (" << x << ", " << y << ") at " << depth
                                                    << " m: centroid " << got << ", projectPoints " << expected[0];
        ++checked;
      }
  EXPECT_EQ(checked, 45);
}

TEST(SimProjection, SphereCentroidMatchesProjectPoints) { check_sphere_centroids(false); }

TEST(SimProjection, SphereCentroidMatchesProjectPointsWithDistortion) { check_sphere_centroids(true); }

// A red box on the floor straight ahead, camera level: its column of red pixels spans from the
// front bottom edge (depth D, z = 0) to the far top edge (depth D + d, z = h).
TEST(SimProjection, GroundObjectHasPredictedPixelHeight) {
  sim::Scenario s = scenario_from(dark_world(R"(, "ptu": {"pan": 0, "tilt": 0})"));
  s.robot.left.dist.clear();
  sim::World world(s);
  sim::RobotState r = world.robot_at(0);
  Eigen::Isometry3d cam_pose = world.camera_pose(r, 0);
  const Eigen::Vector3d c = cam_pose.translation();
  const double f = s.robot.left.K(1, 1), cy = s.robot.left.K(1, 2);
  sim::CameraModel cam(s.robot.left);
  sim::Renderer renderer;
  for (double D : {3.5, 5.0, 7.0}) {  // nearer than 2.9 m the box's foot is below the image
    const double h = 0.5, d = 0.05;
    sim::Scene scene = world.scene_at(0);
    sim::Primitive box = sim::make_box({c.x() + D + d / 2, c.y(), h / 2}, {d, 1.0, h}, 0, sim::Color(0, 0, 1));
    box.emissive = true;
    scene.prims.push_back(box);
    cv::Mat img = renderer.render(scene, cam, cam_pose, {});
    double v_bottom = cy + f * c.z() / D, v_top = cy + f * (c.z() - h) / (D + d);
    int col = static_cast<int>(std::lround(s.robot.left.K(0, 2)));
    int count = 0;
    for (int row = 0; row < img.rows; ++row) count += img.at<cv::Vec3b>(row, col)[2] > 128 ? 1 : 0;
    EXPECT_NEAR(count, v_bottom - v_top, 1.0) << "box at " << D << " m";
    EXPECT_GT(count, 20);
  }
}

}  // namespace
}  // namespace fovea::testing
