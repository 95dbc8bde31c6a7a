"""rftaxis.simulate / rftaxis.episode: the CLI's numbers bit for bit, columns, the GIL released."""

import csv
import math
import sys
import threading
import time

import numpy as np
import pytest

import rftaxis


def test_summary_equals_simulate_json(cli, open_space):
    s = rftaxis.Scenario.load(open_space)
    for seed in (7, 8):
        want = cli.json("simulate", "--scenario", open_space, "--runs", 4, "--seed", seed, "--threads", 1, "--json",
                        "--quiet")
        got = rftaxis.simulate(s, runs=4, seed=seed, threads=2, frame=False).summary
        assert got == want  # same keys, same numbers (JSON round-trips doubles exactly)


def test_summary_with_overrides_and_scenario_seed(cli, open_space):
    s = rftaxis.Scenario.load(open_space).with_overrides({"taxis.algorithm": "continuous",
                                                         "taxis.continuous.window_m": 3})
    want = cli.json("simulate", "--scenario", open_space, "--set", "taxis.algorithm=continuous", "--set",
                    "taxis.continuous.window_m=3", "--runs", 3, "--json", "--quiet")
    got = rftaxis.simulate(s, runs=3, frame=False).summary  # seed: the scenario's, as the CLI without --seed
    assert got == want and got["seed"] == s.seed == 11


def test_default_scenario_equals_cli_default(cli):
    want = cli.json("simulate", "--runs", 2, "--seed", 3, "--json", "--quiet")
    assert rftaxis.simulate(rftaxis.Scenario.default(), runs=2, seed=3).summary == want


def test_episode_columns_equal_the_episodes_csv(cli, open_space, tmp_path):
    s = rftaxis.Scenario.load(open_space)
    f = tmp_path / "episodes.csv"
    cli.run("simulate", "--scenario", open_space, "--runs", 5, "--seed", 2, "--episodes", f, "--quiet")
    rows = list(csv.DictReader(open(f)))
    cols = rftaxis.simulate(s, runs=5, seed=2, frame=False).episodes
    assert list(cols) == list(rows[0])  # the same columns, in the same order
    for name, values in cols.items():
        assert isinstance(values, np.ndarray) and values.shape == (5,), name
        for v, r in zip(values, rows):
            text = r[name]
            if name == "termination":
                assert v == text
            elif values.dtype == bool:
                assert int(v) == int(text), name
            elif values.dtype.kind in "iu":
                assert int(v) == int(text), name
            else:  # printed with 3 to 6 decimals
                w = float(text)
                assert (math.isinf(v) and math.isinf(w)) or (math.isnan(v) and math.isnan(w)) or abs(v - w) <= 5e-4, name
    assert cols["episode"].tolist() == [0, 1, 2, 3, 4]
    assert cols["success"].dtype == bool and cols["packets"].dtype == np.int64 and cols["time_s"].dtype == np.float64


def test_episodes_without_pandas_are_a_dict_of_arrays(open_space, monkeypatch):
    """What a machine without pandas gets (install-deps.sh installs it; the binding does not need it)."""
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas -> ImportError
    s = rftaxis.Scenario.load(open_space)
    cols = rftaxis.simulate(s, runs=2).episodes
    assert isinstance(cols, dict) and all(isinstance(v, np.ndarray) and len(v) == 2 for v in cols.values())
    with pytest.raises(ImportError, match="pandas"):
        rftaxis.simulate(s, runs=2, frame=True)


def test_episodes_with_pandas_are_a_dataframe(open_space):
    # Optional for the binding, but install-deps.sh installs it: a missing pandas fails here rather
    # than skipping the DataFrame path unseen (issue 26).
    import pandas as pd
    s = rftaxis.Scenario.load(open_space)
    as_dict = rftaxis.simulate(s, runs=2, frame=False).episodes
    df = rftaxis.simulate(s, runs=2).episodes
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(as_dict) and len(df) == 2
    assert np.array_equal(df["final_error_m"].to_numpy(), as_dict["final_error_m"])


def test_same_numbers_for_any_thread_count(open_space):
    s = rftaxis.Scenario.load(open_space)
    one = rftaxis.simulate(s, runs=6, seed=4, threads=1, frame=False)
    three = rftaxis.simulate(s, runs=6, seed=4, threads=3, frame=False)
    assert one.summary == three.summary
    for k in one.episodes:
        a, b = one.episodes[k], three.episodes[k]
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), k


