#pragma once
// The part of a frame an operator computes when it follows one person: the first blob's bbox
// scaled by `scale` about its centre and grown by `margin` pixels on every side, clipped to the
// frame; the whole frame without a blob. Shared by color.backproject and track.foreground (their
// `roi` inputs), so full-frame colour work is cut to the neighbourhood of the last position.

#include <opencv2/core.hpp>

#include "engine/types.hpp"

namespace fovea::ops {

cv::Rect work_window(const Blobs* roi, double scale, int margin, cv::Size frame);

}  // namespace fovea::ops
