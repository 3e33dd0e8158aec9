#!/usr/bin/env python3
"""Draw a trajectory CSV (and optionally a reference) over a map_server map.

The map is shown the way map_server thresholds it (free / unknown / occupied),
so a trajectory that runs through walls is easy to spot. Exit code 2 on a
missing or malformed input.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.plots import draw_map, load_map, pyplot  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402

plt = pyplot()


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
