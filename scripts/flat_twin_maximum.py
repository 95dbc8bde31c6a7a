#!/usr/bin/env python3
"""Where is the maximum in the Kolakowski flat's synthetic twin? (docs/calibrate.md)

Simulates the real survey in the twin (examples/kolakowski_flat_synthetic.yaml): one reading per
node at each of the survey's 4104 stops (`rftaxis field --points --measured`, episode K's world),
and reports per anchor the horizontal distance of the strongest 1 % of the readings from the anchor
(median over the strongest, then the median and range over episodes), with the fitted elevation
patterns and with the same twin made isotropic (q = 0; heights kept), beside the real survey's.

Usage: scripts/flat_twin_maximum.py [--rftaxis build/apps/rftaxis/rftaxis] [--episodes 10] [--out DIR]
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TWIN = os.path.join(ROOT, "examples", "kolakowski_flat_synthetic.yaml")
SURVEY = os.path.join(ROOT, "examples", "surveys", "kolakowski_flat_survey.csv")
ANCHORS = os.path.join(ROOT, "examples", "surveys", "kolakowski_flat_anchors.csv")


def top_distance_median(rows, anchor, fraction=0.01):
    """rows: (x, y, rssi). Median horizontal distance of the strongest `fraction` from the anchor."""
    rows = sorted(rows, key=lambda r: -r[2])
    k = max(1, round(fraction * len(rows)))
    return statistics.median(((x - anchor[0]) ** 2 + (y - anchor[1]) ** 2) ** 0.5 for x, y, _ in rows[:k])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rftaxis", default=os.path.join(ROOT, "build", "apps", "rftaxis", "rftaxis"))
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--out", default=None, help="work directory (default: a temporary one)")
    a = ap.parse_args()
    anchors = {}
    with open(ANCHORS) as f:
        for r in csv.DictReader(f):
            anchors[r["node"]] = (float(r["x_m"]), float(r["y_m"]))
    real, stops = {n: [] for n in anchors}, []
    seen = set()
    with open(SURVEY) as f:
        for r in csv.DictReader(f):
            x, y = float(r["x_m"]), float(r["y_m"])
            real[r["node"]].append((x, y, float(r["rssi_dbm"])))
            if (x, y) not in seen:
                seen.add((x, y))
                stops.append((x, y))
    work = a.out or tempfile.mkdtemp(prefix="flat_twin_")
    os.makedirs(work, exist_ok=True)
    points = os.path.join(work, "stops.csv")
    with open(points, "w") as f:
        f.write("x_m,y_m\n")
        for x, y in stops:
            f.write(f"{x!r},{y!r}\n")
    isotropic = [f"--set=nodes.{i}.antenna.elevation_exponent=0" for i in range(len(anchors))]
    result = {}
    for variant, extra in (("pattern", []), ("isotropic", isotropic)):
        per_anchor = {n: [] for n in anchors}
        for k in range(a.episodes):
            out = os.path.join(work, f"{variant}_{k}")
            subprocess.run([a.rftaxis, "field", "--scenario", TWIN, "--points", points, "--measured",
                            "--episode", str(k), "--out", out] + extra, check=True, stdout=subprocess.DEVNULL)
            rows = {n: [] for n in anchors}
            with open(os.path.join(out, "field_points.csv")) as f:
                for r in csv.DictReader(f):
                    if r["measured_dbm"]:
                        rows[r["node"]].append((float(r["x_m"]), float(r["y_m"]), float(r["measured_dbm"])))
            for n in anchors:
                per_anchor[n].append(top_distance_median(rows[n], anchors[n]))
        result[variant] = per_anchor
    print(f"| anchor | real survey [m] | twin, fitted pattern: median [min, max] over {a.episodes} worlds [m] "
          f"| worlds >= real | twin, isotropic: median [min, max] [m] | worlds >= real |")
    print("|---|---:|---|---:|---|---:|")
    for n in anchors:
        r = top_distance_median(real[n], anchors[n])
        cells = [f"{r:.2f}"]
        for v in ("pattern", "isotropic"):
            d = result[v][n]
            cells.append(f"{statistics.median(d):.2f} [{min(d):.2f}, {max(d):.2f}]")
            cells.append(f"{sum(x >= r for x in d) / len(d):.2f}")
        print(f"| {n} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
