#pragma once
// Pieces of `fovea eval-track` that do not run a tracker: MOTChallenge ground truth, the tracks
// the protocol uses, and the per-frame scores (../shared/data/README.md, DESIGN §13).

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fovea::cli {

using Box = std::array<double, 4>;  // left, top, width, height (pixels)

// One ground-truth track: its boxes by frame number (MOTChallenge frames count from 1).
struct GtTrack {
  int id = 0;
  std::map<int, Box> boxes;
  int first_frame() const { return boxes.begin()->first; }
};

// Reads `frame, id, left, top, width, height, conf, ...` lines; rows with conf 0 (MOTChallenge:
// "ignore") are skipped. Throws std::runtime_error naming file:line on a malformed row.
std::map<int, GtTrack> read_mot_gt(const std::filesystem::path& file);

// The protocol's selection: tracks with at least `min_boxes` boxes, by first frame then id.
std::vector<const GtTrack*> eval_tracks(const std::map<int, GtTrack>& gt, size_t min_boxes);

// The shirt part of a person's full-body box, the `${torso}` a tracker graph gets as its colour
// startup region: the middle half of the width, from 18 % to 48 % of the height (head above,
// legs below). One fixed rule for every sequence.
Box torso_of(const Box& person);

double iou(const Box& a, const Box& b);
// The centre of `tracker` lies inside `truth` (edges included).
bool centre_inside(const Box& tracker, const Box& truth);

// Per-tracker totals, and the one line DESIGN §13 fixes.
struct TrackerScore {
  std::string name;
  int tracks = 0, frames = 0, success = 0, centre = 0;
  double seconds = 0;  // time spent tracking (initialisation excluded)
  void add(const Box& tracker, const Box& truth);
  std::string line() const;  // "<name>: tracks=N frames=N success=0.xxx centre=0.xxx ms_per_frame=x.xx"
};

}  // namespace fovea::cli
