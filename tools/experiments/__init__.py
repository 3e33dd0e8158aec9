"""Pieces of tools/run_experiments.py: the first paper's experiments (§4.3:
factory and trap cases, Fig. 13-17) plus the kidnap and false-alarm runs, on
the simulator through tag_amcl_sim_run.

- scenario: path points, kidnap events and stations read from scenarios/*.yaml
- tagmap:   a tag map (config/tags/*.yaml) derived from a scenario's stations
- runner:   tag_amcl_sim_run command lines, at most two at a time
- analysis: the per-scan CSVs turned into path-point, seed, kidnap and
            false-alarm statistics
- report:   CSV and Markdown tables
- plots:    the PNG figures
"""
