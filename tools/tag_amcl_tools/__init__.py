"""The offline tools' shared code; the scripts in tools/ are thin entry points on it.

Kept free of ROS (but bag_rewrite, which needs Debian's python3-rosbag) so the
tools run on any machine with numpy and matplotlib.

- paths:               the repository and the shared benchmark data
- programs:            where the built programs are ($TAG_AMCL_WS or build/.ws)
- benchmark_case:      a benchmark case's case.yaml (../shared/data/benchmark2d)
- trajectory:          stamp,x,y,yaw CSVs
- relations:           the relative-pose error of Kümmerle et al. 2009
- sim_run:             reading tag_amcl_sim_run's per-scan CSV, per-run timings
- sim_run_statistics:  the CSV as numpy columns: path-point, seed, kidnap and
                       false-alarm statistics (run_experiments)
- sim_runner:          tag_amcl_sim_run command lines, at most two at a time
- scenario:            what the experiments read from scenarios/*.yaml
- tag_map:             a tag map derived from a scenario's stations
- tables:              CSV and Markdown tables
- plots:               pyplot on Agg, a map_server map drawn under the paths
- experiment_figures:  the figures of run_experiments (paper Fig. 13-17)
- bag_rewrite:         copying a bag with some messages changed
"""


class InputFileError(ValueError):
    """An input file is missing or malformed; the CLIs turn it into exit code 2."""
