# Stations seen in one image (header: the image's stamp, frame: base frame).
std_msgs/Header header
StationPose[] stations
