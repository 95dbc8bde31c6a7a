#!/usr/bin/env python3
"""Are two builds' episodes statistically equivalent? (docs/performance.md)

    bench/compare_episodes.py BASE.csv NEW.csv [--label NAME]

Takes two `rftaxis simulate --episodes` files of the same scenario, seed and runs (episode by
episode: the same worlds) and prints one Markdown table row: episodes identical in every column,
success rate of each, the discordant pairs (success in BASE only / NEW only) with the exact
McNemar p-value (two-sided binomial test of the discordant pairs), the median estimate error of
each, and the two-sample Kolmogorov-Smirnov distance of the estimate errors with its 5 % critical
value c(0.05) sqrt((n + m) / (n m)), c = 1.358.
"""
import argparse
import csv
import math
import statistics
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no episodes")
    return {int(r["episode"]): r for r in rows}


def mcnemar_p(b, c):
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def ks_distance(a, b):
    a, b = sorted(a), sorted(b)
    i = j = 0
    d = 0.0
    while i < len(a) and j < len(b):
        x = min(a[i], b[j])
        while i < len(a) and a[i] <= x:
            i += 1
        while j < len(b) and b[j] <= x:
            j += 1
        d = max(d, abs(i / len(a) - j / len(b)))
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    base, new = read(a.base), read(a.new)
    if base.keys() != new.keys():
        sys.exit(f"{a.base} and {a.new} hold different episodes")
    keys = sorted(base)
    identical = sum(1 for k in keys if base[k] == new[k])
    sb = [int(base[k]["success"]) for k in keys]
    sn = [int(new[k]["success"]) for k in keys]
    only_base = sum(1 for x, y in zip(sb, sn) if x and not y)
    only_new = sum(1 for x, y in zip(sb, sn) if y and not x)
    eb = [float(base[k]["estimate_error_m"]) for k in keys]
    en = [float(new[k]["estimate_error_m"]) for k in keys]
    n = len(keys)
    critical = 1.358 * math.sqrt(2.0 / n)
    print(f"| {a.label or a.new} | {identical} of {n} | {sum(sb) / n:.2f} -> {sum(sn) / n:.2f} | "
          f"{only_base} / {only_new}, p = {mcnemar_p(only_base, only_new):.2f} | "
          f"{statistics.median(eb):.3f} -> {statistics.median(en):.3f} | {ks_distance(eb, en):.2f} "
          f"(critical {critical:.2f}) |")


if __name__ == "__main__":
    main()
