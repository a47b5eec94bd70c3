#pragma once
// The convex hull of a blob's pixels and the deepest notch of its outline under it (blob.extract's
// `solidity` and `notch`).
//
// The hull is that of the pixels taken as unit squares: of the outer corners of each row's
// leftmost and rightmost pixel. The outline is read from its four sides: each row's outer ends
// (looking left and right) and each column's top and bottom pixel edge (looking up and down).
// That sees the notches between two overlapping objects (where one's top meets the other's side)
// but not the holes inside a blob (a trashcan's dark rim band), which are no notches of its shape.
// A point's depth is its distance from the hull edge it faces: the edge a ray from it leaves the
// hull through, in the direction it was read from (the bridge over its notch, as a convexity
// defect's depth is measured; not the nearest edge, which for a thin shape is the far side).

#include <array>
#include <vector>

#include "operators/blob/run_components.hpp"

namespace fovea::ops {

struct HullShape {
  double area = 0;   // pixels² of the convex hull
  double notch = 0;  // pixels from the hull edge it faces to the deepest outline point
};

// `runs`: the runs of one component, row by row; `box`: its [x, y, w, h] in the runs' coordinates.
HullShape hull_shape(const std::vector<const ComponentRun*>& runs, const std::array<int, 4>& box);

}  // namespace fovea::ops
