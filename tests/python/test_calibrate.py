"""rftaxis.calibrate: the report of `rftaxis calibrate --json` and its radio block, bit for bit."""

import csv

import pytest

import rftaxis


@pytest.fixture(scope="module")
def surveys(source_dir):
    return source_dir / "examples" / "surveys"


def test_report_equals_calibrate_json(cli, surveys, tmp_path):
    survey, anchors = surveys / "kolakowski_flat_test.csv", surveys / "kolakowski_flat_anchors.csv"
    out = tmp_path / "cal"
    want = cli.json("calibrate", survey, "--nodes", anchors, "--bootstrap", 50, "--threads", 1, "--seed", 3,
                    "--test", survey, "--no-figures", "--json", "--out", out)
    got = rftaxis.calibrate(survey, nodes_file=anchors, test=survey, bootstrap=50, threads=2, seed=3)
    assert got.report == want
    assert got.radio_yaml == (out / "radio.yaml").read_text()
    assert {n["name"] for n in got.report["nodes"]} == {f"anchor{i}" for i in range(1, 7)}
    # the radio block is a scenario once a world is added
    s = rftaxis.Scenario.from_yaml("world: {bounds: {min: [0, 0], max: [10, 8]}}\n" + got.radio_yaml)
    assert len(s.node_names) == 6


def test_positions_given_as_a_mapping(surveys):
    survey, anchors = surveys / "kolakowski_flat_test.csv", surveys / "kolakowski_flat_anchors.csv"
    rows = list(csv.DictReader(open(anchors)))
    nodes = {r["node"]: [float(r["x_m"]), float(r["y_m"]), float(r["z_m"])] for r in rows}
    from_file = rftaxis.calibrate(survey, nodes_file=anchors, bootstrap=0, maximum=False)
    from_dict = rftaxis.calibrate(survey, nodes=nodes, bootstrap=0, maximum=False)
    assert from_dict.report["nodes"] == from_file.report["nodes"]
    assert "maximum" not in from_dict.report and "held_out" not in from_dict.report


def test_bad_input_raises_config_error(surveys, tmp_path):
    survey = surveys / "kolakowski_flat_test.csv"
    with pytest.raises(rftaxis.ConfigError, match="node 'anchor2' has no position"):
        rftaxis.calibrate(survey, nodes={"anchor1": (5.48, 2.41, 2.08)})
    bad = tmp_path / "nan.csv"
    bad.write_text("x_m,y_m,node,rssi_dbm\n1,2,a,-50\n1,x,a,-51\n")
    with pytest.raises(rftaxis.ConfigError) as e:
        rftaxis.calibrate(bad, nodes={"a": (0, 0)})
    assert str(e.value) == f"{bad}:3: y_m: not a number: 'x'"
    with pytest.raises(rftaxis.Error, match="confidence"):
        rftaxis.calibrate(survey, nodes_file=surveys / "kolakowski_flat_anchors.csv", confidence=1.5)


def test_with_a_scenario_equals_calibrate_scenario(cli, source_dir, surveys, tmp_path):
    """A scenario's nodes fill in positions, its world sets the radio block's dimensions and frequency."""
    survey, anchors = surveys / "kolakowski_flat_test.csv", surveys / "kolakowski_flat_anchors.csv"
    flat = source_dir / "examples" / "flat.yaml"
    out = tmp_path / "cal"
    want = cli.json("calibrate", survey, "--nodes", anchors, "--scenario", flat, "--bootstrap", 50, "--no-maximum",
                    "--no-figures", "--json", "--out", out)
    got = rftaxis.calibrate(survey, nodes_file=anchors, scenario=rftaxis.Scenario.load(flat), bootstrap=50,
                            maximum=False)
    assert got.report == want
    assert got.radio_yaml == (out / "radio.yaml").read_text()
