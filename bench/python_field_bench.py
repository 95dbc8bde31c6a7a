#!/usr/bin/env python3
"""Throughput of rftaxis.Field.received_dbm against the C++ field rate, in one run.

Draws N points (default 1e6) uniform over the scenario's world.bounds, writes them for the C++
benchmark (bench/scenario_field_bench.cpp: Channel::received_dbm over the same points, same
world, one core), runs it, then times field.received_dbm(points) from Python (best of --repeat
calls) and prints both rates and their ratio (C++ rate / Python rate; 1.0 = no overhead). The
issue's target: ratio <= 1.2 (docs/python.md, "Throughput").

    PYTHONPATH=build/python python3 bench/python_field_bench.py --bench build/bench/rftaxis_bench_scenario_field
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bench", default="build/bench/rftaxis_bench_scenario_field", help="the C++ benchmark binary")
    p.add_argument("--scenario", help="scenario YAML (default: the built-in office)")
    p.add_argument("--episode", type=int, default=0)
    p.add_argument("--points", type=float, default=1e6)
    p.add_argument("--repeat", type=int, default=5, help="Python calls; the best is kept")
    p.add_argument("--min-time", type=float, default=2.0, help="Google Benchmark min time [s]")
    a = p.parse_args()
    import rftaxis

    s = rftaxis.Scenario.load(a.scenario) if a.scenario else rftaxis.Scenario.default()
    (x0, y0, z0), (x1, y1, z1) = s.bounds
    rng = np.random.default_rng(1)
    n = int(a.points)
    pts = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n),
                           rng.uniform(z0, z1, n) if s.dimensions == 3 else np.zeros(n)])
    field = s.field(episode=a.episode)
    with tempfile.TemporaryDirectory() as tmp:
        points_file = os.path.join(tmp, "points.f64")
        pts.astype("<f8").tofile(points_file)
        cmd = [a.bench, f"--points={points_file}", f"--episode={a.episode}", "--benchmark_format=json",
               f"--benchmark_min_time={a.min_time}"]
        if a.scenario:
            cmd.append(f"--scenario={a.scenario}")
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    cpp_rate = json.loads(out)["benchmarks"][0]["items_per_second"]
    best = float("inf")
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        field.received_dbm(pts)
        best = min(best, time.perf_counter() - t0)
    py_rate = n / best
    print(f"scenario {s.source}, episode {a.episode}, {n} points x {len(field.node_names)} nodes")
    print(f"C++  Channel::received_dbm   {cpp_rate / 1e6:8.3f} M points/s")
    print(f"Python Field.received_dbm    {py_rate / 1e6:8.3f} M points/s (best of {a.repeat})")
    print(f"ratio C++/Python             {cpp_rate / py_rate:8.3f}  (target <= 1.2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
