// Motion blur: the line kernel's taps, the tap-by-tap filter against cv::filter2D with the same
// kernel (also past 11×11, where filter2D changes method), and the renderer blurring along the
// image motion of a panning camera.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "hw/sim/motion_blur.hpp"
#include "hw/sim/renderer.hpp"
#include "hw/sim/world.hpp"
#include "tests/hw/hw_test_support.hpp"

namespace fovea::testing {
namespace {

TEST(RenderBlur, TapsAreALineAlongTheMotionSummingTo256) {
  for (const Eigen::Vector2d& motion :
       {Eigen::Vector2d(3, 0), Eigen::Vector2d(12, -9), Eigen::Vector2d(0, 40), Eigen::Vector2d(300, 0)}) {
    const auto taps = sim::blur::line_taps(motion);
    int sum = 0;
    double mx = 0, my = 0, along_min = INFINITY, along_max = -INFINITY, across = 0;
    const Eigen::Vector2d u = motion.normalized();
    for (const auto& t : taps) {
      sum += t.weight;
      mx += t.weight * t.dx, my += t.weight * t.dy;
      const double a = u.x() * t.dx + u.y() * t.dy;
      along_min = std::min(along_min, a), along_max = std::max(along_max, a);
      across = std::max(across, std::abs(-u.y() * t.dx + u.x() * t.dy));
    }
    const double len = std::min(motion.norm(), sim::blur::kMaxLength);
    EXPECT_EQ(sum, 256) << motion.transpose();
    EXPECT_NEAR(mx / 256, 0, 0.5) << "centred, " << motion.transpose();
    EXPECT_NEAR(my / 256, 0, 0.5) << "centred, " << motion.transpose();
    EXPECT_NEAR(along_max - along_min, len, 2.5) << "as long as the motion, " << motion.transpose();
    EXPECT_LE(across, 1.5) << "one pixel wide, " << motion.transpose();
  }
}

TEST(RenderBlur, TapByTapEqualsFilter2DWithTheSameKernel) {
  cv::Mat img(61, 83, CV_8UC3);  // rows of 249 bytes: the last ones go through the scalar tail
  cv::randu(img, 0, 256);
  cv::rectangle(img, {20, 10, 30, 25}, cv::Scalar(250, 20, 120), cv::FILLED);
  for (const Eigen::Vector2d& motion : {Eigen::Vector2d(2, 1), Eigen::Vector2d(9, 4), Eigen::Vector2d(-25, 17)}) {
    const auto taps = sim::blur::line_taps(motion);
    int pad = 0;
    for (const auto& t : taps) pad = std::max({pad, std::abs(t.dx), std::abs(t.dy)});
    cv::Mat kernel = cv::Mat::zeros(2 * pad + 1, 2 * pad + 1, CV_32F);
    for (const auto& t : taps) kernel.at<float>(pad + t.dy, pad + t.dx) = t.weight / 256.f;
    cv::Mat expected;
    cv::filter2D(img, expected, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    const cv::Mat got = sim::blur::blurred(img, taps);
    EXPECT_LE(cv::norm(got, expected, cv::NORM_INF), 1) << motion.transpose();
    EXPECT_GT(cv::norm(got, img, cv::NORM_INF), 50) << "it blurs, " << motion.transpose();
  }
}

// A bright vertical bar seen by a camera panning left during the exposure: its image smears
// horizontally by the image motion, and its total light stays the same.
TEST(RenderBlur, PanningCameraSmearsABarAlongTheRows) {
  sim::Scenario s = scenario_from(dark_world(R"(, "ptu": {"pan": 0, "tilt": 0})"));
  s.robot.left.dist.clear();
  sim::World world(s);
  const Eigen::Isometry3d pose = world.camera_pose(world.robot_at(0), 0);
  sim::Scene scene = world.scene_at(0);
  const Eigen::Vector3d c = pose.translation();
  sim::Primitive bar = sim::make_box({c.x() + 3, c.y(), c.z()}, {0.05, 0.05, 0.6}, 0, sim::Color(1, 1, 1));
  bar.emissive = true;
  scene.prims.push_back(bar);
  sim::CameraModel cam(s.robot.left);
  sim::Renderer renderer;
  const cv::Mat sharp = renderer.render(scene, cam, pose, {});
  // Optical frame: x right, y down. A pan to the left turns the camera about −y.
  const double angle = 0.04;  // rad: 0.04 · 540 ≈ 22 px of image motion
  const Eigen::Isometry3d after = pose * Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY());
  sim::RenderSettings rs;
  rs.exposure = 0.02;
  rs.pose_after_exposure = &after;
  const cv::Mat blurred = renderer.render(scene, cam, pose, rs);
  auto columns_lit = [](const cv::Mat& img, int row) {
    int n = 0;
    for (int col = 0; col < img.cols; ++col) n += img.at<cv::Vec3b>(row, col)[1] > 0 ? 1 : 0;
    return n;
  };
  const int row = cam.height() / 2;
  const double motion = s.robot.left.K(0, 0) * std::tan(angle);
  EXPECT_NEAR(columns_lit(blurred, row) - columns_lit(sharp, row), motion, 3);
  EXPECT_NEAR(cv::sum(blurred)[1], cv::sum(sharp)[1], 0.01 * cv::sum(sharp)[1]) << "the light is spread, not lost";
}

}  // namespace
}  // namespace fovea::testing
