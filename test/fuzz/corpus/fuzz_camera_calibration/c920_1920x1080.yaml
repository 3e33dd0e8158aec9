# Logitech C920 at 1920x1080: the 1280x720 calibration scaled by 1.5 (the
# C920 scales, it does not crop, between these modes), principal point
# moved with OpenCV's pixel-centre convention: c' = (c + 0.5) * 1.5 - 0.5.
image_width: 1920
image_height: 1080
camera_name: c920
camera_matrix:
  rows: 3
  cols: 3
  data: [1359.0, 0.0, 962.8, 0.0, 1357.95, 543.85, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.092, -0.201, 0.0006, -0.0009, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [1359.0, 0.0, 962.8, 0.0, 0.0, 1357.95, 543.85, 0.0, 0.0, 0.0, 1.0, 0.0]
