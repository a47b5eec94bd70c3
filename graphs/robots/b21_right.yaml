%YAML:1.0
---
# B21 right camera: intrinsics and distortion as cv::calibrateCamera writes them (pixels).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 538.5, 0., 321.0, 0., 538.5, 240.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.058, 0.011, 0.0004, -0.0002, 0. ]
