"""The figures of tools/run_experiments.py (matplotlib, Agg): paper Fig. 13-17, kidnaps, scan fit."""

import math
import os

import matplotlib
import numpy as np
import yaml

from tag_amcl_tools.plots import pyplot, save_figure

plt = pyplot()

COLORS = {"classic": "tab:red", "classic_prob": "tab:orange", "proposed": "tab:blue", "tracking": "tab:green"}
STATE_COLORS = {"UNINITIALIZED": "0.85", "GLOBAL": "tab:purple", "CONVERGING": "tab:olive",
                "TRACKING": "tab:green", "KIDNAPPED": "tab:red"}
DPI = 90


def _positive(v, floor=1e-6):
    return np.maximum(np.asarray(v, dtype=float), floor)


def variance_at_points(path, title, by_method, labels):
    """Fig. 14 / 17: particle variance in x and y at each path point."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, key, axis in ((axes[0], "var_x", "x"), (axes[1], "var_y", "y")):
        for m, rows in by_method.items():
            names = [r["point"] for r in rows]
            ax.plot(names, _positive([r[key] for r in rows]), "-o", color=COLORS.get(m), label=labels[m])
        ax.set_yscale("log")
        ax.set_xlabel("path point")
        ax.set_ylabel("particle variance in %s (m$^2$)" % axis)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    save_figure(fig, path, dpi=DPI)


def particles_at_points(path, title, by_method, labels):
    """Fig. 15: particles used at each path point."""
    fig, ax = plt.subplots(figsize=(8, 3.8))
    methods = list(by_method)
    width = 0.8 / max(1, len(methods))
    for k, m in enumerate(methods):
        rows = by_method[m]
        xs = np.arange(len(rows)) + (k - (len(methods) - 1) / 2) * width
        ax.bar(xs, [r["particles"] for r in rows], width, color=COLORS.get(m), label=labels[m])
    names = [r["point"] for r in by_method[methods[0]]]
    ax.set_xticks(np.arange(len(names)))
    ax.set_xticklabels(names)
    ax.set_xlabel("path point")
    ax.set_ylabel("particles")
    ax.set_ylim(0, 1.25 * max(r["particles"] for rows in by_method.values() for r in rows))
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", ncol=len(methods))
    ax.set_title(title)
    save_figure(fig, path, dpi=DPI)


def error_along_path(path, title, runs, labels, points):
    """Pose error over the run, path-point holds shaded."""
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
    for m, run in runs.items():
        axes[0].plot(run.t, _positive(run.err_xy, 1e-3), color=COLORS.get(m), lw=1.2, label=labels[m])
        axes[1].plot(run.t, np.degrees(run.err_yaw), color=COLORS.get(m), lw=1.2)
    for ax in axes:
        for name, t0, t1, _ in points:
            ax.axvspan(t0, t1, color="0.9", zorder=0)
    for name, t0, t1, _ in points:
        axes[0].text((t0 + t1) / 2, 1.02, name, transform=axes[0].get_xaxis_transform(), ha="center", fontsize=8)
    axes[0].set_yscale("log")
    axes[0].set_ylabel("position error (m)")
    axes[0].axhline(0.2, color="k", ls=":", lw=0.8)
    axes[1].set_yscale("symlog", linthresh=1.0)
    axes[1].set_ylim(0.0, 300.0)
    axes[1].set_ylabel("|yaw error| (deg)")
    axes[1].axhline(5.0, color="k", ls=":", lw=0.8)
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=8, loc="upper right")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(title, y=0.995)
    save_figure(fig, path, dpi=DPI)


def _map(map_yaml):
    with open(map_yaml) as f:
        meta = yaml.safe_load(f)
    pgm = os.path.join(os.path.dirname(map_yaml), meta["image"])
    with open(pgm, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    image = np.frombuffer(parts[4][-w * h:], dtype=np.uint8).reshape(h, w)
    res = float(meta["resolution"])
    ox, oy = meta["origin"][:2]
    return image, (ox, ox + w * res, oy, oy + h * res), res


def _free_box(image, extent, res, margin=1.0):
    """x0, x1, y0, y1 of the free cells plus a margin (image rows top-down)."""
    rows, cols = np.nonzero(image == 254)
    if not len(rows):
        return extent
    h = image.shape[0]
    x0, x1 = extent[0] + cols.min() * res - margin, extent[0] + (cols.max() + 1) * res + margin
    y0, y1 = extent[2] + (h - 1 - rows.max()) * res - margin, extent[2] + (h - rows.min()) * res + margin
    return (max(x0, extent[0]), min(x1, extent[1]), max(y0, extent[2]), min(y1, extent[3]))


def paths_on_map(path, title, map_yaml, runs, labels, points=(), tags=()):
    """The true path and each method's estimate on the map (in place of the
    paper's particle clouds of Fig. 13 / 16: the runs do not log particles)."""
    image, extent, res = _map(map_yaml)
    box = _free_box(image, extent, res)
    w, h = box[1] - box[0], box[3] - box[2]
    fig, ax = plt.subplots(figsize=(8, 8 * h / w + 1.4))
    ax.imshow(image, cmap="gray", extent=extent, vmin=0, vmax=255)
    any_run = next(iter(runs.values()))
    ax.plot(any_run.truth_x, any_run.truth_y, "k-", lw=2.5, alpha=0.5, label="truth")
    for m, run in runs.items():
        ok = run.has_estimate > 0
        ax.plot(run.x[ok], run.y[ok], ".", ms=4 if m == "classic_prob" else 1.5, color=COLORS.get(m),
                label=labels[m])
        i = len(run) - 1
        ax.annotate("", xy=(run.x[i] + 0.5 * math.cos(run.yaw[i]), run.y[i] + 0.5 * math.sin(run.yaw[i])),
                    xytext=(run.x[i], run.y[i]), arrowprops=dict(arrowstyle="->", color=COLORS.get(m), lw=2))
    i = len(any_run) - 1
    ax.annotate("", xy=(any_run.truth_x[i] + 0.5 * math.cos(any_run.truth_yaw[i]),
                        any_run.truth_y[i] + 0.5 * math.sin(any_run.truth_yaw[i])),
                xytext=(any_run.truth_x[i], any_run.truth_y[i]), arrowprops=dict(arrowstyle="->", color="k", lw=2))
    for name, t0, t1, (x, y, yaw) in points:
        ax.annotate(name, (x, y), xytext=(4, 4), textcoords="offset points", fontsize=8)
    for tx, ty in tags:
        ax.plot(tx, ty, "s", color="tab:cyan", ms=4)
    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, markerscale=4)
    ax.set_title(title)
    save_figure(fig, path, dpi=DPI)


