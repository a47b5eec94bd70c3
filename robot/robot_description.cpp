#include "robot/robot_description.hpp"

#include "robot/json_reader.hpp"

namespace fovea {

Eigen::Isometry3d Mount::transform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = xyz;
  t.linear() =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return t;
}

Eigen::Isometry3d planar(double x, double y, double heading) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, 0);
  t.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d base_to_camera(const RobotDescription& robot, double pan, double tilt, int camera) {
  Eigen::Isometry3d ptu = Eigen::Isometry3d::Identity();
  ptu.linear() = (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
  Eigen::Isometry3d eye = Eigen::Isometry3d::Identity();
  eye.translation() = Eigen::Vector3d(0, camera == 0 ? robot.baseline / 2 : -robot.baseline / 2, 0);
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // columns: optical x, y, z in the body frame
  return robot.ptu_mount.transform() * ptu * robot.camera_mount.transform() * eye * optical;
}

Diagnostics load_camera_intrinsics(const std::filesystem::path& file, CameraIntrinsics& out) {
  Diagnostics errors;
  out.file = file.string();
  try {
    cv::FileStorage fs(file.string(), cv::FileStorage::READ);
    if (!fs.isOpened()) {
      errors.push_back({file.string(), "", "cannot open the camera calibration file"});
      return errors;
    }
    cv::Mat K, dist;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> dist;
    fs["image_width"] >> out.width;
    fs["image_height"] >> out.height;
    if (K.rows != 3 || K.cols != 3) errors.push_back({file.string(), "", "camera_matrix must be a 3x3 matrix"});
    else {
      cv::Mat Kd;
      K.convertTo(Kd, CV_64F);
      out.K = cv::Matx33d(Kd.ptr<double>());
    }
    if (out.width <= 0 || out.height <= 0 || out.width > 8192 || out.height > 8192)
      errors.push_back({file.string(), "", "image_width and image_height must be between 1 and 8192"});
    out.dist.clear();
    if (!dist.empty()) {
      dist.convertTo(dist, CV_64F);
      for (int i = 0; i < static_cast<int>(dist.total()); ++i) out.dist.push_back(dist.at<double>(i));
      if (out.dist.size() != 4 && out.dist.size() != 5)
        errors.push_back({file.string(), "", "distortion_coefficients must hold 4 or 5 values (k1 k2 p1 p2 [k3])"});
    }
  } catch (const cv::Exception& e) {
    errors.push_back({file.string(), "", std::string("cannot read the camera calibration: ") + e.what()});
  }
  return errors;
}

namespace {

Mount read_mount(const JsonReader& r, const json& obj, const std::string& ptr, const char* key) {
  Mount m;
  const json* v = r.field(obj, ptr, key, true);
  if (!v) return m;
  std::string p = ptr + "/" + key;
  if (!r.object(*v, p, {"xyz", "rpy"})) return m;
  auto xyz = r.numbers<3>(*v, p, "xyz", std::array<double, 3>{0, 0, 0});
  auto rpy = r.numbers<3>(*v, p, "rpy", std::array<double, 3>{0, 0, 0});
  m.xyz = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  m.rpy = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]);
  return m;
}

PtuAxisLimits read_axis(const JsonReader& r, const json& obj, const std::string& ptr, const char* key) {
  PtuAxisLimits a;
  const json* v = r.field(obj, ptr, key, false);
  if (!v) return a;
  std::string p = ptr + "/" + key;
  if (!r.object(*v, p, {"min", "max", "max_speed", "max_acc"})) return a;
  a.min = r.number(*v, p, "min", {}, -3.2, 3.2);
  a.max = r.number(*v, p, "max", {}, -3.2, 3.2);
  a.max_speed = r.number(*v, p, "max_speed", {}, 1e-3, 20);
  a.max_acc = r.number(*v, p, "max_acc", {}, 1e-3, 200);
  if (a.min >= a.max) r.error(p, "min must be below max");
  return a;
}

}  // namespace

Diagnostics load_robot_description(const std::filesystem::path& file, RobotDescription& out) {
  Diagnostics errors;
  json j;
  if (!JsonReader::parse_file(file, j, errors)) return errors;
  JsonReader r(file.string(), errors);
  out.file = file.string();
  if (!r.object(j, "", {"fovea_robot", "name", "doc", "footprint_radius", "base", "ptu", "cameras", "laser"}))
    return errors;
  if (r.integer(j, "", "fovea_robot", {}, 0, 1000) != 1)
    r.error("/fovea_robot", "this Fovea reads robot description version 1");
  out.name = r.string(j, "", "name", {});
  out.footprint_radius = r.number(j, "", "footprint_radius", {}, 0.05, 2);
  if (const json* b = r.field(j, "", "base", false);
      b && r.object(*b, "/base", {"max_v", "max_w", "max_acc", "max_alpha"})) {
    out.base.max_v = r.number(*b, "/base", "max_v", {}, 0, 5);
    out.base.max_w = r.number(*b, "/base", "max_w", {}, 0, 10);
    out.base.max_acc = r.number(*b, "/base", "max_acc", {}, 1e-3, 20);
    out.base.max_alpha = r.number(*b, "/base", "max_alpha", {}, 1e-3, 50);
  }
  if (const json* p = r.field(j, "", "ptu", false); p && r.object(*p, "/ptu", {"mount", "pan", "tilt"})) {
    out.ptu_mount = read_mount(r, *p, "/ptu", "mount");
    out.pan = read_axis(r, *p, "/ptu", "pan");
    out.tilt = read_axis(r, *p, "/ptu", "tilt");
  }
  auto dir = file.parent_path();
  if (const json* c = r.field(j, "", "cameras", false);
      c && r.object(*c, "/cameras", {"mount", "baseline", "left", "right"})) {
    out.camera_mount = read_mount(r, *c, "/cameras", "mount");
    out.baseline = r.number(*c, "/cameras", "baseline", {}, 0, 2);
    for (auto [key, cam] : {std::pair{"left", &out.left}, std::pair{"right", &out.right}}) {
      std::string name = r.string(*c, "/cameras", key, {});
      if (name.empty()) continue;
      for (auto& e : load_camera_intrinsics(dir / name, *cam)) {
        e.message = "/cameras/" + std::string(key) + ": " + e.message;
        errors.push_back(e);
      }
    }
  }
  if (const json* l = r.field(j, "", "laser", false);
      l &&
      r.object(*l, "/laser", {"mount", "angle_min", "angle_max", "beams", "range_min", "range_max", "noise", "rate"})) {
    out.laser.mount = read_mount(r, *l, "/laser", "mount");
    out.laser.angle_min = r.number(*l, "/laser", "angle_min", {}, -3.15, 3.15);
    out.laser.angle_max = r.number(*l, "/laser", "angle_max", {}, -3.15, 3.15);
    out.laser.beams = r.integer(*l, "/laser", "beams", {}, 2, 10000);
    out.laser.range_min = r.number(*l, "/laser", "range_min", {}, 0, 10);
    out.laser.range_max = r.number(*l, "/laser", "range_max", {}, 0.1, 100);
    out.laser.noise = r.number(*l, "/laser", "noise", 0.0, 0, 1);
    out.laser.rate = r.number(*l, "/laser", "rate", 5.0, 0.1, 100);
    if (out.laser.angle_min >= out.laser.angle_max) r.error("/laser", "angle_min must be below angle_max");
  }
  return errors;
}

}  // namespace fovea
