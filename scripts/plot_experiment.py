#!/usr/bin/env python3
"""Plots of `ctamp experiment` output, in the style of Figs. 15-21 of Lagriffoul et al.

Usage: plot_experiment.py DIR

DIR/runs.csv (an experiment of section VIII-B) gives DIR/experiment.png: two panels, the
configurations explored and the search time per run, runs sorted by the configurations DFS
explored (ties by DFS time), every algorithm run, log scales; and DIR/configs.png, DIR/time.png
with one panel each. DIR/filter_scaling.csv (section VIII-A) gives DIR/filter_scaling.png:
filtering time per domain against the number of variables, one curve per task.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"dfs": dict(color="tab:red", marker="o", label="DFS"),
         "saf-paper": dict(color="tab:green", marker="s", label="SAF-paper"),
         "saf": dict(color="tab:blue", marker="^", label="SAF")}


def read_runs(path):
    runs = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            runs.setdefault(row["algorithm"], {})[int(row["run"])] = row
    return runs


def order(runs):
    key = "dfs" if "dfs" in runs else next(iter(runs))
    base = runs[key]
    return sorted(base, key=lambda r: (int(base[r]["configs"]), float(base[r]["time_s"]), r))


def title(directory):
    summary = os.path.join(directory, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            s = json.load(f)
        return "Experiment {} ({}), {} runs, seed {}".format(
            s["paper_experiment"], s["experiment"], s["runs"], s["seed"])
    return os.path.basename(os.path.abspath(directory))


def panel(ax, runs, ids, field, ylabel, floor):
    for algo, rows in runs.items():
        xs = list(range(1, len(ids) + 1))
        # Zero configurations (rejected before any search) cannot sit on a log axis: they are
        # drawn at `floor` with a hollow marker.
        ys = [max(float(rows[r][field]), floor) for r in ids]
        zero = [float(rows[r][field]) <= 0 for r in ids]
        st = STYLE.get(algo, dict(marker="s", label=algo))
        ax.plot(xs, ys, linestyle="-", linewidth=0.8, markersize=3.5, color=st.get("color"),
                marker=st["marker"], label=st["label"])
        zx = [x for x, z in zip(xs, zero) if z]
        if zx:
            ax.plot(zx, [floor] * len(zx), linestyle="none", marker=st["marker"],
                    markerfacecolor="white", color=st.get("color"), markersize=5,
                    label="{}: none explored".format(st["label"]))
    ax.set_yscale("log")
    ax.set_xlabel("runs, sorted by DFS #config")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)


def plot_runs(directory):
    runs = read_runs(os.path.join(directory, "runs.csv"))
    ids = order(runs)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    panel(axes[0], runs, ids, "configs", "#config", 0.5)
    panel(axes[1], runs, ids, "time_s", "time (s)", 1e-3)
    fig.suptitle(title(directory))
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "experiment.png"), dpi=110)
    plt.close(fig)
    for field, ylabel, floor, name in (("configs", "#config", 0.5, "configs.png"),
                                       ("time_s", "time (s)", 1e-3, "time.png")):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        panel(ax, runs, ids, field, ylabel, floor)
        ax.set_title(title(directory), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(directory, name), dpi=110)
        plt.close(fig)


def plot_scaling(directory):
    series = {}
    with open(os.path.join(directory, "filter_scaling.csv"), newline="") as f:
        for row in csv.DictReader(f):
            series.setdefault(row["task"], []).append(
                (int(row["num_variables"]), float(row["filter_ms"]), int(row["num_actions"])))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for task, points in series.items():
        points.sort()
        ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=task)
        for n, t, a in points:
            ax.annotate(str(a), (n, t), textcoords="offset points", xytext=(3, 3), fontsize=7)
    ax.set_xlabel("number of variables")
    ax.set_ylabel("filtering time per domain (ms)")
    ax.set_title("Filtering time vs variables (labels: actions), cf. Fig. 15", fontsize=9)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "filter_scaling.png"), dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    directory = argv[1]
    done = False
    if os.path.exists(os.path.join(directory, "runs.csv")):
        plot_runs(directory)
        done = True
    if os.path.exists(os.path.join(directory, "filter_scaling.csv")):
        plot_scaling(directory)
        done = True
    if not done:
        sys.stderr.write("plot_experiment.py: no runs.csv or filter_scaling.csv in %s\n" % directory)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
