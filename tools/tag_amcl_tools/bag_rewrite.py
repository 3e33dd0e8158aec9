"""Copying a bag with some messages changed on the way (the synthetic clutter
and odometry corruption tools). Needs Debian's python3-rosbag."""

import os

from tag_amcl_tools import InputFileError


def rewrite_bag(input_path, output_path, change):
    """Writes every message of `input_path` to `output_path` in order, after
    `change(topic, msg)` (which edits msg in place). InputFileError names the
    bag when it is missing or unreadable."""
    import rosbag
    if not os.path.isfile(input_path):
        raise InputFileError(f"{input_path}: no such bag")
    try:
        inbag = rosbag.Bag(input_path)
    except Exception as e:  # rosbag raises its own exception types
        raise InputFileError(f"{input_path}: cannot read the bag: {e}")
    with inbag, rosbag.Bag(output_path, "w") as outbag:
        for topic, msg, t in inbag.read_messages():
            change(topic, msg)
            outbag.write(topic, msg, t)
