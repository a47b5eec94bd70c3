#pragma once
// Cutting a blob of two overlapping objects of one colour into the two (blob.extract's `split`).
//
// Two objects of one colour that overlap in the image give one region whose outline has a notch
// on each side where the two outlines cross (a nearer trashcan before a farther one: the corners
// where the farther one's side meets the nearer one's top, and its bottom the nearer one's
// side). The straight cut between those two notches separates the objects up to the small piece
// of the farther one the cut gives the nearer (the overlap is the nearer object's, and the cut
// runs across it).
//
// The notches are the outline's convexity defects (cv::convexityDefects) at least `min_depth`
// pixels deep. Of every pair of them whose cut runs inside the region, the one with the largest
// (depth₁ + depth₂) / cut length is taken: deep notches close together. A single object may have
// such a pair too (a bottle's shoulders, cut across the neck); blob.extract keeps the whole blob
// beside its parts, and the classifier reads the parts only when it names nothing of the whole.

#include <array>
#include <optional>

#include <opencv2/core.hpp>

namespace fovea::ops {

// The two parts of one connected region (CV_8UC1, non-zero = region) on either side of its cut,
// each a mask of the region's size (0/255); nullopt when the region has no such pair of notches.
std::optional<std::array<cv::Mat, 2>> cut_at_notches(const cv::Mat& region, double min_depth);

}  // namespace fovea::ops
