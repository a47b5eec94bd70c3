%YAML:1.0
---
# B21 left camera at a quarter of its resolution (graphs/robots/b21_left.yaml: f and c scaled by 1/4
# about the pixel grid, the same normalised distortion).
image_width: 160
image_height: 120
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 135.0, 0., 79.5, 0., 135.0, 59.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.06, 0.012, 0., 0., 0. ]
