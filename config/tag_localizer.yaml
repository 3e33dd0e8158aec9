# tag_localizer_node parameters (private namespace) for a C920 at 1280x720.
# Load with <rosparam file="$(find tag_amcl)/config/tag_localizer.yaml" command="load"/>
# and set ~tag_map to your tag map (config/tags/*.yaml).
global_frame_id: map
base_frame_id: base_link
image_transport: raw       # raw | compressed (<image>/compressed)
tf_timeout: 0.2            # s to wait for the camera mount at the image stamp
# Frames decoded per second of image time while tag_amcl_node tracks and
# wants no seed (its ~status); every frame otherwise. <= 0: every frame.
tracking_detection_rate: 2.0

# libapriltag detector (its own names and meanings). 1.5 / 0.8 instead of
# libapriltag's 2 / 0: measured on noisy C920 frames (docs/tags.md): the blur
# keeps the quad search from segmenting sensor noise (5 ms instead of 26 ms
# per 1280x720 frame) and 1.5 keeps far oblique tags.
quad_decimate: 1.5
quad_sigma: 0.8
nthreads: 2
refine_edges: true
decode_sharpening: 0.25
max_hamming: 0             # corrected bits accepted (0: none; 36h11 has 11-bit minimum distance)
min_decision_margin: 20.0
# Corners refined by aligning each decoded tag's pattern to the image
# (tags/tag_corner_refiner.h): 6x closer to the truth than libapriltag's
# on rendered frames, half the range error at 5 m, 0.2-0.3 ms per tag.
# A refused alignment keeps libapriltag's corners.
refine_corners: true
refine_min_edge_px: 12.0       # px, smaller tags are not refined
refine_min_correlation: 0.8    # pattern vs image, below: refused (hidden, smeared)
refine_max_corner_shift: 2.0   # px, a corner moving more: refused

# Pose solution and gating (tags/tag_solver_params.h).
max_range: 8.0             # m, tags farther away are not used
min_baseline: 0.2          # m, pairs closer than this in the map are not used
baseline_tolerance: 0.1    # m, observed vs map baseline of a pair
inlier_distance: 0.1       # m, RANSAC inlier residual (three or more tags)
max_reprojection_error: 2.0  # px RMS, worse tags are not trusted
# Position noise of one tag in base_link (docs/tags.md, "Noise model"):
# sigma = (base + per_m r + per_m2 r^2) (1 + incidence_gain (1 - cos incidence)).
# Fitted for a C920 at 1280x720 with 0.16 m tags; refit for another camera.
position_sigma_base: 0.00005
position_sigma_per_m: 0.0
position_sigma_per_m2: 0.0019
position_sigma_incidence_gain: 0.5
publish_markers: true
