#!/usr/bin/env python3
"""Draws the plots of an `icvk study` directory from its results.json (PNG and SVG beside).

Per scene:
  <scene>-error-vs-time            relative RMSE of the image vs wall time, log-log: every run a marker, a
                                   line through each method's Pareto frontier (best error at each time)
  <scene>-indirect-error-vs-time   the same for the indirect light (what the cache computes)
  <scene>-error-vs-records         cache methods: indirect relative RMSE vs record count
  <scene>-time-per-pass            GPU time per pass of every run, stacked bars

`icvk study` runs this itself; run it by hand to redraw: python3 scripts/study_plots.py DIR
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = "os^vD<>ph*"


def slug(name):
    return "".join(c if c.isalnum() or c in "-_" else "-" for c in name)


def methods_in(runs):
    seen = []
    for r in runs:
        if r["method"] not in seen:
            seen.append(r["method"])
    return seen


def save(fig, out_dir, name):
    os.makedirs(os.path.join(out_dir, "plots"), exist_ok=True)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, "plots", f"{name}.{ext}"), dpi=110, bbox_inches="tight")
    plt.close(fig)


def log_log_axes(ax, xlabel, ylabel, title):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def pareto(points):
    """The (time, error) points no faster point beats: the best error at each time."""
    front = []
    for t, e in sorted(points):
        if not front or e < front[-1][1]:
            front.append((t, e))
    return front


def error_vs_time(scene, out_dir, key, title, name):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for i, m in enumerate(methods_in(scene["runs"])):
        runs = [r for r in scene["runs"] if r["method"] == m and r[key] > 0]
        if not runs:
            continue
        # Every run is a marker (budget runs hollow); the line is the method's Pareto frontier:
        # the best error its knobs bought at each time (ladder and budget runs together).
        ladder = [r for r in runs if r["knob"] != "budget"]
        budget = [r for r in runs if r["knob"] == "budget"]
        marker = MARKERS[i % len(MARKERS)]
        front = pareto([(r["wall_ms"] / 1e3, 100 * r[key]) for r in runs])
        line = ax.plot([t for t, _ in front], [e for _, e in front], label=runs[0]["label"],
                       color="black" if m == "pt" else None, linewidth=2.2 if m == "pt" else 1.2)[0]
        ax.plot([r["wall_ms"] / 1e3 for r in ladder], [100 * r[key] for r in ladder], linestyle="none",
                marker=marker, color=line.get_color())
        if budget:
            ax.plot([r["wall_ms"] / 1e3 for r in budget], [100 * r[key] for r in budget], linestyle="none",
                    marker=marker, markerfacecolor="none", color=line.get_color())
    log_log_axes(ax, "wall time per render (s, warm pipelines)", "relative RMSE (%)",
                 f"{scene['name']} {scene['width']}x{scene['height']}: {title}")
    ax.text(0.01, 0.01, "lines: each method's Pareto frontier; hollow markers: record-budget runs",
            transform=ax.transAxes, fontsize=7, alpha=0.7, ha="left", va="bottom")
    save(fig, out_dir, f"{slug(scene['name'])}-{name}")


def error_vs_records(scene, out_dir):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for i, m in enumerate(methods_in(scene["runs"])):
        runs = sorted((r for r in scene["runs"] if r["method"] == m and r["family"] == "cache" and r["records"] > 0),
                      key=lambda r: r["records"])
        if not runs:
            continue
        ax.plot([r["records"] for r in runs], [100 * r["indirect_error"] for r in runs], marker=MARKERS[i % len(MARKERS)],
                label=runs[0]["label"], linewidth=1.2)
    log_log_axes(ax, "records", "relative RMSE of the indirect light (%)", f"{scene['name']}: error vs record count")
    save(fig, out_dir, f"{slug(scene['name'])}-error-vs-records")


def time_per_pass(scene, out_dir):
    runs = scene["runs"]
    names = []
    for r in runs:
        for p in r["passes"]:
            if p["name"] not in names:
                names.append(p["name"])
    labels = [f"{r['method']} {r['knob']} {r['value']:g}" for r in runs]
    fig, ax = plt.subplots(figsize=(max(7.5, 0.28 * len(runs)), 5))
    bottom = [0.0] * len(runs)
    for n in names:
        ms = [next((p["ms"] for p in r["passes"] if p["name"] == n), 0.0) / 1e3 for r in runs]
        ax.bar(range(len(runs)), ms, bottom=bottom, label=n)
        bottom = [b + m for b, m in zip(bottom, ms)]
    ax.set_xticks(range(len(runs)))
    ax.set_xticklabels(labels, rotation=90, fontsize=6)
    ax.set_ylabel("GPU time (s, from timestamps)")
    ax.set_title(f"{scene['name']}: GPU time per pass")
    ax.legend(fontsize=7)
    save(fig, out_dir, f"{slug(scene['name'])}-time-per-pass")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: study_plots.py STUDY_DIR")
    out_dir = sys.argv[1]
    path = os.path.join(out_dir, "results.json")
    try:
        with open(path) as f:
            results = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"{path}: {e}")
    for scene in results["scenes"]:
        if not scene["runs"]:
            continue
        error_vs_time(scene, out_dir, "error", "image", "error-vs-time")
        error_vs_time(scene, out_dir, "indirect_error", "indirect light", "indirect-error-vs-time")
        error_vs_records(scene, out_dir)
        time_per_pass(scene, out_dir)


if __name__ == "__main__":
    main()
