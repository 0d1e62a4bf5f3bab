#!/usr/bin/python3
"""Figures of one evaluated run, drawn from the series es computed (lib/eval/plot.hpp): it only draws.

Usage:
  /usr/bin/python3 python/plot_trajectory.py SERIES.json --out FIGURE.png   every panel in one figure
  /usr/bin/python3 python/plot_trajectory.py SERIES.json --out-dir DIR      trajectory.png, errors.png, relative.png
  /usr/bin/python3 python/plot_trajectory.py --runs RUN_DIR...              for each: RUN_DIR/plot.json ->
                                                                            figure.png and thumb.png (sweep pages)
The panels follow rpg_trajectory_evaluation: the aligned estimate over the ground truth from the top
(x-y) and the side (x-z) with the alignment window marked; position and yaw error over time with the
estimator's restarts marked; relative errors per segment length (fractions of the trajectory
length) as box plots, translation in % of the segment length and yaw in degrees.
"""
import argparse
import io
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display in CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

GT_COLOR = "0.25"
EST_COLOR = "tab:blue"
WINDOW_COLOR = "tab:orange"
RESTART_COLOR = "tab:red"


def title(series):
    """Sequence, our Table 1 figures, and the paper's proposed column when the catalog has it."""
    text = (f"{series['name']}: {series['mean_position_error_pct']:.2f} % position, "
            f"{series['mean_yaw_error_deg_per_m']:.3f} deg/m yaw")
    paper = series.get("paper")
    if paper:
        text += f"  (paper: {paper['position_pct']:.2f} %, {paper['yaw_deg_per_m']:.2f} deg/m)"
    return text


def window_label(series):
    window = series.get("window_s")
    if not window:
        return None
    return f"{series['align_method'].upper()} alignment window {window[0]:g}-{window[1]:g} s"


def broken(t, *values):
    """Values with NaN inserted where the stamps jump (a restart, a gap), so lines do not bridge them."""
    t = np.asarray(t, dtype=float)
    arrays = [np.asarray(v, dtype=float) for v in values]
    if len(t) < 3:
        return (t, *arrays)
    dt = np.diff(t)
    gaps = np.where(dt > 3 * np.median(dt))[0] + 1
    return (np.insert(t, gaps, np.nan), *[np.insert(a, gaps, np.nan) for a in arrays])


