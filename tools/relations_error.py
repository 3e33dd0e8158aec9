#!/usr/bin/env python3
"""Score a trajectory CSV against benchmark relations (Kümmerle et al. 2009).

Exit codes: 0 scored, 1 no relation could be matched to the trajectory,
2 missing or malformed input.
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.relations import DEFAULT_MAX_DT, load_relations, score  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("trajectory", help="CSV with header stamp,x,y,yaw[,...]")
    parser.add_argument("relations", help="benchmark .relations file")
    parser.add_argument("--max-dt", type=float, default=DEFAULT_MAX_DT,
                        help="max |pose stamp - relation stamp| in s (default %(default)s: "
                             "relations name scan stamps exactly)")
    parser.add_argument("--json", metavar="FILE", help="also write the numbers as JSON")
    return parser.parse_args()


def main():
    args = parse_args()
    prog = os.path.basename(sys.argv[0])
    try:
        trajectory = load_trajectory(args.trajectory)
        relations = load_relations(args.relations)
    except InputFileError as error:
        print(f"{prog}: error: {error}", file=sys.stderr)
        return 2

    result = score(*trajectory, relations, max_dt=args.max_dt)
    print(f"relations: scored {result.n_scored} of {result.n_total} (max_dt {args.max_dt:g})")
    if result.n_scored == 0:
        print(f"{prog}: error: no relation stamp lies within {args.max_dt:g} s of a "
              "trajectory stamp", file=sys.stderr)
        return 1

    summary = result.as_dict()
    print(f"translational error: {summary['trans_mean']:.4f} ± {summary['trans_std']:.4f} m "
          f"(max {summary['trans_max']:.4f} m)")
    print(f"rotational error: {summary['rot_mean_deg']:.3f} ± {summary['rot_std_deg']:.3f} deg "
          f"(max {summary['rot_max_deg']:.3f} deg)")
    if args.json:
        try:
            with open(args.json, "w") as json_file:
                json.dump(summary, json_file, indent=2)
                json_file.write("\n")
        except OSError as error:
            print(f"{prog}: error: {args.json}: cannot write ({error.strerror})", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
