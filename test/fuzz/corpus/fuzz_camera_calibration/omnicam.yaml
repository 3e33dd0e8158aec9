# Omnidirectional camera: a 640x480 camera looking up into a hyperbolic
# mirror (as on the second paper's Elektron), in the unified sphere model
# (Geyer & Daniilidis 2000; Mei & Rives 2007) - the model of Mei's
# omnidirectional calibration toolbox and OpenCV's cv::omnidir.
#
# Frames (tag_amcl/camera/omni_camera_model.h): omnicam_link at the mirror's
# focus, axes as base_link (x forward, y left, z up = the mirror axis). The
# image is the view from above: forward is +u (right), left is -v (up); a
# world point at azimuth a (counter-clockwise from x) lies on the radial line
# at atan2(cy - v, u - cx) = a. Vertical world lines are radial image lines.
#
# With these numbers the horizon is the circle r = gamma / xi = 170 px,
# r_max = 230 px sees 15 deg above it (the mirror rim), r_min = 40 px sees
# 62 deg below it (inside is the camera's own reflection).
camera_name: omnicam
model: unified
image_width: 640
image_height: 480
xi: 0.9                 # mirror parameter of the unified model
gamma: [153.0, 153.0]   # generalised focal lengths (px)
center: [320.0, 240.0]  # the mirror axis in the image (px)
distortion: [0.0, 0.0, 0.0, 0.0]   # k1, k2, p1, p2 of the unit-plane point
annulus: {r_min: 40.0, r_max: 230.0}   # px around the centre
# The mirror and lens the model came from: xi = d / sqrt(d^2 + 4p^2) and
# gamma = f * 2p / sqrt(d^2 + 4p^2) (Mei & Rives, table 1), checked on load.
mirror:
  type: hyperbolic
  foci_distance: 0.06        # m, d
  latus_rectum: 0.05813      # m, 4p
  camera_focal_length: 351.2 # px, f of the camera behind the mirror
