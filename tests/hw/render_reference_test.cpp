// The fast renderer (camera-space surfaces, four-pixel kernels, irradiance interpolated across
// blocks) against a plain per-pixel reference written from the model's definition: a ray per
// pixel, Primitive::intersect with every primitive, normal_at, Scene::light_at and floor_color at
// the hit. Small cameras keep the reference quick; one has a width and height that are not
// multiples of the renderer's 4-pixel lanes and 8-pixel blocks, so the ragged edges are covered.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "hw/sim/renderer.hpp"
#include "hw/sim/world.hpp"
#include "tests/hw/hw_test_support.hpp"

namespace fovea::testing {
namespace {

using V3 = Eigen::Vector3f;

// The shipped B21 camera scaled to width × height (same field of view, same distortion).
fovea::CameraIntrinsics small_camera(const fovea::CameraIntrinsics& full, int width, int height) {
  fovea::CameraIntrinsics c = full;
  const double sx = static_cast<double>(width) / full.width, sy = static_cast<double>(height) / full.height;
  c.width = width, c.height = height;
  c.K(0, 0) *= sx, c.K(0, 2) *= sx, c.K(1, 1) *= sy, c.K(1, 2) *= sy;
  return c;
}

cv::Mat reference(const sim::Scene& scene, const sim::CameraModel& cam, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3f R = pose.linear().cast<float>();
  const V3 o = pose.translation().cast<float>();
  cv::Mat img(cam.height(), cam.width(), CV_8UC3);
  for (int row = 0; row < img.rows; ++row)
    for (int col = 0; col < img.cols; ++col) {
      const Eigen::Vector2f r = cam.ray(col, row);
      const V3 d = R * V3(r.x(), r.y(), 1);
      float t = INFINITY;
      int hit = -3;  // sky
      if (d.z() < -1e-9f) t = -o.z() / d.z(), hit = -1;
      else if (d.z() > 1e-9f) t = (scene.ceiling_height - o.z()) / d.z(), hit = -2;
      for (size_t k = 0; k < scene.prims.size(); ++k) {
        float tk;
        if (scene.prims[k].intersect(o, d, 1e-3f, tk) && tk < t) t = tk, hit = static_cast<int>(k);
      }
      sim::Color c = sim::Color::Zero();
      const V3 p = o + t * d;
      if (hit == -1) {
        const bool odd = std::fmod(std::abs(std::floor(p.x() * 2) + std::floor(p.y() * 2)), 2.f) == 1.f;
        c = scene.floor_color(p.x(), p.y()) * (odd ? 0.9 : 1.0) * scene.light_at(p, V3::UnitZ());
      } else if (hit == -2) {
        c = scene.ceiling * scene.light_at(p, -V3::UnitZ());
      } else if (hit >= 0) {
        const sim::Primitive& pr = scene.prims[static_cast<size_t>(hit)];
        V3 n = pr.normal_at(p);
        if (n.dot(d) > 0) n = -n;
        c = pr.emissive ? pr.color_at(p) : sim::Color(pr.color_at(p) * scene.light_at(p, n));
      }
      for (int ch = 0; ch < 3; ++ch)
        img.at<cv::Vec3b>(row, col)[ch] = cv::saturate_cast<uint8_t>(static_cast<float>(c[ch]) * 255.f);
    }
  return img;
}

struct Difference {
  double mean = 0;     // grey levels, over every channel of every pixel
  double over_2 = 0;   // fraction of pixels with a channel more than 2 levels off
  double over_24 = 0;  // ... more than 24 levels off: another surface (an edge pixel)
};

Difference compare(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  Difference d;
  d.mean = cv::mean(diff.reshape(1))[0];
  cv::Mat worst;
  cv::reduce(diff.reshape(1, diff.rows * diff.cols), worst, 1, cv::REDUCE_MAX);
  const double n = static_cast<double>(worst.rows);
  d.over_2 = cv::countNonZero(worst > 2) / n;
  d.over_24 = cv::countNonZero(worst > 24) / n;
  return d;
}

void expect_close(const cv::Mat& fast, const cv::Mat& slow, const std::string& what) {
  const Difference d = compare(fast, slow);
  // Interpolated light is within a grey level or two; a pixel on an edge may show the surface on
  // the other side (and a cylinder's rim its side rather than its cap).
  EXPECT_LT(d.mean, 0.15) << what;
  EXPECT_LT(d.over_2, 0.002) << what;
  EXPECT_LT(d.over_24, 0.002) << what;
}

TEST(RenderReference, ShippedScenariosMatchThePerPixelModel) {
  for (const auto& [name, t] : {std::pair{"office", 6.0}, {"corridor", 7.0}, {"stock", 3.0}, {"office", 14.0}}) {
    auto loaded = sim::load_scenario(source_dir() / "graphs" / "scenarios" / (std::string(name) + ".json"));
    ASSERT_TRUE(loaded.ok()) << name;
    sim::World world(loaded.scenario);
    const sim::RobotState r = world.robot_at(t);
    const sim::Scene scene = world.scene_at(t);
    for (auto [w, h] : {std::pair{160, 120}, {157, 117}}) {
      for (int eye = 0; eye < 2; ++eye) {
        const auto& full = eye == 0 ? loaded.scenario.robot.left : loaded.scenario.robot.right;
        sim::CameraModel cam(small_camera(full, w, h));
        sim::Renderer renderer;
        const Eigen::Isometry3d pose = world.camera_pose(r, eye);
        const cv::Mat fast = renderer.render(scene, cam, pose, {});
        ASSERT_EQ(fast.size(), cv::Size(w, h));
        expect_close(fast, reference(scene, cam, pose),
                     std::string(name) + " t=" + std::to_string(t) + " " + std::to_string(w) + "x" + std::to_string(h) +
                         " eye " + std::to_string(eye));
      }
    }
  }
}

// From inside a box the camera sees its inner faces; from above a cylinder, within its radius, its
// top cap (in two colours across split_z on its side).
TEST(RenderReference, CameraInsideABoxAndAboveACylinder) {
  sim::Scenario s = scenario_from(dark_world(R"(, "ptu": {"pan": 0.4, "tilt": -0.5})", R"(,
      "lights": [{"name": "lamp", "pos": [1.0, 0.5, 2.0], "intensity": 1.0, "range": 3}])"));
  sim::World world(s);
  const sim::RobotState r = world.robot_at(0);
  const Eigen::Isometry3d pose = world.camera_pose(r, 0);
  const Eigen::Vector3d c = pose.translation();
  sim::Scene scene = world.scene_at(0);
  scene.prims.push_back(sim::make_box(c, {4, 3, 3.5}, 0.3, sim::Color(0.2, 0.6, 0.9)));
  sim::Primitive can = sim::make_cylinder({c.x() + 0.1, c.y(), 0}, 0.4, c.z() - 0.3, sim::Color(0.9, 0.8, 0.1));
  can.color2 = sim::Color(0.3, 0.3, 0.3);
  can.split_z = static_cast<float>(c.z() - 0.5);
  scene.prims.push_back(can);
  sim::CameraModel cam(small_camera(s.robot.left, 157, 117));
  sim::Renderer renderer;
  const cv::Mat fast = renderer.render(scene, cam, pose, {});
  expect_close(fast, reference(scene, cam, pose), "inside a box");
  // The world is black (floor, ceiling, no ambient light): whatever is lit is the box or the can.
  cv::Mat gray;
  cv::extractChannel(fast, gray, 2);
  EXPECT_GT(cv::countNonZero(gray > 20), gray.total() / 2) << "the box's inner faces are drawn";
}

// Rows are shaded in parallel; each pixel depends only on its inputs, so the bytes are the same at
// any thread count and from one frame to the next of the same renderer.
TEST(RenderReference, SameBytesAtOneAndTwoThreads) {
  auto loaded = sim::load_scenario(source_dir() / "graphs" / "scenarios" / "office.json");
  ASSERT_TRUE(loaded.ok());
  sim::World world(loaded.scenario);
  const sim::RobotState r = world.robot_at(6);
  const sim::Scene scene = world.scene_at(6);
  const Eigen::Isometry3d pose = world.camera_pose(r, 0);
  const Eigen::Isometry3d after = pose * Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY());
  sim::CameraModel cam(small_camera(loaded.scenario.robot.left, 320, 240));
  for (bool blur : {false, true}) {
    sim::RenderSettings rs;
    rs.noise = 2;
    rs.noise_seed = 42;
    rs.exposure = blur ? 0.02 : 0;
    rs.pose_after_exposure = &after;
    const int threads = cv::getNumThreads();
    sim::Renderer renderer;
    cv::setNumThreads(1);
    const cv::Mat one = renderer.render(scene, cam, pose, rs).clone();
    cv::setNumThreads(2);
    const cv::Mat two = renderer.render(scene, cam, pose, rs);
    cv::setNumThreads(threads);
    EXPECT_EQ(cv::norm(one, two, cv::NORM_INF), 0) << (blur ? "blurred" : "sharp");
    rs.noise_seed = 43;
    EXPECT_GT(cv::norm(one, renderer.render(scene, cam, pose, rs), cv::NORM_L1), 0) << "another seed, other noise";
  }
}

// Sensor noise is a window of a fixed table of N(0, 1) samples: on an even grey it has the
// settings' σ and no bias, also when the window runs past the end of the table (seed near its size).
TEST(RenderReference, NoiseHasTheSettingsSigmaAcrossTheTableEnd) {
  sim::Scene scene;  // black floor and ceiling, no light: only the glowing wall shows
  scene.floor = scene.ceiling = sim::Color::Zero();
  scene.ambient = 0;
  sim::Primitive wall = sim::make_box({1, 0, 1}, {0.1, 20, 20}, 0, sim::Color(0.5, 0.5, 0.5));
  wall.emissive = true;
  scene.prims.push_back(wall);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // at 1 m height, optical axis along +x
  pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  pose.translation() = Eigen::Vector3d(0, 0, 1);
  fovea::CameraIntrinsics intrinsics;
  intrinsics.width = 320, intrinsics.height = 240;
  intrinsics.K = cv::Matx33d(270, 0, 159.5, 0, 270, 119.5, 0, 0, 1);
  sim::CameraModel cam(intrinsics);
  sim::Renderer renderer;
  for (uint64_t seed : {uint64_t{7}, uint64_t{1000003 - 20000}}) {
    sim::RenderSettings rs;
    rs.noise = 4;
    rs.noise_seed = seed;
    cv::Mat img = renderer.render(scene, cam, pose, rs);
    cv::Scalar mean, sigma;
    cv::meanStdDev(img.reshape(1), mean, sigma);
    EXPECT_NEAR(mean[0], 127.5, 0.2) << "seed " << seed;
    EXPECT_NEAR(sigma[0], 4, 0.2) << "seed " << seed;
  }
}

}  // namespace
}  // namespace fovea::testing
