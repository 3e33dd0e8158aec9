"""Offline helpers for evaluating tag_amcl runs (scoring, plotting).

Kept free of ROS so the tools run on any machine with numpy and matplotlib.
"""


class InputFileError(ValueError):
    """An input file is missing or malformed; the CLIs turn it into exit code 2."""
