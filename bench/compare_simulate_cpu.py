#!/usr/bin/env python3
"""CPU cost of the same episodes under two rftaxis binaries, measured in one run (docs/performance.md).

    bench/compare_simulate_cpu.py BASE_RFTAXIS NEW_RFTAXIS [--scenario bench/scenarios/office_ground.yaml ...]
        [--algorithm continuous ...] [--runs 64] [--rounds 5] [--new-set KEY=VALUE ...]

For every scenario and algorithm runs `rftaxis simulate --runs N --threads 1 --quiet --json` of
BASE and of NEW alternately (BASE, NEW, BASE, NEW, ...), `rounds` times, so both see the same
machine load, and takes each process's CPU time (user + system, from wait4), after one untimed
warm-up process of each (the first process of a freshly written binary pays its page faults). Both binaries run
the same N episodes (indices 0 .. N-1 on the scenario's seed): unlike a Google Benchmark rate,
whose iteration count depends on the speed, the ratio compares like with like. Prints, per
scenario and algorithm, the CPU ms per episode of every round, the ratio BASE / NEW of every round
(the speed-up), their median, and both binaries' success rates (a check that the runs are
comparable, not a test).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys


def cpu_seconds(binary, scenario, algorithm, runs, extra=()):
    cmd = [binary, "simulate", "--scenario", scenario, "--set", f"taxis.algorithm={algorithm}", "--runs", str(runs),
           "--threads", "1", "--quiet", "--json"]
    for kv in extra:
        cmd += ["--set", kv]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(cmd)}: exit {os.waitstatus_to_exitcode(status)}")
    return usage.ru_utime + usage.ru_stime, json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--scenario", action="append", help="scenario YAML (repeatable; default: the office bench)")
    ap.add_argument("--algorithm", action="append", help="taxis.algorithm (repeatable; default: continuous)")
    ap.add_argument("--runs", type=int, default=64)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--new-set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scenario override for NEW only (a key BASE does not know; repeatable)")
    ap.add_argument("--warmup-runs", type=int, default=2,
                    help="episodes each binary runs once, untimed, before the rounds (0: none)")
    a = ap.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    scenarios = a.scenario or [os.path.join(here, "scenarios", "office_ground.yaml")]
    algorithms = a.algorithm or ["continuous"]
    print("| scenario | algorithm | base CPU ms/episode (rounds) | new CPU ms/episode (rounds) | "
          "speed-up base/new (rounds) | median speed-up | success base, new |")
    print("|---|---|---|---|---|---:|---|")
    for scenario in scenarios:
        for algorithm in algorithms:
            base, new = [], []
            if a.warmup_runs > 0:  # the first process of a binary pays its page faults: not timed
                cpu_seconds(a.base, scenario, algorithm, a.warmup_runs)
                cpu_seconds(a.new, scenario, algorithm, a.warmup_runs, a.new_set)
            for r in range(a.rounds):
                tb, jb = cpu_seconds(a.base, scenario, algorithm, a.runs)
                tn, jn = cpu_seconds(a.new, scenario, algorithm, a.runs, a.new_set)
                base.append(1e3 * tb / a.runs)
                new.append(1e3 * tn / a.runs)
                print(f"{os.path.basename(scenario)} {algorithm} round {r + 1}: {base[-1]:.1f} / {new[-1]:.1f} ms",
                      file=sys.stderr)
            ratios = [b / n for b, n in zip(base, new)]
            fmt = lambda xs, d: ", ".join(f"{x:.{d}f}" for x in xs)
            print(f"| {os.path.basename(scenario)} | {algorithm} | {fmt(base, 1)} | {fmt(new, 1)} | {fmt(ratios, 2)} | "
                  f"**{statistics.median(ratios):.2f}** | {jb['success_rate']:.3f}, {jn['success_rate']:.3f} |")


if __name__ == "__main__":
    main()
