#pragma once
// Steady-state memory for the frame loop.
//
// glibc serves a block above its mmap threshold (128 KiB at start; a 640×480 image is 300 KiB
// grey, 900 KiB colour) with a fresh mmap and unmaps it on free, and trims the heap's top when
// much is free. Every node that makes a new image per frame then takes a page fault per 4 KiB
// page on first touch: on the combined person tracker that was a quarter of its time, and half of
// OpenCV's own Canny + distance transform (bench_hausdorff, docs/person-following-eval.md). Real-time
// practice (ROS 2's real-time guidelines, for one) is to keep freed memory in the process: after
// the first frames the same blocks come back without a fault. Memory use stays at its peak.

namespace fovea {

// Frame-sized blocks from the heap, and freed memory kept (mallopt: M_MMAP_THRESHOLD 32 MiB,
// M_TRIM_THRESHOLD 1 GiB). Process-wide: call once at the start of main(). A no-op where the C
// library is not glibc (and under sanitizers, whose allocators ignore it). Returns whether it took.
bool keep_freed_memory();

}  // namespace fovea
