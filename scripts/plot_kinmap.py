#!/usr/bin/env python3
"""Plots one horizontal slice of a kinematic map, from the CSV that `ctamp kinmap plot` writes
(columns x,y,z,reachable,gamma_min,gamma_max; one z layer). Left: the lower bound gamma_min;
right: the width gamma_max - gamma_min of the arc of feasible angles (2*pi: every angle).
Unreachable cells are left white.

usage: plot_kinmap.py SLICE.csv OUT.png [--title TITLE]
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("png")
    parser.add_argument("--title", default="")
    args = parser.parse_args()

    rows = []
    with open(args.csv, newline="") as f:
        for row in csv.DictReader(f):
            rows.append(row)
    if not rows:
        sys.exit("plot_kinmap.py: the slice is empty")
    xs = sorted({float(r["x"]) for r in rows})
    ys = sorted({float(r["y"]) for r in rows})
    xi = {x: i for i, x in enumerate(xs)}
    yi = {y: j for j, y in enumerate(ys)}
    nan = float("nan")
    lower = [[nan] * len(xs) for _ in ys]
    width = [[nan] * len(xs) for _ in ys]
    reachable = 0
    for r in rows:
        if r["reachable"] != "1":
            continue
        reachable += 1
        lo, hi = float(r["gamma_min"]), float(r["gamma_max"])
        lower[yi[float(r["y"])]][xi[float(r["x"])]] = lo
        width[yi[float(r["y"])]][xi[float(r["x"])]] = min(hi - lo, 2 * math.pi)

    step = xs[1] - xs[0] if len(xs) > 1 else 0.05
    extent = [xs[0] - step / 2, xs[-1] + step / 2, ys[0] - step / 2, ys[-1] + step / 2]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), constrained_layout=True)
    for ax, data, label, cmap in ((axes[0], lower, "gamma_min (rad)", "twilight"),
                                  (axes[1], width, "gamma_max - gamma_min (rad)", "viridis")):
        im = ax.imshow(data, origin="lower", extent=extent, cmap=cmap, interpolation="nearest")
        ax.set_xlabel("x (m, world)")
        ax.set_ylabel("y (m, world)")
        ax.set_aspect("equal")
        fig.colorbar(im, ax=ax, label=label)
    fig.suptitle(f"{args.title}  ({reachable} reachable cells)")
    fig.savefig(args.png, dpi=110)


if __name__ == "__main__":
    main()
