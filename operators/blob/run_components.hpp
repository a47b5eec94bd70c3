#pragma once
// Connected components of a mask with their sizes, boxes and moment sums, found by runs: each
// row's runs of non-zero pixels are joined to the runs of the row above that touch them (4- or
// 8-connectivity) with a union-find over provisional labels, and every run adds its pixels' sums
// to its label in closed form (Σx over [s, e) = (s + e − 1)·n/2, Σx² by the square-pyramid
// formula). No label image is written and no pixel is visited twice: the cost grows with the
// mask's bytes (scanned 16 at a time) plus its runs: about 20 µs for a 640×480 mask of the
// segmentation benchmark, where connectedComponentsWithStats spends about 2 ms single-threaded,
// almost all of it on its per-pixel statistics (docs/object-recognition.md, figures). The sums
// are the exact integers a pass over a label image gives, so blob.extract's features do not
// change (tests/operators/blob_extract_test.cpp compares with connectedComponentsWithStats and
// cv::moments).

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace fovea::ops {

// One component: pixel count, bounding box [x0, x1) × [y0, y1), and the sums of x, y, x², xy, y²
// over its pixels (pixel centres at integer coordinates).
struct RunComponent {
  int64_t n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// One run of a component: pixels [s, e) of row y, of component `out[component]`.
struct ComponentRun {
  int y = 0, s = 0, e = 0;
  int component = 0;
};

// The components of the non-zero pixels of a CV_8UC1 mask, in no particular order.
// `connectivity` is 4 or 8. With `runs`, also every run, row by row, with its component: the
// blobs' outlines for what the sums cannot give (the foot, the convex hull).
void run_components(const cv::Mat& mask, int connectivity, std::vector<RunComponent>& out,
                    std::vector<ComponentRun>* runs = nullptr);

}  // namespace fovea::ops
