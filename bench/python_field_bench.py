#!/usr/bin/env python3
"""Throughput of rftaxis.Field.received_dbm against the C++ field rate, in one run.

Draws N points (default 1e6) uniform over the scenario's world.bounds, writes them for the C++
benchmark (bench/scenario_field_bench.cpp: Channel::received_dbm over the same points, same
world, one core), then times field.received_dbm(points) from Python, in alternating rounds, and
prints both rates (best of the rounds), by CPU time of the thread (what Google Benchmark's
items_per_second counts; steady on a shared machine) and by wall time, and their ratio
(C++ rate / Python rate; 1.0 = no overhead). The issue's target: ratio <= 1.2 (docs/python.md,
"Throughput").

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
    p.add_argument("--rounds", type=int, default=3, help="alternating C++ / Python rounds; the best of each is kept")
    p.add_argument("--repeat", type=int, default=2, help="Python calls per round")
    p.add_argument("--min-time", type=float, default=1.0, help="Google Benchmark min time per round [s]")
    a = p.parse_args()
    import rftaxis

    s = rftaxis.Scenario.load(a.scenario) if a.scenario else rftaxis.Scenario.default()
    (x0, y0, z0), (x1, y1, z1) = s.bounds
    rng = np.random.default_rng(1)
    n = int(a.points)
    pts = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n),
                           rng.uniform(z0, z1, n) if s.dimensions == 3 else np.zeros(n)])
    field = s.field(episode=a.episode)
    cpp_cpu, cpp_wall, py_cpu, py_wall = 0.0, 0.0, 0.0, 0.0  # best rates [points/s]
    with tempfile.TemporaryDirectory() as tmp:
        points_file = os.path.join(tmp, "points.f64")
        pts.astype("<f8").tofile(points_file)
        cmd = [a.bench, f"--points={points_file}", f"--episode={a.episode}", "--benchmark_format=json",
               f"--benchmark_min_time={a.min_time}"]
        if a.scenario:
            cmd.append(f"--scenario={a.scenario}")
        # Rounds alternate C++ and Python, so a change of machine load hits both alike.
        for _ in range(a.rounds):
            b = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["benchmarks"][0]
            scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            cpp_cpu = max(cpp_cpu, n / (b["cpu_time"] * scale))
            cpp_wall = max(cpp_wall, n / (b["real_time"] * scale))
            for _ in range(a.repeat):
                c0, w0 = time.thread_time(), time.perf_counter()
                field.received_dbm(pts)  # runs on this thread, GIL released
                c1, w1 = time.thread_time(), time.perf_counter()
                py_cpu, py_wall = max(py_cpu, n / (c1 - c0)), max(py_wall, n / (w1 - w0))
    print(f"scenario {s.source}, episode {a.episode}, {n} points x {len(field.node_names)} nodes, "
          f"best of {a.rounds} rounds")
    print(f"{'':28s} {'CPU time':>12s} {'wall time':>12s}   [M points/s]")
    print(f"{'C++  Channel::received_dbm':28s} {cpp_cpu / 1e6:12.3f} {cpp_wall / 1e6:12.3f}")
    print(f"{'Python Field.received_dbm':28s} {py_cpu / 1e6:12.3f} {py_wall / 1e6:12.3f}")
    print(f"{'ratio C++ / Python':28s} {cpp_cpu / py_cpu:12.3f} {cpp_wall / py_wall:12.3f}   (target <= 1.2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
