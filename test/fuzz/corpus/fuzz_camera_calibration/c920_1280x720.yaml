# Logitech C920 (HD Pro Webcam) at 1280x720, in the ROS camera_info YAML
# format that camera_calibration and camera_info_manager read and write.
# Values of a typical unit: 78 deg diagonal field of view (data sheet: f =
# 734 px / tan 39 deg = 907 px), the principal point a little off centre and
# the mild barrel-then-pincushion distortion C920s show. Calibrate your own
# camera (rosrun camera_calibration cameracalibrator.py) and replace this.
image_width: 1280
image_height: 720
camera_name: c920
camera_matrix:
  rows: 3
  cols: 3
  data: [906.0, 0.0, 641.7, 0.0, 905.3, 362.4, 0.0, 0.0, 1.0]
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
  data: [906.0, 0.0, 641.7, 0.0, 0.0, 905.3, 362.4, 0.0, 0.0, 0.0, 1.0, 0.0]
