#include "operators/track/work_window.hpp"

#include <cmath>

namespace fovea::ops {

cv::Rect work_window(const Blobs* roi, double scale, int margin, cv::Size frame) {
  const cv::Rect all(0, 0, frame.width, frame.height);
  if (!roi || roi->empty()) return all;
  const auto& b = roi->front().bbox;
  const double w = b[2] * scale + 2 * margin, h = b[3] * scale + 2 * margin;
  const double cx = b[0] + b[2] / 2.0, cy = b[1] + b[3] / 2.0;
  return cv::Rect(static_cast<int>(std::lround(cx - w / 2)), static_cast<int>(std::lround(cy - h / 2)),
                  static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h))) &
         all;
}

}  // namespace fovea::ops
