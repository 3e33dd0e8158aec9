# Every AprilTag detected in one image (header: the image's stamp and
# camera frame) and what became of the frame's pose solution.
std_msgs/Header header
TagDetection[] detections
# Solver used: "dual", "multi" or "" when no pose was computed.
string solver
bool seed_published
# Why no seed was published (fewer than two known tags, gating, ...); "" when one was.
string why_not
