# A station (machine) whose two tags are both seen in one image: its pose
# relative to the base frame measured from the tags' positions only, so a
# robot can still dock at a machine that was moved since the map was made.
# Station frame: origin at the midpoint of the two tags, x along the
# station's outward normal (towards the robot side), y along the baseline.
string station
int32[] tag_ids
geometry_msgs/Pose2D pose_in_base
# Covariance of (x, y, theta) of pose_in_base, row-major 3x3.
float64[9] covariance
