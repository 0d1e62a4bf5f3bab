#!/usr/bin/python3
"""Heatmaps of a sweep: mean position error over the grid's two heatmap axes, one PNG per sequence.

Usage: /usr/bin/python3 python/plot_heatmaps.py SWEEP_DIR [--metric NAME]
Reads SWEEP_DIR/manifest.json (for the axes) and SWEEP_DIR/results.csv; writes
SWEEP_DIR/heatmaps/<sequence>.png. Failed or unfinished runs are blank cells. When other axes are
swept too, each cell shows the best value over them. Over several draws (SWEEP_DIR/cells.csv) a
cell shows its median, and the cells of the sequence's best set (the ones that cannot be told
from the best at 5 %) are outlined.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display in CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def axis_values(rows, key):
    """The distinct values of an axis in the order the manifest runs them, numerically sorted when they are numbers."""
    seen = []
    for row in rows:
        if row[key] not in seen:
            seen.append(row[key])
    try:
        return sorted(seen, key=float)
    except ValueError:
        return seen


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir")
    parser.add_argument("--metric", default="mean_position_error_pct")
    args = parser.parse_args()
    with open(os.path.join(args.sweep_dir, "manifest.json")) as f:
        manifest = json.load(f)
    axes = manifest.get("heatmap", [])
    if len(axes) != 2:
        print("plot_heatmaps: the grid names no heatmap axes; nothing to draw", file=sys.stderr)
        return 0
    with open(os.path.join(args.sweep_dir, "results.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    cells_file = os.path.join(args.sweep_dir, "cells.csv")
    over_draws = manifest.get("draws", 1) > 1 and os.path.exists(cells_file)
    if over_draws:  # one row per cell: its median over the draws stands for it
        with open(cells_file, newline="") as f:
            rows = [dict(r, status="ok" if r["metric_median"] not in ("", "inf") else "failed") for r in csv.DictReader(f)]
        for r in rows:
            r[args.metric] = r["metric_median"] if r["status"] == "ok" else ""
    out_dir = os.path.join(args.sweep_dir, "heatmaps")
    os.makedirs(out_dir, exist_ok=True)
    sequences = []
    for row in rows:
        if row["sequence"] not in sequences:
            sequences.append(row["sequence"])
    for sequence in sequences:
        mine = [r for r in rows if r["sequence"] == sequence]
        xs, ys = axis_values(mine, axes[0]), axis_values(mine, axes[1])
        grid = np.full((len(ys), len(xs)), np.nan)
        in_set = np.zeros((len(ys), len(xs)), dtype=bool)
        for r in mine:
            if over_draws and r["in_best_set"] == "true":
                in_set[ys.index(r[axes[1]]), xs.index(r[axes[0]])] = True
            if r["status"] != "ok" or not r[args.metric]:
                continue
            value = float(r[args.metric])
            i, j = ys.index(r[axes[1]]), xs.index(r[axes[0]])
            if math.isnan(grid[i, j]) or value < grid[i, j]:
                grid[i, j] = value
        fig, ax = plt.subplots(figsize=(1.2 + 1.1 * len(xs), 1.0 + 0.8 * len(ys)))
        image = ax.imshow(np.ma.masked_invalid(grid), cmap="viridis_r", origin="lower", aspect="auto")
        ax.set_xticks(range(len(xs)), xs)
        ax.set_yticks(range(len(ys)), ys)
        ax.set_xlabel(axes[0])
        ax.set_ylabel(axes[1])
        ax.set_title(sequence)
        for i in range(len(ys)):
            for j in range(len(xs)):
                text = "fail" if math.isnan(grid[i, j]) else f"{grid[i, j]:.2f}"
                ax.text(j, i, text, ha="center", va="center", color="w" if not math.isnan(grid[i, j]) else "k", fontsize=8)
                if in_set[i, j]:
                    ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="#d62728", linewidth=2.5))
        if over_draws:
            ax.set_title(f"{sequence}: medians over the draws, best set outlined", fontsize=9)
        fig.colorbar(image, ax=ax, label=args.metric)
        fig.tight_layout()
        path = os.path.join(out_dir, f"{sequence}.png")
        fig.savefig(path, dpi=100)
        plt.close(fig)
        print(f"plot_heatmaps: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
