#pragma once
// The world at one instant as geometry: upright spheres, capped vertical cylinders and boxes
// turned about z, each with a colour (two for a two-colour shirt), plus the floor, the ceiling and
// the lights. The camera renderer and the laser ray caster both intersect rays with these.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hw/sim/scenario.hpp"

namespace fovea::sim {

struct Primitive {
  enum class Shape { sphere, cylinder, box };
  Shape shape = Shape::sphere;
  // sphere: centre, radius r. cylinder: bottom centre, radius r, height h. box: centre, half sizes, yaw.
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  float r = 0, h = 0;
  Eigen::Vector3f half = Eigen::Vector3f::Zero();
  float cos_yaw = 1, sin_yaw = 0;
  Color color = Color::Zero(), color2 = Color::Zero();
  float split_z = 1e9f;  // above this height the surface has color2
  bool emissive = false;
  Eigen::Vector3f lo, hi;  // axis-aligned bounds, filled by finish()
  void finish();

  // Distance t > tmin along o + t·d to the first hit, or false.
  bool intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tmin, float& t) const;
  Eigen::Vector3f normal_at(const Eigen::Vector3f& p) const;
  const Color& color_at(const Eigen::Vector3f& p) const { return p.z() > split_z ? color2 : color; }
};

struct SceneLight {
  Light::Kind kind;
  Eigen::Vector3f pos;
  Eigen::Vector3f normal;  // windows
  float intensity, range;
};

struct Scene {
  std::vector<Primitive> prims;
  std::vector<SceneLight> lights;  // lights that are on
  std::vector<Room> rooms;
  Color floor = Color::Constant(0.7), ceiling = Color::Constant(0.9);
  float ceiling_height = 2.5f;
  float ambient = 0.35f;

  const Color& floor_color(float x, float y) const;
  // Irradiance factor (ambient + lamps and windows, no shadows) at p with normal n.
  float light_at(const Eigen::Vector3f& p, const Eigen::Vector3f& n) const;
};

Primitive make_sphere(const Vec3& centre, double r, const Color& c);
Primitive make_cylinder(const Vec3& bottom, double r, double h, const Color& c);
Primitive make_box(const Vec3& centre, const Vec3& size, double yaw, const Color& c);

// The primitives of a scenario object (a table is a top and four legs, a bottle a body and a neck).
void add_object(const Object& o, std::vector<Primitive>& out);
// A person standing at (x, y) facing `heading`.
void add_person(const Person& p, const Vec2& at, double heading, std::vector<Primitive>& out);
void add_wall(const Wall& w, std::vector<Primitive>& out);

}  // namespace fovea::sim
