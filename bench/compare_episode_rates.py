#!/usr/bin/env python3
"""Episode rates of two rftaxis_bench_episode binaries measured in one run (docs/performance.md).

    bench/compare_episode_rates.py BASE_BINARY NEW_BINARY [--rounds 3] [--min-time 2]

Runs BM_Episode_* of BASE and NEW alternately, `rounds` times (BASE, NEW, BASE, NEW, ...), so
both see the same machine load; prints per benchmark the episodes/s of each round, the ratio
NEW / BASE of each round and the median ratio. Read the ratios, not the absolute rates.

Caveat: each binary runs as many episodes as fit in --min-time, so a much faster NEW runs more
(and other) episodes than BASE, and episodes differ up to 10x in length. For a speed-up between
builds of very different speed use bench/compare_simulate_cpu.py, which times the same episodes.
"""
import argparse
import json
import statistics
import subprocess
import sys


def run(binary, min_time, filt):
    out = subprocess.run([binary, f"--benchmark_filter={filt}", f"--benchmark_min_time={min_time}",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        if "episodes_per_s" in b:
            rates[b["name"].split("/")[0]] = b["episodes_per_s"]
    return rates


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--min-time", type=float, default=2.0)
    ap.add_argument("--filter", default="BM_Episode_")
    a = ap.parse_args()
    base, new = [], []
    for r in range(a.rounds):
        base.append(run(a.base, a.min_time, a.filter))
        new.append(run(a.new, a.min_time, a.filter))
        print(f"round {r + 1}: done", file=sys.stderr)
    print("| benchmark | base episodes/s (rounds) | new episodes/s (rounds) | ratio new/base (rounds) | median ratio |")
    print("|---|---|---|---|---:|")
    for name in base[0]:
        b = [x[name] for x in base]
        n = [x.get(name, float("nan")) for x in new]
        ratios = [y / x for x, y in zip(b, n)]
        fmt = lambda v: ", ".join(f"{x:.3g}" for x in v)
        print(f"| {name} | {fmt(b)} | {fmt(n)} | {fmt(ratios)} | {statistics.median(ratios):.2f} |")


if __name__ == "__main__":
    main()
