# One AprilTag detected in one camera image, as tag_localizer_node measured it.
int32 id
string family
# Station (machine) the tag belongs to in the tag map; "" when none or unknown.
string station
# libapriltag's decoding quality: bits corrected, and the decision margin.
int32 hamming
float32 decision_margin
# Corners in pixels of the raw (unrectified) image, (u, v) four times, in
# libapriltag's order (bottom-left, bottom-right, top-right, top-left of the
# tag as printed). The centre of pixel (u, v) is at integer (u, v), as in
# OpenCV and image_geometry.
float64[8] corners
# The corners were refined by aligning the tag's pattern to the image
# (~refine_corners); false: libapriltag's (refinement off or refused).
bool corners_refined
# Tag pose (frame: origin at the tag centre, x right, y up, z out of the
# printed face) in the camera's optical frame and in the base frame.
geometry_msgs/Pose pose_in_camera
geometry_msgs/Pose pose_in_base
# m, distance in the floor plane from the base frame's origin to the tag centre.
float64 range
# rad, angle between the tag's normal and the line of sight from the camera.
float64 incidence
# m, standard deviation of the tag centre's floor position given by the noise model.
float64 position_sigma
# In the tag map; used for the published seed; why not, when it was not.
bool known
bool used
string reason