def draw_view(ax, series, a, b, labels):
    gt, est = series["groundtruth"], series["estimate"]
    ax.plot(gt[a], gt[b], color=GT_COLOR, lw=1.0, zorder=2, label="ground truth")
    window = series.get("window_s")
    if window:
        t = np.asarray(gt["t"])
        inside = (t >= window[0]) & (t <= window[1])
        ax.plot(np.where(inside, gt[a], np.nan), np.where(inside, gt[b], np.nan), color=WINDOW_COLOR, lw=4,
                alpha=0.45, solid_capstyle="butt", zorder=1, label=window_label(series))
    _, ea, eb = broken(est["t"], est[a], est[b])
    ax.plot(ea, eb, color=EST_COLOR, lw=1.0, zorder=3, label="estimate (aligned)")
    ax.plot(gt[a][:1], gt[b][:1], "o", color=GT_COLOR, ms=4)
    ax.set_xlabel(f"{labels[0]} [m]")
    ax.set_ylabel(f"{labels[1]} [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(ls="--", color="0.85")


def draw_trajectory(axes, series):
    top, side = axes
    draw_view(top, series, "x", "y", ("x", "y"))
    top.set_title("top view (x-y)")
    draw_view(side, series, "x", "z", ("x", "z"))
    side.set_title("side view (x-z)")
    top.legend(loc="best", fontsize=7)


def mark_time(ax, series, legend):
    window = series.get("window_s")
    if window:
        ax.axvspan(window[0], window[1], color=WINDOW_COLOR, alpha=0.15, label=window_label(series) if legend else None)
    for k, restart in enumerate(series.get("restarts", [])):
        ax.axvline(restart["t_s"], color=RESTART_COLOR, ls="--", lw=1,
                   label=f"restart ({len(series['restarts'])})" if legend and k == 0 else None)


def draw_errors(axes, series):
    position, yaw = axes
    errors = series["errors"]
    t, p, y = broken(errors["t"], errors["position_m"], errors["yaw_deg"])
    position.plot(t, p * 100.0, color=EST_COLOR, lw=1, label="position error")
    mark_time(position, series, legend=True)
    position.set_ylabel("position error [cm]")
    position.set_title(f"position error (mean {series['mean_position_error_pct']:.2f} % of "
                       f"{series['trajectory_length_m']:.1f} m)")
    yaw.plot(t, y, color=EST_COLOR, lw=1, label="|yaw error|")
    mark_time(yaw, series, legend=False)
    yaw.set_ylabel("|yaw error| [deg]")
    yaw.set_title(f"yaw error (mean {series['mean_yaw_error_deg_per_m']:.3f} deg/m)")
    for ax in axes:
        ax.set_xlabel("time after the first ground-truth pose [s]")
        ax.set_ylim(bottom=0)
        ax.grid(ls="--", color="0.85")
    position.legend(loc="upper left", fontsize=7)


def draw_relative(axes, series):
    translation, yaw = axes
    relative = [r for r in series["relative"] if r["translation_pct"]]
    labels = [f"{r['length_m']:.2f} m\n({100 * r['fraction']:.0f} %)" for r in relative]
    for ax, key, ylabel, name in ((translation, "translation_pct", "translation error [%]", "relative translation"),
                                  (yaw, "yaw_deg", "yaw error [deg]", "relative yaw")):
        if relative:
            ax.boxplot([r[key] for r in relative], labels=labels, showfliers=False, widths=0.5,
                       medianprops={"color": EST_COLOR}, boxprops={"color": EST_COLOR},
                       whiskerprops={"color": EST_COLOR}, capprops={"color": EST_COLOR})
        else:
            ax.text(0.5, 0.5, "trajectory too short for segments", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel("distance travelled (fraction of the trajectory length)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{name} error per segment length")
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(ls="--", color="0.85", axis="y")


def save(fig, path, dpi):
    """PNG with a 128-colour palette (Pillow, matplotlib's own image library): a quarter of the bytes
    of matplotlib's RGBA output, with no visible change to line plots."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    buffer.seek(0)
    Image.open(buffer).convert("RGB").quantize(colors=128).save(path, optimize=True)


def one_figure(series, path, dpi=80):
    fig, axes = plt.subplots(3, 2, figsize=(11, 12))
    draw_trajectory(axes[0], series)
    draw_errors(axes[1], series)
    draw_relative(axes[2], series)
    fig.suptitle(title(series), fontsize=11)
    fig.tight_layout()
    save(fig, path, dpi)


def figure_set(series, out_dir, dpi=80):
    for name, draw, size in (("trajectory", draw_trajectory, (11, 4.6)), ("errors", draw_errors, (11, 3.8)),
                             ("relative", draw_relative, (11, 4.0))):
        fig, axes = plt.subplots(1, 2, figsize=size)
        draw(axes, series)
        fig.suptitle(title(series), fontsize=10)
        fig.tight_layout()
        save(fig, os.path.join(out_dir, f"{name}.png"), dpi)


def thumbnail(series, path):
    """The top view alone, small: the sweep page's link to the full figure."""
    fig, ax = plt.subplots(figsize=(2.4, 2.4))
    draw_view(ax, series, "x", "y", ("x", "y"))
    ax.set_title(f"{series['mean_position_error_pct']:.2f} %, {series['mean_yaw_error_deg_per_m']:.3f} deg/m",
                 fontsize=7)
    ax.tick_params(labelsize=5)
    ax.xaxis.label.set_size(6)
    ax.yaxis.label.set_size(6)
    fig.tight_layout()
    save(fig, path, 60)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("series", nargs="?")
    parser.add_argument("--out")
    parser.add_argument("--out-dir")
    parser.add_argument("--runs", nargs="+", default=[])
    args = parser.parse_args()
    if args.runs:
        for run in args.runs:
            with open(os.path.join(run, "plot.json")) as f:
                series = json.load(f)
            one_figure(series, os.path.join(run, "figure.png"))
            thumbnail(series, os.path.join(run, "thumb.png"))
        return 0
    if not args.series or bool(args.out) == bool(args.out_dir):
        parser.error("give SERIES.json and one of --out FIGURE.png, --out-dir DIR (or --runs RUN_DIR...)")
    with open(args.series) as f:
        series = json.load(f)
    if args.out:
        one_figure(series, args.out)
    else:
        os.makedirs(args.out_dir, exist_ok=True)
        figure_set(series, args.out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
