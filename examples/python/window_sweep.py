#!/usr/bin/env python3
"""Continuous taxis: how the window length changes success and reach ratio.

Continuous taxis fits a plane to the packets heard along the last `taxis.continuous.window_m`
metres of its path (docs/continuous.md). A short window follows the fading; a long one lags
behind the turns. This script sweeps the window over one scenario (default: the built-in office),
runs the same episodes (same seed: common random numbers, so the worlds are the same for every
window) and plots the success rate and the median reach ratio (path to first arrival / geodesic;
1 = the shortest obstacle-free path) against the window, into a PNG.

    PYTHONPATH=build/python python3 examples/python/window_sweep.py --runs 40 --out out/window_sweep.png
    PYTHONPATH=build/python python3 examples/python/window_sweep.py --scenario examples/open_space.yaml \
        --windows 1.5 3 6 12 --runs 20 --threads 2

Needs matplotlib (Debian: python3-matplotlib); the numbers come from rftaxis.simulate, the same as
`rftaxis simulate --set taxis.algorithm=continuous --set taxis.continuous.window_m=W --json`.
"""

import argparse
import math
import sys


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", help="scenario YAML (default: the built-in office)")
    p.add_argument("--windows", type=float, nargs="+", default=[1.5, 3.0, 4.5, 6.0, 9.0, 12.0],
                   help="window lengths [m] (taxis.continuous.window_m)")
    p.add_argument("--runs", type=int, default=40, help="episodes per window")
    p.add_argument("--seed", type=int, default=None, help="master seed (default: the scenario's)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", default="window_sweep.png", help="PNG to write")
    a = p.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("error: this example needs matplotlib (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return 2
    import rftaxis

    base = rftaxis.Scenario.load(a.scenario) if a.scenario else rftaxis.Scenario.default()
    base = base.with_overrides({"taxis.algorithm": "continuous"})
    success, reach = [], []
    for w in a.windows:
        s = base.with_overrides({"taxis.continuous.window_m": w})
        summary = rftaxis.simulate(s, runs=a.runs, seed=a.seed, threads=a.threads, frame=False).summary
        r = summary["reach_ratio"]["median"]  # None: the median episode never got there
        success.append(summary["success_rate"])
        reach.append(math.nan if r is None else r)
        shown = "never (inf)" if r is None else f"{r:.3f}"
        print(f"window {w:5.2f} m: success {summary['success_rate']:.3f}, median reach ratio {shown}")

    fig, ax1 = plt.subplots(figsize=(6.4, 4.0))
    ax1.plot(a.windows, success, "o-", color="tab:blue", label="success rate")
    ax1.set_xlabel("taxis.continuous.window_m [m]")
    ax1.set_ylabel("success rate", color="tab:blue")
    ax1.set_ylim(0, 1.02)
    ax2 = ax1.twinx()
    ax2.plot(a.windows, reach, "s--", color="tab:red", label="median reach ratio")
    ax2.set_ylabel("median reach ratio (path / geodesic)", color="tab:red")
    ax1.set_title(f"continuous taxis, {base.source}: {a.runs} episodes per window")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
