#pragma once
// Ground truth for vision tests and benchmarks: which scenario objects a camera sees at an
// instant, where in the image, and how much of them is unoccluded. The recognition benchmark
// (paper table 1) scores the classifier against it.
//
// Visibility is sampled, not rendered: points on a grid inside each object's bounds are projected
// through the camera model (with distortion); a sample counts when the ray from the optical
// centre through it hits that object before anything else of the scene (walls, other objects,
// persons). An object is "in view" when at least `min_samples` samples count. It is "whole" when
// every corner of its bounds projects inside the image (minus the margin): nothing of it is cut
// by the image border (the corners of the box lie outside a round object, so this errs towards
// "not whole").

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hw/sim/world.hpp"

namespace fovea::sim {

struct ObjectInView {
  size_t index = 0;  // into Scenario::world objects
  std::string name, type, color;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // mean image position of the visible samples
  Eigen::Vector4d box = Eigen::Vector4d::Zero();    // x, y, w, h of the visible samples' pixels
  int visible = 0, sampled = 0;                     // samples that count / inside the image
  int outside = 0;                                  // samples on the object beyond the image border
  bool whole = false;                               // no part of it is outside the image (outside = 0)
  double distance = 0;                              // camera centre to the object's centre (m)
};

struct ViewOptions {
  int grid = 6;         // samples per axis inside the object's bounds
  int min_samples = 4;  // visible samples for "in view"
  int margin = 4;       // pixels: samples this close to the border do not count
};

std::vector<ObjectInView> objects_in_view(const World& world, const RobotState& robot, int camera, double t,
                                          const ViewOptions& options = {});

}  // namespace fovea::sim
