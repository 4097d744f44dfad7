#!/usr/bin/env python3
"""Precision at a year's offsets (bench/README.md "Year offsets"): each of the paper's sequences
(config/sequences/*.leg) through leg_plan fresh and from a year (engine time 3.2e7 s, SS 1.6e7 m,
DD 1e7 rad); every reply's relative values compared with the fresh run's. Prints a markdown table
of the worst difference of each quantity over all the sequences, for leg_plan and, with
--baseline, for a second leg_plan built from other code, side by side.

usage: year_offsets.py LEG_PLAN [--baseline LEG_PLAN] [--sequences DIR]
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys

YEAR = ["--start-time", "3.2e7", "--start-ss", "1.6e7", "--start-dd", "1e7"]
START_SS, START_DD, START_T = 1.6e7, 1e7, 3.2e7
QUANTITIES = ["t", "ss", "dd", "x", "y", "xxo", "yyo", "ddo", "sso", "vr", "vl", "signal"]
# Below this wheel speed an event's instant is ill-conditioned (a value reached at rest).
REST_SPEED = 1e-3


def run(leg_plan, path, extra):
    out = subprocess.run([leg_plan, "--file", path] + extra, capture_output=True, text=True,
                         timeout=600)
    if out.returncode != 0:
        sys.exit("%s --file %s %s: exit %d: %s" % (leg_plan, path, " ".join(extra),
                                                   out.returncode, out.stderr[-400:]))
    return [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]


def relative(reply, t0, ss0, dd0):
    s = reply["status"]
    c, n = math.cos(dd0), math.sin(dd0)
    r = {"t": reply["t"] - t0, "ss": s["ss"] - ss0, "dd": s["dd"] - dd0,
         "x": c * s["xx"] + n * s["yy"], "y": -n * s["xx"] + c * s["yy"],
         "xxo": c * s["xxo"] + n * s["yyo"], "yyo": -n * s["xxo"] + c * s["yyo"],
         "ddo": s["ddo"], "sso": s["sso"], "vr": s["vr"], "vl": s["vl"]}
    if reply["kind"] == "SIGNAL":
        r["signal"] = reply["value"] - (ss0 if reply["variable"] == "SSI" else dd0)
    return r


def compare(leg_plan, files):
    """Per quantity: (worst difference, where); replies matched; the worst at rest apart."""
    worst = {q: (0.0, "") for q in QUANTITIES}
    rest = {q: (0.0, "") for q in QUANTITIES}
    mismatches = []
    for path in files:
        name = os.path.basename(path)
        fresh = [r for r in run(leg_plan, path, []) if r["kind"] != "END"]
        year = [r for r in run(leg_plan, path, YEAR) if r["kind"] != "END"]
        if [r["kind"] for r in fresh] != [r["kind"] for r in year]:
            mismatches.append("%s: %d replies fresh, %d at a year" % (name, len(fresh), len(year)))
            continue
        for i, (f, y) in enumerate(zip(fresh, year)):
            a = relative(f, 0.0, 0.0, 0.0)
            b = relative(y, START_T, START_SS, START_DD)
            at_rest = abs(f["status"]["vr"]) < REST_SPEED and abs(f["status"]["vl"]) < REST_SPEED
            for q in QUANTITIES:
                if q not in a or (q == "t" and f["t"] <= 0.0):
                    continue
                d = abs(a[q] - b[q])
                table = rest if at_rest and q in ("t", "vr", "vl") else worst
                if d > table[q][0]:
                    table[q] = (d, "%s reply %d %s" % (name, i, f["kind"]))
    return worst, rest, mismatches


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("leg_plan")
    p.add_argument("--baseline")
    p.add_argument("--sequences", default=os.path.join(os.path.dirname(__file__), "..",
                                                       "config", "sequences"))
    a = p.parse_args()
    files = sorted(glob.glob(os.path.join(a.sequences, "*.leg")))
    runs = [("leg_plan", compare(a.leg_plan, files))]
    if a.baseline:
        runs.insert(0, ("baseline", compare(a.baseline, files)))
    print("%d sequences; a year: engine time 3.2e7 s, SS 1.6e7 m, DD 1e7 rad\n" % len(files))
    print("| quantity | " + " | ".join("%s: worst |a - b| (where)" % n for n, _ in runs) + " |")
    print("|---|" + "---|" * len(runs))
    for q in QUANTITIES:
        cells = ["%.2e (%s)" % w[0][q] if w[0][q][1] else "0" for _, w in runs]
        print("| %s | %s |" % (q, " | ".join(cells)))
    for q in ("t", "vr", "vl"):
        cells = ["%.2e (%s)" % w[1][q] if w[1][q][1] else "0" for _, w in runs]
        print("| %s at rest (|VR|, |VL| < 1e-3) | %s |" % (q, " | ".join(cells)))
    print("| replies in the same number and kinds | %s |" % " | ".join(
        "yes" if not w[2] else "; ".join(w[2]) for _, w in runs))
    ok = not runs[-1][1][2] and all(runs[-1][1][0][q][0] <= 1e-6 for q in QUANTITIES)
    print("\nleg_plan: %s (every relative value within 1e-6, replies matched)" %
          ("pass" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
