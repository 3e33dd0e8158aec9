# Every AprilTag detected in one image (header: the image's stamp and
# camera frame) and what became of the frame's pose solution.
std_msgs/Header header
DetectedTag[] detections
# Solver used: "dual", "multi" or "" when no pose was computed.
string solver
bool seed_published
# Why no seed was published (fewer than two known tags, gating, ...); "" when one was.
string why_not
# s, wall time spent on this frame (decode, detection, solution), and the
# latency from the image stamp to the publication (ROS time).
float64 processing_time
float64 latency
