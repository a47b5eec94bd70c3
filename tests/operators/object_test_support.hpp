#pragma once
// Shared by the classify.objects, objects.database and model-base tests: hand-made blobs and
// objects, packets that carry a capture pose, and small model bases written to a scratch folder.

#include <fstream>
#include <string>

#include "operator_test_support.hpp"

namespace fovea::testing {

// A packet as a camera wave would carry it: its meta holds the capture pose.
template <class T>
Packet posed_packet(T value, const Pose& pose, int64_t seq = 0) {
  auto m = std::make_shared<WaveMeta>();
  m->source = "cam";
  m->seq = seq;
  m->pose = pose;
  return Packet::make<T>(m, std::move(value));
}

inline Pose tilt_pose(double tilt) {
  Pose p;
  p.pan = 0;
  p.tilt = tilt;
  return p;
}

inline Pose base_pose(double x, double y, double heading, double pan = 0, std::optional<double> tilt = {}) {
  Pose p;
  p.x = x;
  p.y = y;
  p.heading = heading;
  p.pan = pan;
  p.tilt = tilt;
  return p;
}

// A blob with the features the tests' models look at; bbox w x h at (x, y).
inline Blob make_blob(const std::string& color, double size, double eccentricity = 1.1,
                      std::array<int, 4> bbox = {100, 100, 30, 30}) {
  Blob b;
  b.color = color;
  b.size = size;
  b.eccentricity = eccentricity;
  b.bbox = bbox;
  b.centroid = {bbox[0] + bbox[2] / 2.0, bbox[1] + bbox[3] / 2.0};
  b.fill = 1.27;
  return b;
}

// A classified object standing at world point (x, y) on the floor.
inline Object placed(const std::string& type, const std::string& color, double x, double y) {
  Object o{make_blob(color, 500), type};
  o.pos3d = std::array<double, 3>{x, y, 0};
  o.distance = std::hypot(x, y);
  return o;
}

inline std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// A model base whose bounds the classify tests know by heart: a ball's size bound goes from
// [100, 1000] px at tilt -0.6 to [300, 2000] px at -0.2 (so [200, 1500] halfway, at -0.4).
inline json test_model_base() {
  auto rows = [](double lo, double hi) { return json::array({{{"tilt", -0.6}, {"min", lo}, {"max", hi}}}); };
  return {{"fovea_objects", 1},
          {"colors", {"red", "blue", "yellow", "green"}},
          {"types",
           {{"ball",
             {{"colors", {"red", "blue", "yellow", "green"}},
              {"radius", 0.4},
              {"features",
               {{"size", {{{"tilt", -0.6}, {"min", 100}, {"max", 1000}}, {{"tilt", -0.2}, {"min", 300}, {"max", 2000}}}},
                {"eccentricity", rows(1.0, 1.3)}}}}},
            {"balloon",
             {{"colors", json::array({"red"})}, {"features", {{"size", rows(800, 4000)}, {"eccentricity", rows(1.0, 1.5)}}}}},
            {"trashcan",
             {{"colors", json::array({"yellow", "blue"})},
              {"radius", 0.6},
              {"features", {{"eccentricity", rows(1.4, 2.5)}, {"aspect", rows(1.3, 2.5)}}}}}}}};
}

}  // namespace fovea::testing
