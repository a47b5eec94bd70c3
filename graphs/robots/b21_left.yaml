%YAML:1.0
---
# B21 left camera: intrinsics and distortion as cv::calibrateCamera writes them (pixels).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 540.0, 0., 319.5, 0., 540.0, 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.06, 0.012, 0., 0., 0. ]
