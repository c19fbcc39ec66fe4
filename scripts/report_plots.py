#!/usr/bin/env python3
"""Draws the plots of `bioforage report` from the data it computed.

usage: PYTHON report_plots.py DATA.json OUTDIR   (bioforage report runs it with --python PATH)

Campaign mode (DATA.json from a campaign report):

DATA.json is written by `bioforage report` (format bioforage-report-data/1): one group per arena
class x group size x memory (alpha and the LTM reading; "alphas" and "memories" list the memories
by their labels, each group's "memory"), with per-run improvements and rise times and the mean
and SEM curves of S(w) (both counts: whole cycles and single retrievals) and D(k). Writes into OUTDIR:
  fig3_improvement.png       Fig. 3 like: improvement of space per robot and of Rw time
  table4_specialisation.png  Table 4 like: S(w) mean and SEM against Rw windows
  table5_diversity.png       Table 5 like: D(k), STM alone against STM + LTM
  fig4_rise_time.png         Fig. 4 like: box plots of the rise time of D
(One run's pictures, thresholds.png and rw_time.png, are drawn in C++: app/report/run_charts.h.)
Faults mode (DATA.json is faults_data.json, format bioforage-faults-data/1, written by
`bioforage report` for a campaign with variant or fault axes): per run the Rw time of each cycle
and the cycle K of its fault. Writes into OUTDIR:
  faults_recovery.png        per arena x group size x fault, the Rw time against the cycle
                             relative to K (fault marked), mean and min..max over seeds per
                             mechanism; x marks the end of a run that stalled
Needs numpy and matplotlib (Debian's python3-numpy, python3-matplotlib: `scripts/deps plots`);
without them it says so and exits 3.
"""

import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    sys.stderr.write("report_plots.py: %s: the campaign report's figures need numpy and matplotlib "
                     "(Debian's python3-numpy and python3-matplotlib: scripts/deps plots)\n" % e)
    sys.exit(3)


def finite(values):
    return [v for v in values if v is not None and np.isfinite(v)]


def memory_label(memory):
    return memory.replace("alpha", "α")


def no_data(ax, text="no runs"):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="gray")


def groups_with(data, **keys):
    out = []
    for g in data["groups"]:
        if all(g[k] == v for k, v in keys.items()):
            out.append(g)
    return out


