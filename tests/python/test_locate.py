"""rftaxis.locate: the report of `rftaxis locate --json`, bit for bit, and the posterior as numpy arrays."""

import numpy as np
import pytest

import rftaxis


@pytest.fixture(scope="module")
def surveys(source_dir):
    return source_dir / "examples" / "surveys"


def test_report_equals_locate_json(cli, source_dir, surveys):
    survey, anchors = surveys / "kolakowski_flat_test.csv", surveys / "kolakowski_flat_anchors.csv"
    flat = source_dir / "bench" / "flat" / "anchor1.yaml"
    want = cli.json("locate", survey, "--scenario", flat, "--nodes", anchors, "--node", "anchor3", "--node", "anchor6",
                    "--grid", 0.2, "--curve-step", 5, "--json")
    got = rftaxis.locate(survey, scenario=rftaxis.Scenario.load(flat), nodes=["anchor3", "anchor6"], truth=anchors,
                         grid_m=0.2, curve_step_m=5)
    assert got.report == want
    assert [n["name"] for n in got.report["nodes"]] == ["anchor3", "anchor6"]


def test_posterior_arrays_are_the_reported_distribution(surveys):
    survey = surveys / "kolakowski_flat_test.csv"
    got = rftaxis.locate(survey, nodes=["anchor2"], grid_m=0.25, heights_m=[0.0, 1.0, 2.0], curve_step_m=0)
    p = got.posteriors["anchor2"]
    prob, full = p["probability"], p["probability_by_height"]
    assert prob.shape == (p["y_m"].size, p["x_m"].size)
    assert full.shape == (3,) + prob.shape
    assert prob.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(full.sum(axis=0), prob, atol=1e-15)
    np.testing.assert_allclose(full.sum(axis=(1, 2)), p["height_probability"], atol=1e-15)
    # The reported posterior mean is the mean of these arrays (x, y), and of the heights (z - reference).
    node = got.report["nodes"][0]
    xs, ys = np.meshgrid(p["x_m"], p["y_m"])
    assert node["estimate_m"][0] == pytest.approx((prob * xs).sum(), abs=1e-9)
    assert node["estimate_m"][1] == pytest.approx((prob * ys).sum(), abs=1e-9)
    assert node["height_m"]["mean"] == pytest.approx((p["height_probability"] * p["heights_m"]).sum(), abs=1e-12)


def test_bad_input_is_a_config_error(surveys):
    with pytest.raises(rftaxis.ConfigError, match="node 'nope' has no readings"):
        rftaxis.locate(surveys / "kolakowski_flat_test.csv", nodes=["nope"])
    with pytest.raises(rftaxis.ConfigError, match="heights"):
        rftaxis.locate(surveys / "kolakowski_flat_test.csv", heights_m=[0.0, 100.0])
