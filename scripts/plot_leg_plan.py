#!/usr/bin/python3
"""Draws leg_plan's CSV as the paper's figures.

  plot_leg_plan.py CSV PREFIX [--title TITLE]

writes PREFIX_path.png (the path as in Iijima, Kanayama & Yuta's Fig. 5: transient parts drawn
apart from steady ones, an arrow where each motion command starts, equal axes in metres) and
PREFIX_speeds.png (the right and left wheel speeds VR and VL over time as in Fig. 6, with the
command starts marked). The CSV columns are t,x,y,theta,vr,vl,command_id,phase as leg_plan
--csv writes them. Called by leg_plan --plot; needs python3-matplotlib only.
"""

import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STEADY = dict(color="tab:blue", linestyle="-", linewidth=2.0)
TRANSIENT = dict(color="tab:red", linestyle="--", linewidth=2.0)


def read_rows(path):
    rows = []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        expected = ["t", "x", "y", "theta", "vr", "vl", "command_id", "phase"]
        if reader.fieldnames != expected:
            sys.exit("%s: expected the columns %s, got %s" % (path, ",".join(expected),
                                                             reader.fieldnames))
        for r in reader:
            rows.append(dict(t=float(r["t"]), x=float(r["x"]), y=float(r["y"]),
                             theta=float(r["theta"]), vr=float(r["vr"]), vl=float(r["vl"]),
                             id=int(r["command_id"]), transient=r["phase"] == "transient"))
    if not rows:
        sys.exit("%s: no rows" % path)
    return rows


def runs(rows):
    """Maximal runs of consecutive rows of one phase; each run starts at the previous run's last
    row so that the drawn path has no gaps."""
    out = []
    start = 0
    for i in range(1, len(rows) + 1):
        if i == len(rows) or rows[i]["transient"] != rows[start]["transient"]:
            first = max(start - 1, 0)
            out.append((rows[start]["transient"], rows[first:i]))
            start = i
    return out


def command_starts(rows):
    """The first row of each motion command (the command id changes to a new, non-zero id)."""
    starts = []
    previous = 0
    for r in rows:
        if r["id"] != previous and r["id"] != 0:
            starts.append(r)
        previous = r["id"]
    return starts


def plot_path(rows, prefix, title):
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    labelled = set()
    for transient, part in runs(rows):
        style = TRANSIENT if transient else STEADY
        label = "transient (wheels accelerating)" if transient else "steady (CNS)"
        ax.plot([r["x"] for r in part], [r["y"] for r in part],
                label=None if label in labelled else label, **style)
        labelled.add(label)

    xs = [r["x"] for r in rows]
    ys = [r["y"] for r in rows]
    travelled = max(max(xs) - min(xs), max(ys) - min(ys))
    extent = max(travelled, 0.4)
    length = 0.07 * extent
    if travelled < 1e-3:
        # A spin in place (paper Fig. 9): show the heading turning, as a fan of thin arrows.
        step = max(1, len(rows) // 16)
        for r in rows[::step] + [rows[-1]]:
            ax.annotate("", xy=(r["x"] + 2.5 * length * math.cos(r["theta"]),
                                r["y"] + 2.5 * length * math.sin(r["theta"])),
                        xytext=(r["x"], r["y"]),
                        arrowprops=dict(arrowstyle="-|>", color="tab:gray", lw=0.8))
        ax.plot([], [], color="tab:gray", label="heading during the spin")
    starts = command_starts(rows)
    for r in starts:
        dx, dy = length * math.cos(r["theta"]), length * math.sin(r["theta"])
        ax.annotate("", xy=(r["x"] + dx, r["y"] + dy), xytext=(r["x"], r["y"]),
                    arrowprops=dict(arrowstyle="-|>", color="black", lw=1.5,
                                    mutation_scale=16))
        # Label beside the arrow, on its left.
        lx = r["x"] + 0.5 * dx - 0.45 * dy
        ly = r["y"] + 0.5 * dy + 0.45 * dx
        ax.text(lx, ly, "#%d" % r["id"], fontsize=9, ha="center", va="center")
    ax.plot([], [], color="black", marker=r"$\rightarrow$", linestyle="none", markersize=12,
            label="start of a command (heading)")
    end = rows[-1]
    ax.plot([rows[0]["x"]], [rows[0]["y"]], "o", color="gray", label="start")
    ax.plot([end["x"]], [end["y"]], "s", color="black", label="end")

    # Equal axes with a margin, at least 0.4 m wide so that a spin in place is visible.
    cx, cy = 0.5 * (max(xs) + min(xs)), 0.5 * (max(ys) + min(ys))
    half = 0.5 * extent * 1.15
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, fontsize=8)
    ax.set_title("%s: path (cf. paper Fig. 5)" % title if title else "path (cf. paper Fig. 5)")
    fig.savefig(prefix + "_path.png", dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_speeds(rows, prefix, title):
    fig, ax = plt.subplots(figsize=(8.5, 4.8))
    t = [r["t"] for r in rows]
    # VL dashed over a wider VR, so that both show where they are equal (going straight).
    ax.plot(t, [r["vr"] for r in rows], color="tab:red", linewidth=3.0, label="VR (right wheel)")
    ax.plot(t, [r["vl"] for r in rows], color="tab:blue", linewidth=1.8, linestyle="--",
            label="VL (left wheel)")
    ax.plot(t, [0.5 * (r["vr"] + r["vl"]) for r in rows], color="gray", linewidth=1.0,
            linestyle=":", label="centre speed")
    shaded = False
    for transient, part in runs(rows):
        if transient and len(part) > 1:
            ax.axvspan(part[0]["t"], part[-1]["t"], color="tab:orange", alpha=0.12,
                       label=None if shaded else "transient")
            shaded = True
    top = max(max(r["vr"] for r in rows), max(r["vl"] for r in rows), 0.0)
    bottom = min(min(r["vr"] for r in rows), min(r["vl"] for r in rows), 0.0)
    span = max(top - bottom, 0.1)
    for n, r in enumerate(command_starts(rows)):
        ax.axvline(r["t"], color="black", linestyle="--", linewidth=0.8,
                   label="start of a command" if n == 0 else None)
        ax.text(r["t"], top + 0.06 * span, " #%d" % r["id"], fontsize=9, ha="left", va="bottom")
    ax.set_ylim(bottom - 0.08 * span, top + 0.2 * span)
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("wheel speed [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=5, fontsize=8)
    ax.set_title("%s: wheel speeds (cf. paper Fig. 6)" % title if title
                 else "wheel speeds (cf. paper Fig. 6)")
    fig.savefig(prefix + "_speeds.png", dpi=110, bbox_inches="tight")
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("csv")
    parser.add_argument("prefix")
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    rows = read_rows(args.csv)
    plot_path(rows, args.prefix, args.title)
    plot_speeds(rows, args.prefix, args.title)


if __name__ == "__main__":
    main()
