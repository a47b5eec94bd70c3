#include "tools/eval_track.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fovea::cli {

std::map<int, GtTrack> read_mot_gt(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the ground truth");
  std::map<int, GtTrack> tracks;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double frame = 0, id = 0, conf = 1;
    Box b{};
    if (!(s >> frame >> id >> b[0] >> b[1] >> b[2] >> b[3]))
      throw std::runtime_error(file.string() + ":" + std::to_string(n) +
                               ": expected frame, id, left, top, width, height[, conf, ...]");
    s >> conf;
    if (conf == 0) continue;
    auto& t = tracks[static_cast<int>(id)];
    t.id = static_cast<int>(id);
    t.boxes[static_cast<int>(frame)] = b;
  }
  return tracks;
}

std::vector<const GtTrack*> eval_tracks(const std::map<int, GtTrack>& gt, size_t min_boxes) {
  std::vector<const GtTrack*> out;
  for (const auto& [id, t] : gt)
    if (t.boxes.size() >= min_boxes) out.push_back(&t);
  std::stable_sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->first_frame() < b->first_frame(); });
  return out;
}

Box torso_of(const Box& b) { return {b[0] + 0.25 * b[2], b[1] + 0.18 * b[3], 0.5 * b[2], 0.3 * b[3]}; }

double iou(const Box& a, const Box& b) {
  const double x0 = std::max(a[0], b[0]), y0 = std::max(a[1], b[1]);
  const double x1 = std::min(a[0] + a[2], b[0] + b[2]), y1 = std::min(a[1] + a[3], b[1] + b[3]);
  const double inter = std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0);
  const double uni = a[2] * a[3] + b[2] * b[3] - inter;
  return uni > 0 ? inter / uni : 0;
}

bool centre_inside(const Box& tracker, const Box& truth) {
  const double cx = tracker[0] + tracker[2] / 2, cy = tracker[1] + tracker[3] / 2;
  return cx >= truth[0] && cx <= truth[0] + truth[2] && cy >= truth[1] && cy <= truth[1] + truth[3];
}

void TrackerScore::add(const Box& tracker, const Box& truth) {
  ++frames;
  if (tracker[2] > 0 && tracker[3] > 0) {
    if (iou(tracker, truth) >= 0.5) ++success;
    if (centre_inside(tracker, truth)) ++centre;
  }
}

std::string TrackerScore::line() const {
  const double f = frames > 0 ? frames : 1;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: tracks=%d frames=%d success=%.3f centre=%.3f ms_per_frame=%.2f", name.c_str(),
                tracks, frames, success / f, centre / f, 1000 * seconds / f);
  return buf;
}

}  // namespace fovea::cli
