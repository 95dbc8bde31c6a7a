#!/usr/bin/env python3
"""Converts the Kolakowski BLE robot survey (CC BY 4.0; see examples/surveys/README.md) into the
project's tidy survey format (docs/calibrate.md):

  kolakowski_flat_survey.csv  <- calibration_df.csv   x_m,y_m,z_m,node,rssi_dbm,time_s
  kolakowski_flat_test.csv    <- test_robot_df.csv    (the separate robot run, same columns)
  kolakowski_flat_anchors.csv <- anchors.csv          node,x_m,y_m,z_m

One wide row (ts, x, heading, y, rssi_1..rssi_6) becomes one tidy row per anchor that received the
tag's packet; an empty rssi_k (not received) gives no row. Anchors 1..6 are named anchor1..anchor6.
time_s = ts / 1e9 (Unix time in s; ts is in ns). z_m = 1.3 for every row: the tag's height on the
robot's pole (dataset description); the survey has no other height information. Numbers are copied
as the dataset writes them (no rounding). Standard library only.
Usage: scripts/make_flat_survey.py [DATASET_DIR] [OUT_DIR]
"""
import csv
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATASET = ROOT.parent / "shared/data/rssi-maps/kolakowski-ble-robot"
OUT_DIR = ROOT / "examples/surveys"
TAG_HEIGHT = "1.3"
ANCHORS = 6


def time_s(ts):
    # ts is a float in ns (e.g. 1.627997452227e+18); repr of the quotient keeps every digit it has.
    return repr(float(ts) / 1e9)


def convert(src, dst):
    rows = 0
    with open(src, newline="") as f, open(dst, "w", newline="") as out:
        out.write("x_m,y_m,z_m,node,rssi_dbm,time_s\n")
        for r in csv.DictReader(f):
            for k in range(1, ANCHORS + 1):
                v = r[f"rssi_{k}"]
                if v != "":
                    out.write(f"{r['x']},{r['y']},{TAG_HEIGHT},anchor{k},{v},{time_s(r['ts'])}\n")
                    rows += 1
    return rows


def main():
    dataset = Path(sys.argv[1]) if len(sys.argv) > 1 else DATASET
    out_dir = Path(sys.argv[2]) if len(sys.argv) > 2 else OUT_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    n = convert(dataset / "calibration_df.csv", out_dir / "kolakowski_flat_survey.csv")
    m = convert(dataset / "test_robot_df.csv", out_dir / "kolakowski_flat_test.csv")
    with open(dataset / "anchors.csv", newline="") as f, open(out_dir / "kolakowski_flat_anchors.csv", "w") as out:
        out.write("node,x_m,y_m,z_m\n")
        for r in csv.DictReader(f):
            out.write(f"anchor{r['id']},{r['x']},{r['y']},{r['z']}\n")
    print(f"wrote {n} survey rows, {m} test rows")


if __name__ == "__main__":
    main()