def final_errors(path, title, outcomes, labels):
    """Final position vs yaw error of every seed (the trap's twin is at 180 deg)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    markers = {"classic": "x", "classic_prob": "+", "proposed": "o"}
    for m, rows in outcomes.items():
        ok = sum(1 for r in rows if r["success"])
        ax.scatter([max(r["err_xy"], 1e-3) for r in rows], [max(r["err_yaw_deg"], 1e-2) for r in rows],
                   marker=markers.get(m, "o"), color=COLORS.get(m), s=40, facecolors="none" if m == "proposed" else None,
                   label="%s: %d/%d" % (labels[m], ok, len(rows)))
    ax.axvline(0.2, color="k", ls=":", lw=0.8)
    ax.axhline(5.0, color="k", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(0.01, max([1.0] + [2 * r["err_xy"] for rows in outcomes.values() for r in rows
                                   if r["err_xy"] == r["err_xy"]]))
    ax.set_xlabel("final position error (m)")
    ax.set_ylabel("final |yaw error| (deg)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="center right")
    ax.set_title(title)
    save_figure(fig, path, dpi=DPI)


def kidnap_timeline(path, title, run, kidnap_times):
    """Error and localization state over a run with kidnaps."""
    fig, (ax, axs) = plt.subplots(2, 1, figsize=(10, 4.6), sharex=True, gridspec_kw={"height_ratios": [4, 1]})
    ax.plot(run.t, _positive(run.err_xy, 1e-3), color="tab:blue", lw=1.2, label="position error")
    for k, tk in enumerate(kidnap_times):
        for a in (ax, axs):
            a.axvline(tk, color="k", ls="--", lw=0.8)
        ax.text(tk + 0.3, 0.96, "K%d" % (k + 1), transform=ax.get_xaxis_transform(), ha="left", va="top", fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel("position error (m)")
    ax.grid(True, which="both", alpha=0.3)
    states = list(run.state)
    start = 0
    for i in range(1, len(states) + 1):
        if i == len(states) or states[i] != states[start]:
            t1 = run.t[i] if i < len(states) else run.t[-1]
            axs.axvspan(run.t[start], t1, color=STATE_COLORS.get(states[start], "0.5"))
            start = i
    handles = [matplotlib.patches.Patch(color=c, label=s) for s, c in STATE_COLORS.items() if s in set(states)]
    axs.legend(handles=handles, fontsize=7, ncol=len(handles), loc="upper center", bbox_to_anchor=(0.5, -0.6))
    axs.set_yticks([])
    axs.set_xlabel("t (s)")
    ax.set_title(title)
    save_figure(fig, path, dpi=DPI)


def scan_fit_distribution(path, title, nominal_fits, kidnapped_fits, threshold, suggested=None):
    """Scan fit per update: nominal tracking vs right after a kidnap (until detected)."""
    fig, ax = plt.subplots(figsize=(7, 3.8))
    bins = np.linspace(0, 1, 41)
    if len(nominal_fits):
        ax.hist(nominal_fits, bins=bins, density=True, alpha=0.6, color="tab:green",
                label="nominal tracking (%d updates)" % len(nominal_fits))
    if len(kidnapped_fits):
        ax.hist(kidnapped_fits, bins=bins, density=True, alpha=0.6, color="tab:red",
                label="after a kidnap, before KIDNAPPED (%d)" % len(kidnapped_fits))
    ax.axvline(threshold, color="k", ls="--", lw=1,
               label="legacy kidnap_min_scan_fit = %g (off by default since issue 12)" % threshold)
    if suggested is not None and abs(suggested - threshold) > 1e-9:
        ax.axvline(suggested, color="tab:purple", ls=":", lw=1.5, label="%g (midpoint of the margin)" % suggested)
    ax.set_yscale("log")
    ax.set_xlabel("scan fit (fraction of beams within kidnap_scan_fit_distance)")
    ax.set_ylabel("density")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(title)
    save_figure(fig, path, dpi=DPI)
