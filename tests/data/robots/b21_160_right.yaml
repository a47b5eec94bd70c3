%YAML:1.0
---
# B21 right camera at a quarter of its resolution (graphs/robots/b21_right.yaml scaled by 1/4).
image_width: 160
image_height: 120
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 134.625, 0., 79.875, 0., 134.625, 59.625, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.058, 0.011, 0.0004, -0.0002, 0. ]
