#!/usr/bin/env python3
"""Draw a trajectory CSV (and optionally a reference) over a map_server map.

The map is shown the way map_server thresholds it (free / unknown / occupied),
so a trajectory that runs through walls is easy to spot. Exit code 2 on a
missing or malformed input.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402

FREE_GREY, UNKNOWN_GREY, OCCUPIED_GREY = 1.0, 0.8, 0.3
MAP_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")


def load_map(yaml_path):
    """Return (grey image in [0, 1], resolution, origin x, y, yaw) of a map_server map."""
    try:
        with open(yaml_path) as yaml_file:
            spec = yaml.safe_load(yaml_file)
    except OSError as error:
        raise InputFileError(f"{yaml_path}: cannot read ({error.strerror})") from error
    except yaml.YAMLError as error:
        raise InputFileError(f"{yaml_path}: not valid YAML") from error
    missing = [key for key in MAP_KEYS if not isinstance(spec, dict) or key not in spec]
    if missing:
        raise InputFileError(f"{yaml_path}: missing key(s) {', '.join(missing)}")
    try:
        resolution = float(spec["resolution"])
        origin_x, origin_y, origin_yaw = (float(value) for value in spec["origin"])
        occupied_thresh, free_thresh = float(spec["occupied_thresh"]), float(spec["free_thresh"])
    except (TypeError, ValueError) as error:
        raise InputFileError(f"{yaml_path}: resolution, origin [x, y, yaw] and "
                             "thresholds must be numbers") from error

    image_path = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), spec["image"])
    try:
        pixels = matplotlib.image.imread(image_path)
    except (OSError, ValueError) as error:
        raise InputFileError(f"{image_path}: cannot read map image ({error})") from error
    occupancy = _occupancy(pixels, bool(spec["negate"]))
    grey = np.full(occupancy.shape, UNKNOWN_GREY)
    grey[occupancy > occupied_thresh] = OCCUPIED_GREY
    grey[occupancy < free_thresh] = FREE_GREY
    return grey, resolution, origin_x, origin_y, origin_yaw


def _occupancy(pixels, negate):
    """Occupancy probability per pixel as map_server computes it (dark = occupied)."""
    if np.issubdtype(pixels.dtype, np.integer):
        pixels = pixels / np.iinfo(pixels.dtype).max
    if pixels.ndim == 3:  # map_server averages the colour channels and ignores alpha
        pixels = pixels[..., :3].mean(axis=2)
    return pixels if negate else 1.0 - pixels


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("map", help="map_server YAML")
    parser.add_argument("trajectory", help="CSV with header stamp,x,y,yaw[,...]")
    parser.add_argument("--reference", metavar="CSV", help="reference trajectory to draw beneath")
    parser.add_argument("--output", metavar="PNG", required=True)
    parser.add_argument("--title", help="default: the trajectory's file name")
    parser.add_argument("--no-crop", action="store_true", help="show the whole map")
    parser.add_argument("--margin", type=float, default=2.0,
                        help="m around the trajectories when cropping (default %(default)s)")
    parser.add_argument("--dpi", type=int, default=150)
    return parser.parse_args()


def draw_map(axes, grey, resolution, origin_x, origin_y, origin_yaw):
    """The origin is the lower-left pixel's corner and the image's first row is the top."""
    height, width = grey.shape
    extent = (origin_x, origin_x + width * resolution, origin_y, origin_y + height * resolution)
    image = axes.imshow(grey, cmap="gray", vmin=0.0, vmax=1.0, origin="upper", extent=extent,
                        interpolation="nearest")
    if origin_yaw:
        rotation = matplotlib.transforms.Affine2D().rotate_around(origin_x, origin_y, origin_yaw)
        image.set_transform(rotation + axes.transData)
    return extent


def draw_trajectory(axes, trajectory, label, colour, line_width):
    axes.plot(trajectory.xs, trajectory.ys, color=colour, linewidth=line_width, label=label)


def main():
    args = parse_args()
    prog = os.path.basename(sys.argv[0])
    try:
        map_data = load_map(args.map)
        trajectory = load_trajectory(args.trajectory)
        reference = load_trajectory(args.reference) if args.reference else None
    except InputFileError as error:
        print(f"{prog}: error: {error}", file=sys.stderr)
        return 2

    figure, axes = plt.subplots(figsize=(12, 10))
    map_extent = draw_map(axes, *map_data)
    if reference is not None:
        draw_trajectory(axes, reference, f"reference ({os.path.basename(args.reference)})",
                        "tab:orange", 2.5)
    draw_trajectory(axes, trajectory, f"estimate ({os.path.basename(args.trajectory)})",
                    "tab:blue", 1.0)
    axes.plot(trajectory.xs[0], trajectory.ys[0], "o", color="tab:green", markersize=9,
              label="start")
    axes.plot(trajectory.xs[-1], trajectory.ys[-1], "s", color="tab:red", markersize=9,
              label="end")

    if args.no_crop:
        axes.set_xlim(map_extent[0], map_extent[1])
        axes.set_ylim(map_extent[2], map_extent[3])
    else:
        shown = [trajectory] + ([reference] if reference is not None else [])
        all_xs = np.concatenate([t.xs for t in shown])
        all_ys = np.concatenate([t.ys for t in shown])
        axes.set_xlim(all_xs.min() - args.margin, all_xs.max() + args.margin)
        axes.set_ylim(all_ys.min() - args.margin, all_ys.max() + args.margin)
    axes.set_aspect("equal", adjustable="box")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_title(args.title or os.path.basename(args.trajectory))
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")  # off the path
    try:
        figure.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    except OSError as error:
        print(f"{prog}: error: {args.output}: cannot write ({error.strerror})", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