def test_bad_arguments_raise_value_error(open_space):
    s = rftaxis.Scenario.load(open_space)
    with pytest.raises(ValueError, match="runs"):
        rftaxis.simulate(s, runs=0)
    with pytest.raises(ValueError, match="threads"):
        rftaxis.simulate(s, runs=1, threads=0)


def test_gil_released_during_simulate(open_space):
    """A second Python thread runs while simulate does. If simulate held the GIL, that thread could not
    run at all between entering and leaving the C++ call, so no beat could fall inside the call
    (beyond the margins, which are far longer than Python's 5 ms switch interval)."""
    s = rftaxis.Scenario.load(open_space)
    beats, stop = [], threading.Event()

    def heartbeat():
        while not stop.is_set():
            beats.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=heartbeat)
    t.start()
    try:
        runs, margin = 16, 0.1
        while True:
            start = time.monotonic()
            rftaxis.simulate(s, runs=runs, frame=False)
            end = time.monotonic()
            if end - start > 0.5 or runs > 100000:
                break
            runs *= 2
    finally:
        stop.set()
        t.join()
    assert end - start > 0.5, "simulate did not take long enough to judge"
    inside = [b for b in beats if start + margin < b < end - margin]
    assert inside, f"no heartbeat during a {end - start:.2f} s simulate call: the GIL was held"


def test_keyboard_interrupt_stops_simulate(open_space):
    """Ctrl-C (here: _thread.interrupt_main, which raises SIGINT's flag) stops a run that would take
    minutes, within about a second, with KeyboardInterrupt."""
    import _thread

    s = rftaxis.Scenario.load(open_space)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        rftaxis.simulate(s, runs=1_000_000, threads=2, frame=False)
    timer.join()
    assert time.monotonic() - start < 30.0
    # and the module still works afterwards
    assert rftaxis.simulate(s, runs=1, frame=False).summary["runs"] == 1


def read_trajectory(path):
    rows = list(csv.DictReader(open(path)))
    return {kind: [r for r in rows if r["kind"] == kind] for kind in ("move", "iterate", "sample", "optimum", "estimate")}


@pytest.mark.parametrize("name, k", [("open_space.yaml", 1), ("flying_3d.yaml", 0)])
def test_episode_equals_the_trajectory_csv(cli, source_dir, tmp_path, name, k):
    path = source_dir / "examples" / name
    s = rftaxis.Scenario.load(path)
    f = tmp_path / "trajectory.csv"
    cli.run("simulate", "--scenario", path, "--runs", 1, "--seed", 5, "--trajectory", f, "--episode", k, "--quiet")
    want = read_trajectory(f)
    e = rftaxis.episode(s, k, seed=5)
    axes = ["x", "y", "z"][: s.dimensions]
    xyz = [f"{p}_{a}_m" for p in ("true", "odom") for a in axes]
    assert e.moves.dtype.names == ("time_s", *xyz)
    assert e.samples.dtype.names == ("time_s", "node", "rssi_dbm", *xyz)
    assert e.iterates.dtype.names == ("k", *xyz)
    assert len(e.samples) == len(want["sample"]) > 0 and len(e.moves) == len(want["move"]) > 0
    assert len(e.iterates) == len(want["iterate"])
    # samples: round-trip precision in the CSV -> exactly equal
    for got, row in zip(e.samples, want["sample"]):
        assert got["node"] == row["node"]
        assert got["time_s"] == float(row["time_s"]) and got["rssi_dbm"] == float(row["rssi_dbm"])
        for a in axes:
            assert got[f"true_{a}_m"] == float(row[f"true_{a}_m"])
            assert abs(got[f"odom_{a}_m"] - float(row[f"odom_{a}_m"])) <= 5e-5  # %.4f
    for got, row in zip(e.moves, want["move"]):
        for a in axes:
            assert abs(got[f"true_{a}_m"] - float(row[f"true_{a}_m"])) <= 5e-5
    for a, i in zip(axes, range(3)):
        assert abs(e.optimum[i] - float(want["optimum"][0][f"true_{a}_m"])) <= 5e-5
        assert abs(e.estimate[i] - float(want["estimate"][0][f"true_{a}_m"])) <= 5e-5
    # the episode's metrics are those simulate reports for episode k
    cols = rftaxis.simulate(s, runs=k + 1, seed=5, frame=False).episodes
    for key, v in e.result.items():
        w = cols[key][k]
        assert v == w or (isinstance(v, float) and math.isnan(v) and math.isnan(w)), key
