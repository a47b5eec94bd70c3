#include "hw/sim/ground_truth.hpp"

#include <algorithm>
#include <limits>
#include <optional>

#include "hw/sim/renderer.hpp"
#include "hw/sim/scene.hpp"

namespace fovea::sim {

namespace {

float first_hit(const std::vector<Primitive>& prims, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  float best = std::numeric_limits<float>::infinity();
  for (const auto& p : prims) {
    float t = 0;
    if (p.intersect(o, d, 1e-3f, t)) best = std::min(best, t);
  }
  return best;
}

}  // namespace

std::vector<ObjectInView> objects_in_view(const World& world, const RobotState& robot, int camera, double t,
                                          const ViewOptions& options) {
  const Scene scene = world.scene_at(t);
  const auto& intrinsics = camera == 0 ? world.robot().left : world.robot().right;
  const CameraModel model(intrinsics);
  const Eigen::Isometry3d optical_to_world = world.camera_pose(robot, camera);
  const Eigen::Isometry3d world_to_optical = optical_to_world.inverse();
  const Eigen::Vector3f origin = optical_to_world.translation().cast<float>();
  const auto& objects = world.scenario().objects;
  std::vector<ObjectInView> out;
  for (size_t i = 0; i < objects.size(); ++i) {
    auto at = world.object_at(i, t);
    if (!at) continue;
    Object o = objects[i];
    o.pos = *at;
    std::vector<Primitive> own;
    add_object(o, own);
    if (own.empty()) continue;
    Eigen::Vector3f lo = own[0].lo, hi = own[0].hi;
    for (const auto& p : own) lo = lo.cwiseMin(p.lo), hi = hi.cwiseMax(p.hi);
    ObjectInView v;
    v.index = i;
    v.name = o.name;
    v.type = o.type;
    v.color = o.color_name;
    v.distance = (((lo + hi) / 2).cast<double>() - optical_to_world.translation()).norm();
    // The pixel of a point in the optical frame, when it is in front and inside the image.
    const auto pixel_of = [&](const Eigen::Vector3d& q) -> std::optional<Eigen::Vector2d> {
      if (q.z() <= 0.05) return std::nullopt;
      const Eigen::Vector2d px = model.to_pixel(q.x() / q.z(), q.y() / q.z());
      if (px.x() < options.margin || px.y() < options.margin || px.x() >= model.width() - options.margin ||
          px.y() >= model.height() - options.margin)
        return std::nullopt;
      return px;
    };
    v.whole = true;
    for (int corner = 0; corner < 8 && v.whole; ++corner) {
      const Eigen::Vector3f c((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                              (corner & 4) ? hi.z() : lo.z());
      v.whole = pixel_of(world_to_optical * c.cast<double>()).has_value();
    }
    double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
    const int g = std::max(2, options.grid);
    for (int a = 0; a < g; ++a)
      for (int b = 0; b < g; ++b)
        for (int c = 0; c < g; ++c) {
          // Cell centres, so no sample sits exactly on a face where two primitives meet.
          const float n = static_cast<float>(g);
          const Eigen::Vector3f f((static_cast<float>(a) + 0.5f) / n, (static_cast<float>(b) + 0.5f) / n,
                                  (static_cast<float>(c) + 0.5f) / n);
          const Eigen::Vector3f target = lo + (hi - lo).cwiseProduct(f);
          const Eigen::Vector3d q = world_to_optical * target.cast<double>();
          if (q.z() <= 0.05) continue;
          const Eigen::Vector3f d = (target - origin).normalized();
          const float mine = first_hit(own, origin, d);
          if (!std::isfinite(mine)) continue;  // the ray through this sample misses the object's shape
          const std::optional<Eigen::Vector2d> seen_at = pixel_of(q);
          if (!seen_at) {
            ++v.outside;
            continue;
          }
          const Eigen::Vector2d px = *seen_at;
          ++v.sampled;
          if (first_hit(scene.prims, origin, d) + 1e-3f < mine) continue;  // something is in front
          ++v.visible;
          v.pixel += px;
          min_x = std::min(min_x, px.x()), max_x = std::max(max_x, px.x());
          min_y = std::min(min_y, px.y()), max_y = std::max(max_y, px.y());
        }
    if (v.visible < options.min_samples) continue;
    v.pixel /= v.visible;
    v.box = {min_x, min_y, max_x - min_x, max_y - min_y};
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace fovea::sim