def fig3(data, out_dir):
    classes = data["classes"]
    robots = data["robots"]
    alphas = data["alphas"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    series = [(r, a) for r in robots for a in alphas]
    width = 0.8 / max(1, len(series))
    x = np.arange(len(classes))
    for ax, key, title in (
        (axes[0], "space_improvement", "(a) space per robot"),
        (axes[1], "rw_improvement", "(b) Rw time"),
    ):
        any_data = False
        for i, (r, a) in enumerate(series):
            means, sems = [], []
            for c in classes:
                g = groups_with(data, arena_class=c, robots=r, memory=a)
                # The mean and SEM the report computed (report.json; its markdown table's).
                m = g[0][key + "_mean"] if g else None
                m, s = (np.nan, 0.0) if m is None else (m, g[0][key + "_sem"])
                means.append(m)
                sems.append(s)
                any_data = any_data or np.isfinite(m)
            label = "%d robots" % r + ("" if len(alphas) == 1 else ", " + memory_label(a))
            xs = x + (i - (len(series) - 1) / 2) * width
            ax.bar(xs, np.nan_to_num(means), width, yerr=sems, capsize=3, label=label)
            for xi, m in zip(xs, means):
                if not np.isfinite(m):
                    ax.text(xi, 0.02, "n/a", ha="center", va="bottom", fontsize=6, color="gray",
                            rotation=90, transform=ax.get_xaxis_transform())
        ax.set_xticks(x)
        ax.set_xticklabels([c or "unclassified" for c in classes])
        ax.axhline(0, color="black", linewidth=0.8)
        ax.set_ylabel("improvement early → late (%)")
        ax.set_title(title)
        if not any_data:
            no_data(ax)
        ax.legend(fontsize=8)
    fig.suptitle("Improvement through learning (mean ± SEM over runs)")
    fig.tight_layout()
    path = os.path.join(out_dir, "fig3_improvement.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def curve_grid(data, out_dir, file_name, alphas, x_key, mean_key, sem_key, ylabel, title,
               ylim=None, dashed=None):
    """dashed: (mean_key, sem_key, name) of a second curve per memory, drawn dashed."""
    classes = data["classes"]
    robots = data["robots"]
    fig, axes = plt.subplots(len(classes), len(robots), figsize=(4.5 * len(robots),
                                                                 2.8 * len(classes)),
                             squeeze=False, sharey=True)
    for i, c in enumerate(classes):
        for j, r in enumerate(robots):
            ax = axes[i][j]
            drawn = False
            for n, a in enumerate(alphas):
                g = groups_with(data, arena_class=c, robots=r, memory=a)
                if not g or not g[0][x_key]:
                    continue
                x = np.array(g[0][x_key], dtype=float)
                m = np.array([np.nan if v is None else v for v in g[0][mean_key]], dtype=float)
                s = np.array([0.0 if v is None else v for v in g[0][sem_key]], dtype=float)
                colour = "C%d" % n  # the same colour for an alpha in every panel
                ax.plot(x, m, marker="." if len(x) <= 30 else None, color=colour,
                        label="%s (%d runs)" % (memory_label(a), g[0]["runs"]))
                ax.fill_between(x, m - s, m + s, alpha=0.25, color=colour)
                if dashed and g[0].get(dashed[0]):
                    m2 = np.array([np.nan if v is None else v for v in g[0][dashed[0]]],
                                  dtype=float)
                    s2 = np.array([0.0 if v is None else v for v in g[0][dashed[1]]],
                                  dtype=float)
                    ax.plot(x, m2, linestyle="--", color=colour)  # the title names it
                    ax.fill_between(x, m2 - s2, m2 + s2, alpha=0.12, color=colour)
                drawn = True
            if not drawn:
                no_data(ax)
            else:
                ax.legend(fontsize=7)
            if ylim:
                ax.set_ylim(*ylim)
            ax.set_title("%s, %d robots" % (c or "unclassified", r), fontsize=9)
            if i == len(classes) - 1:
                ax.set_xlabel("Rw")
            if j == 0:
                ax.set_ylabel(ylabel)
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(out_dir, file_name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig4(data, out_dir):
    robots = data["robots"]
    memories = data["memories"]
    labels, values = [], []
    for r in robots:
        for a in memories:
            rises = []
            for g in groups_with(data, robots=r, memory=a):
                rises.extend(finite(g["rise"]))
            labels.append("%d robots\n%s" % (r, memory_label(a)))
            values.append(rises)
    fig, ax = plt.subplots(figsize=(max(6, 1.8 * len(labels)), 4.2))
    positions = [i + 1 for i, v in enumerate(values) if v]
    if positions:
        ax.boxplot([v for v in values if v], positions=positions, sym="+")
    else:
        no_data(ax, "no run where D rose")
    for i, v in enumerate(values):
        if not v:
            ax.text(i + 1, 0.5, "no runs", ha="center", va="center", color="gray", fontsize=8,
                    transform=ax.get_xaxis_transform())
    ax.set_xticks(range(1, len(labels) + 1))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_xlim(0.5, len(labels) + 0.5)
    ax.set_ylabel("rise time of D (cycles)")
    ax.set_title("Rise time of the diversity index D (90 % of its range)")
    fig.tight_layout()
    path = os.path.join(out_dir, "fig4_rise_time.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def faults_recovery(data, out_dir):
    runs = data["runs"]
    panels = sorted({(r["arena"], r["robots"], r["fault"]) for r in runs},
                    key=lambda p: (p[0], p[1], p[2] != "none", p[2]))
    mechanisms = sorted({r["mechanism"] for r in runs})
    colours = {m: plt.cm.tab10(i % 10) for i, m in enumerate(mechanisms)}
    cols = min(4, max(1, len(panels)))
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (arena, robots, fault) in zip(axes.flat, panels):
        for m in mechanisms:
            group = [r for r in runs if (r["arena"], r["robots"], r["fault"], r["mechanism"])
                     == (arena, robots, fault, m)]
            if not group:
                continue
            k0 = max(r["fault_cycle"] for r in group)
            length = max(len(r["rw_time_s"]) for r in group)
            x = np.arange(1, length + 1) - k0
            table = np.full((len(group), length), np.nan)
            for i, r in enumerate(group):
                table[i, :len(r["rw_time_s"])] = r["rw_time_s"]
            with np.errstate(all="ignore"):
                mean = np.nanmean(table, axis=0)
                lo = np.nanmin(table, axis=0)
                hi = np.nanmax(table, axis=0)
            ax.plot(x, mean, color=colours[m], lw=1.2, label="%s (n=%d)" % (m, len(group)))
            ax.fill_between(x, lo, hi, color=colours[m], alpha=0.15, lw=0)
            for r in group:
                if r["stalled"]:
                    n = len(r["rw_time_s"])
                    ax.plot([n - k0], [r["rw_time_s"][-1] if n else 1.0], marker="x",
                            color=colours[m], ms=7)
        if fault != "none":
            ax.axvline(0, color="crimson", ls="--", lw=1)
            ax.text(0, 1.0, " fault", color="crimson", fontsize=8, va="top",
                    transform=ax.get_xaxis_transform())
        ax.set_yscale("log")
        ax.set_title("%s, %d robots, %s" % (arena, robots, fault), fontsize=9)
        ax.set_xlabel("Rw cycle - K (the fault's cycle)" if fault != "none" else "Rw cycle")
        ax.set_ylabel("Rw time (s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    fig.suptitle("Rw time against the cycle: mean and min..max over seeds; x: the run stalled",
                 fontsize=10)
    fig.tight_layout()
    path = os.path.join(out_dir, "faults_recovery.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        data = json.load(f)
    out_dir = argv[2]
    os.makedirs(out_dir, exist_ok=True)
    if data.get("format") == "bioforage-faults-data/1":
        print(faults_recovery(data, out_dir))
        return 0
    all_alphas = list(data["alphas"]) + [m for m in data["memories"] if m not in data["alphas"]]
    written = [
        fig3(data, out_dir),
        curve_grid(data, out_dir, "table4_specialisation.png", data["alphas"], "s_end", "s_mean",
                   "s_sem", "S(w)", "Specialisation index S(w), w = %d (mean ± SEM): "
                   "whole cycles (solid), single retrievals (dashed)" % data["window"],
                   ylim=(0, 1.05), dashed=("s_retrieval_mean", "s_retrieval_sem", "retrievals")),
        curve_grid(data, out_dir, "table5_diversity.png", all_alphas, "d_k", "d_mean", "d_sem",
                   "D(k)", "Diversity D(k), eq. 7 (mean ± SEM): STM alone against STM + LTM"),
        fig4(data, out_dir),
    ]
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
